#pragma once
// Letters of the alphabet 2^AP as bitmasks: bit i set means the i-th proposition of an ordered
// proposition list holds (for a formula, the list is logic::propositions(φ), sorted by name).
// A word is a sequence of letters, one per time step.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace twtlkit::logic {

using Letter = std::uint32_t;
using Word = std::vector<Letter>;

/// Dense DFA tables have 2^|AP| columns, so formulas over more propositions are rejected with a
/// clear message instead of exhausting memory.
inline constexpr std::size_t kMaxPropositions = 16;

/// Bit index of `name` in the ordered list `propositions`, or nullopt.
[[nodiscard]] inline std::optional<std::size_t> proposition_bit(
    const std::vector<std::string>& propositions, std::string_view name) {
  for (std::size_t i = 0; i < propositions.size(); ++i)
    if (propositions[i] == name) return i;
  return std::nullopt;
}

/// True when the proposition at `bit` holds in `letter`.
[[nodiscard]] constexpr bool holds(Letter letter, std::size_t bit) { return (letter >> bit) & 1u; }

}  // namespace twtlkit::logic
