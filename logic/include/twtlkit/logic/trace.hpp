#pragma once
// Reading finite words (traces) from text, for `twtlkit monitor` and tests.
//
// Format: one time step per line; the propositions true at that step, separated by blanks and/or
// commas; an empty (or blank) line is a step where no proposition holds. `#` starts a comment: a
// line whose first non-blank character is `#` is not a step, and a trailing comment is ignored.
// The text after the last newline is a step only if it is not empty. O(|text| · |props|).

#include <cstddef>
#include <string_view>
#include <vector>

#include "twtlkit/logic/diagnostic.hpp"
#include "twtlkit/logic/letter.hpp"

namespace twtlkit::logic {

struct TraceResult {
  Word word;                ///< one letter per step over `props` (valid only without errors)
  Diagnostics diagnostics;  ///< unknown or malformed proposition names, located file:line:col
};

/// Bad names listed one by one at most; one more error counts the rest and locates the first.
inline constexpr std::size_t kMaxTraceErrors = 100;

/// Parses a trace over the ordered proposition list `props` (at most 32 names). A name not in
/// `props` is an error naming the known propositions.
[[nodiscard]] TraceResult parse_trace(std::string_view text, std::string_view file_name,
                                      const std::vector<std::string>& props);

}  // namespace twtlkit::logic
