#pragma once
// The interval model in the PRISM language, so the same question can be put to PRISM (4.8+) or
// Storm: an interval DTMC becomes `dtmc` with interval updates `[lo,hi] : (s'=j)`, an interval MDP
// becomes `mdp` with one command per choice (action labels sanitized to identifiers). One
// variable s ∈ [0, n−1] numbers the states (names in comments), label "goal" marks the goal set,
// and the matching property is written as a comment (Pmin=?/Pmaxmin=? [ F<=K "goal" ]).
// Endpoints are the exact rationals written as PRISM expressions p/q. O(model size).

#include <cstdint>
#include <string>
#include <vector>

#include "twtlkit/verify/interval_model.hpp"
#include "twtlkit/verify/robust_reachability.hpp"

namespace twtlkit::verify {

/// PRISM source of the model; `initial` becomes the init value (ModelState::invalid() → 0),
/// `horizon` and `quantifier` only go into the property comment.
[[nodiscard]] std::string to_prism(const IntervalModel& model, const std::vector<bool>& goal,
                                   ModelState initial, std::uint32_t horizon, Quantifier quantifier,
                                   const std::string& origin);

}  // namespace twtlkit::verify
