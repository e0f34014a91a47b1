#pragma once
// The exact path: the same robust step-bounded reachability as robust_reachability.hpp, computed
// in exact rational arithmetic (CGAL::Exact_rational inside the .cpp) by an independent code path
// — the textbook greedy form of the Bellman row (start at the lower bounds, sort successors by
// exact value, hand the remaining mass to the worst/best ones), no layer-cake formula, no double.
// The audit of certificates uses only this path, so a bug in the fast path cannot hide itself.
// Cost: O(K · transitions · log d) rational operations; the numbers grow with K (their
// denominators are products of the model's denominators), so this is for audits and tests,
// not for large sweeps.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "twtlkit/verify/interval_model.hpp"
#include "twtlkit/verify/robust_reachability.hpp"

namespace twtlkit::verify {

struct ExactReachabilityResult {
  Quantifier quantifier = Quantifier::Min;
  std::vector<std::uint32_t> horizons;  ///< as requested
  std::vector<ModelState> states;       ///< the states reported (all when none were asked for)
  /// values[i][j]: exact V_{horizons[i]}(states[j]).
  std::vector<std::vector<ExactNumber>> values;
  std::uint32_t max_horizon = 0;
  /// Same layout as ReachabilityResult::policy (choice per remaining steps and state), when asked.
  std::vector<std::uint32_t> policy;
};

/// Exact V_K for K in `horizons`, reported for `report` (all states if empty). Same quantifier
/// semantics and errors as robust_reachability().
[[nodiscard]] ExactReachabilityResult exact_robust_reachability(
    const IntervalModel& model, const std::vector<bool>& goal,
    std::span<const std::uint32_t> horizons, Quantifier quantifier,
    std::span<const ModelState> report = {}, bool record_policy = false);

/// Re-checks every row exactly (0 ≤ lo ≤ hi ≤ 1, Σ lo ≤ 1 ≤ Σ hi, no repeated successor),
/// independently of the builder; returns one message per violation ("state 's' action 'a': …").
[[nodiscard]] std::vector<std::string> exact_validate(const IntervalModel& model);

}  // namespace twtlkit::verify
