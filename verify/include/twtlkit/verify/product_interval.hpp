#pragma once
// The interval model of Assumption 1 (paper §2.3) for a robot's product MDP P = M × A (Def. 4.2):
// the robot knows, per (state, action), the support of Δ and the intended successors
// (Δ ≥ 1 − ε_i), and ε_i. So every intended successor gets [1 − ε_i, 1] and every other support
// state [0, ε_i] — tightened, when a choice has k ≥ 2 intended successors (possible only for
// ε_i ≥ 1/2), to [1 − ε_i, 1 − (k−1)(1 − ε_i)] and [0, 1 − k(1 − ε_i)], which Assumption 1 implies
// just the same. Absorbing product states (accepting, rejected) get a [1, 1] self-loop; the goal
// set is F⊗. All endpoints are exact rationals derived from ε_i.
//
//  - assumption1_dtmc: under a fixed stationary policy (π^ε, Def. 4.5): an interval DTMC over the
//    product states reachable under the policy from the given initial states (all when empty).
//  - assumption1_mdp: with every choice: an interval MDP, for the robust-optimal policy (maxmin).
// O(product states + transitions) time and memory.

#include <span>
#include <string>
#include <vector>

#include "twtlkit/mdp/labeled_mdp.hpp"
#include "twtlkit/mdp/pi_eps.hpp"
#include "twtlkit/mdp/product.hpp"
#include "twtlkit/verify/exact_number.hpp"
#include "twtlkit/verify/interval_model.hpp"

namespace twtlkit::verify {

struct ProductIntervalModel {
  IntervalModel model;
  std::vector<bool> goal;                      ///< F⊗, per model state
  std::vector<mdp::ProductState> product_of;   ///< product state of each model state
  std::vector<ModelState> model_of;            ///< per product state; invalid() when left out
  ExactNumber epsilon;                         ///< ε_i used

  [[nodiscard]] ModelState state(mdp::ProductState p) const { return model_of[p.index()]; }
};

/// The exact ε_i of a double written in decimal: the shortest decimal that reads back as the
/// same double (0.2 → 1/5), which is what a scenario file states; throws std::invalid_argument
/// outside [0, 1).
[[nodiscard]] ExactNumber exact_epsilon(double epsilon_estimate);

/// Name of a product state in interval models and certificates: "<mdp state name>|q<k>"
/// (with ",<k2>" for a tracked secondary DFA), "rejected" for the rejected state.
[[nodiscard]] std::string product_state_name(const mdp::ProductMdp& product,
                                             const mdp::LabeledMdp& mdp, mdp::ProductState p);

/// Interval DTMC of P under `policy`, restricted to the states reachable under it from
/// `initial` (every product state when empty). Throws std::invalid_argument when the policy's
/// size does not match the product, or ε_i contradicts the intended sets (k(1 − ε_i) > 1).
[[nodiscard]] ProductIntervalModel assumption1_dtmc(const mdp::ProductMdp& product,
                                                    const mdp::LabeledMdp& mdp,
                                                    const mdp::Policy& policy,
                                                    const ExactNumber& epsilon,
                                                    std::span<const mdp::ProductState> initial = {});

/// Interval MDP of P with all its choices (action names from the MDP, "loop" for the absorbing
/// self-loops), over the states reachable from `initial` (all when empty).
[[nodiscard]] ProductIntervalModel assumption1_mdp(const mdp::ProductMdp& product,
                                                   const mdp::LabeledMdp& mdp,
                                                   const ExactNumber& epsilon,
                                                   std::span<const mdp::ProductState> initial = {});

}  // namespace twtlkit::verify
