#pragma once
// The stationary policy π^ε (paper Def. 4.5, eq. 8; Alg. 1 lines 4–6):
//   π^ε(p) = argmin_a D_min(p, a),  D_min(p, a) = min over intended successors p' of D(p'),
// one deterministic action per product state. Tie-breaking: among the minimizing choices the one
// with the LOWEST action index (choices are sorted by action, so the first). A state whose every
// choice has D_min = ∞ gets its lowest-index action too (for grids: the first enabled move in the
// order N NE E SE S SW W NW Stay); absorbing states get their self-loop.
// O(product choices + transitions).
//
// Normal vs relaxed DFA (issue 3). π^ε may be computed on M × A_normal or on the much smaller
// M × A_relaxed (Table 2: 91 vs 7 DFA states; on the paper grid 1.5–2.2 k vs 166–184 product
// states, ~1.8 ms vs ~35 µs to build the product and π^ε, see bench/mdp_bench.cpp). What they
// certify differs: the relaxed DFA ignores deadlines (every window read as [a, ∞)), so a bound
// computed on M × A_relaxed would bound the probability of satisfying SOME relaxation φ(τ), not φ.
// The exact task is always judged on the normal DFA: run the relaxed policy on the pair product
// M × A_normal × A_relaxed (build_product(mdp, normal, relaxed) + policy_from_secondary) and
// evaluate the bound there. The pair product has exactly as many reachable states as
// M × A_normal on the paper scenario, so the relaxed DFA saves only the policy computation; the
// two policies agree on 71–81 % of the live states (mdp_bench's same_action_frac counter).

#include <vector>

#include "twtlkit/mdp/distance.hpp"
#include "twtlkit/mdp/product.hpp"

namespace twtlkit::mdp {

/// A deterministic stationary policy on one ProductMdp: one choice per product state.
struct Policy {
  std::vector<ProductChoice> choice;  ///< indexed by ProductState::index()

  [[nodiscard]] ProductChoice at(ProductState p) const { return choice[p.index()]; }
};

/// π^ε from precomputed distances (distance_to_accepting(product)).
[[nodiscard]] Policy pi_eps_policy(const ProductMdp& product, const std::vector<std::uint32_t>& distance);

/// π^ε, computing the distances itself.
[[nodiscard]] Policy pi_eps_policy(const ProductMdp& product);

/// Transfers a policy computed on `secondary_product` = M × A2 to `pair` = M × A1 × A2 (built by
/// build_product(mdp, A1, A2) from the SAME mdp and A2): at (s, q1, q2) it takes the action the
/// secondary policy takes at (s, q2). So a π^ε computed on the small relaxed-DFA product runs on, and
/// is evaluated exactly over, the normal-DFA semantics. Where that is undefined — A2 has rejected,
/// (s, q2) is absorbing in the secondary product (A2 accepted before A1), or is not in it — the pair
/// state takes its lowest-index action (absorbing pair states their self-loop). Throws
/// std::invalid_argument when `pair` has no secondary DFA or the policy size does not match.
/// O(pair states · log).
[[nodiscard]] Policy policy_from_secondary(const ProductMdp& pair, const ProductMdp& secondary_product,
                                           const Policy& secondary_policy);

}  // namespace twtlkit::mdp
