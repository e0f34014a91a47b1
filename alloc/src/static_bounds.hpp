#pragma once
// Private to the simulation: the static lower bound of Alg. 2 line 6 for every start cell, i.e. the
// minimum over all transition probabilities consistent with Assumption 1 for ε_i of the probability
// of reaching F⊗ within T steps under π^ε, from each initial product state — verify's
// static_lower_bound (sound directed rounding) over every start.
// Cost: O(T · product transitions · log d).
//
// It is the computation of `twtlkit bound --from all --policy pi-eps`, step for step: the product
// and π^ε from verify::bound_product seeded with every MDP state in index order, ε_i as the exact
// decimal the scenario states (verify::exact_epsilon), the same start list. So the numbers the loop
// uses ARE the claims of the bound certificate written from the same StaticBound
// (static_bound_entries), and an allocation certificate can cite that certificate for every static
// L[i][k] (the audit checks L ≤ claim).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "twtlkit/automata/dfa.hpp"
#include "twtlkit/mdp/grid_model.hpp"
#include "twtlkit/mdp/pi_eps.hpp"
#include "twtlkit/mdp/product.hpp"
#include "twtlkit/verify/certificate.hpp"
#include "twtlkit/verify/static_bound.hpp"

namespace twtlkit::alloc {

/// One task's static bounds for one robot type, from every start cell.
struct EveryStartBounds {
  mdp::ProductMdp product;    ///< M × A seeded with every MDP state (verify::bound_product)
  mdp::Policy policy;         ///< π^ε on `product`
  verify::StaticBound bound;  ///< starts[s] for MDP state s, in index order; dtmc with keep_model
};

/// Builds the product, π^ε and the sound static lower bound from every MDP state within `horizon`
/// steps, with ε_i = exact_epsilon(mdp.epsilon_estimate()); `keep_model` keeps the interval DTMC
/// (for a bound certificate). Throws std::invalid_argument for a horizon above 2^32 − 1 and what
/// bound_product throws (size limits).
[[nodiscard]] EveryStartBounds static_bounds_from_every_start(const mdp::LabeledMdp& mdp,
                                                              const automata::Dfa& dfa,
                                                              std::uint64_t horizon,
                                                              bool keep_model);

/// Per MDP state s: the bound from s (the double of starts[s].pi_eps).
[[nodiscard]] std::vector<double> bound_per_state(const EveryStartBounds& b);

/// Per MDP state s: the name of s's initial product state in the interval model — the "initial"
/// of s's claim in the bound certificate (verify::product_state_name, as the model names states).
[[nodiscard]] std::vector<std::string> claim_initial_per_state(const EveryStartBounds& b,
                                                               const mdp::LabeledMdp& mdp);

/// The bound-certificate entry of robot `robot` for task `task` (formula text `formula`), with one
/// claim per start cell: the initial state of the cell, the cell, and exactly the double the loop
/// uses. `b` must have been built with keep_model; the entry points into b's model.
/// Throws std::logic_error when b has no model.
[[nodiscard]] verify::BoundEntry static_bound_entry(const EveryStartBounds& b,
                                                    const mdp::GridModel& grid,
                                                    const std::string& robot,
                                                    const std::string& task,
                                                    const std::string& formula);

/// Whether two entries carry the same interval model (verify::first_model_difference: states by
/// name, goal set, choices, successors, exact endpoints) with the same ε_i and horizon — robots of
/// different types with the same knowledge have one. O(transitions · log d).
[[nodiscard]] bool same_model(const verify::BoundEntry& a, const verify::BoundEntry& b);

/// Makes `e` use the model of entry `owner` (at index `owner_index` of the certificate, carrying
/// its own model): model pointers, claims' initial states re-found by name, "model_ref". `owner`'s
/// model must have e's states by name (same type, or same_model). Throws std::logic_error
/// otherwise.
void refer_to_model(verify::BoundEntry& e, const verify::BoundEntry& owner,
                    std::size_t owner_index);

}  // namespace twtlkit::alloc
