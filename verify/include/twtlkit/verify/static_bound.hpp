#pragma once
// The static lower bound of paper §4.2 A: for a robot (its product MDP P = M × A_k, ε_i) and a
// task horizon T, for every start cell s the minimum, over all transition probabilities
// consistent with Assumption 1, of Pr(reach F⊗ within T steps from (s, δ(q0, l(s)))) under the
// stationary policy π^ε — and the robust-optimal value (max over policies of that min; the best
// bound any policy can certify) with the gap between the two. Nature is allowed to pick a
// different consistent distribution at every step (interval-MDP semantics), which can only lower
// the minimum, so the bound also holds for the fixed unknown Δ of the paper.
// Cost: two robust_reachability runs, O(T · transitions · log d).

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "twtlkit/mdp/pi_eps.hpp"
#include "twtlkit/mdp/product.hpp"
#include "twtlkit/verify/product_interval.hpp"
#include "twtlkit/verify/robust_reachability.hpp"

namespace twtlkit::verify {

struct StaticBoundOptions {
  bool pi_eps = true;          ///< bound under π^ε (interval DTMC)
  bool robust_optimal = true;  ///< robust-optimal maxmin value (interval MDP)
  bool keep_models = false;    ///< keep the interval models (for certificates)
};

struct StartBound {
  mdp::MdpState start;           ///< the start cell's MDP state
  mdp::ProductState initial;     ///< its initial product state
  double pi_eps = 0;             ///< sound lower bound under π^ε (when computed)
  double robust_optimal = 0;     ///< sound lower bound of the robust-optimal value (when computed)
};

struct StaticBound {
  std::uint32_t horizon = 0;
  ExactNumber epsilon;
  std::vector<StartBound> starts;
  std::size_t dtmc_states = 0, dtmc_transitions = 0;  ///< interval DTMC under π^ε
  std::size_t imdp_states = 0, imdp_transitions = 0;  ///< interval MDP (robust-optimal)
  std::optional<ProductIntervalModel> dtmc, imdp;     ///< with keep_models
};

/// Static lower bounds for the given start cells (they must be initial states of `product`).
/// Throws std::invalid_argument for a start without an initial product state.
[[nodiscard]] StaticBound static_lower_bound(const mdp::ProductMdp& product,
                                             const mdp::LabeledMdp& mdp,
                                             const mdp::Policy& pi_eps,
                                             const ExactNumber& epsilon, std::uint32_t horizon,
                                             std::span<const mdp::MdpState> starts,
                                             const StaticBoundOptions& options = {});

}  // namespace twtlkit::verify
