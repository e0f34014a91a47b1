#pragma once
// Private to the simulation: the static lower bound of Alg. 2 line 6 for every start cell, i.e. the
// minimum over all transition probabilities consistent with Assumption 1 for ε_i of the probability
// of reaching F⊗ within T steps under π^ε, from each initial product state — verify's
// static_lower_bound (sound directed rounding) over every start. O(T · product transitions · log d).

#include <cstdint>
#include <vector>

#include "twtlkit/mdp/pi_eps.hpp"
#include "twtlkit/mdp/product.hpp"

namespace twtlkit::alloc {

/// Per MDP state s: the sound static lower bound from product.initial_state(s) within `horizon`
/// steps (0 when s has no initial product state).
[[nodiscard]] std::vector<double> static_bounds_from_every_start(const mdp::ProductMdp& product,
                                                                 const mdp::LabeledMdp& mdp,
                                                                 const mdp::Policy& policy,
                                                                 std::uint64_t horizon);

}  // namespace twtlkit::alloc
