#pragma once
// Seeded random TWTL formulas and words for property tests (shared by the logic and automata
// suites). Every generated formula is valid for the parser: windows satisfy a ≤ b and
// b − a ≥ ‖φ‖ (so they are satisfiable), holds and windows are small, only the given
// propositions occur, and no general Negation node is produced (only negated atoms).
//
// Usage:
//   std::mt19937_64 rng(seed);
//   RandomFormulaOptions options;           // or {max_depth, max_duration, max_window, {"a","b"}}
//   FormulaRef f = random_formula(rng, options);
//   Word w = random_word(rng, f_props.size(), length);

#include <cstddef>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "twtlkit/logic/formula.hpp"
#include "twtlkit/logic/letter.hpp"

namespace twtlkit::test {

struct RandomFormulaOptions {
  int max_depth = 3;                 ///< operator nesting below the root (0: a single hold)
  logic::Duration max_duration = 2;  ///< largest d of H^d
  logic::Duration max_window = 3;  ///< largest a of a window and largest slack b − a − ‖φ‖
  std::vector<std::string> propositions = {"a", "b"};
  bool allow_constants = true;  ///< also produce `true`, `false`, H^d true
};

namespace detail {
inline std::uint64_t uniform(std::mt19937_64& rng, std::uint64_t lo, std::uint64_t hi) {
  return std::uniform_int_distribution<std::uint64_t>(lo, hi)(rng);
}

inline logic::FormulaRef random_hold(std::mt19937_64& rng, const RandomFormulaOptions& o) {
  const auto d = static_cast<logic::Duration>(uniform(rng, 0, o.max_duration));
  const bool negated = uniform(rng, 0, 3) == 0;
  if (o.propositions.empty() || (o.allow_constants && uniform(rng, 0, 9) == 0)) {
    // Mostly `true`; occasionally the unsatisfiable H^d !true.
    return logic::make_hold(d, std::nullopt, uniform(rng, 0, 3) == 0);
  }
  const auto p = o.propositions[uniform(rng, 0, o.propositions.size() - 1)];
  return logic::make_hold(d, p, negated);
}
}  // namespace detail

/// A random valid formula of AST depth at most options.max_depth + 1.
inline logic::FormulaRef random_formula(std::mt19937_64& rng, const RandomFormulaOptions& options,
                                        int depth = 0) {
  using detail::uniform;
  // Leaves become likelier with depth, so formulas have mixed shapes.
  if (depth >= options.max_depth || uniform(rng, 0, 9) < static_cast<std::uint64_t>(2 + 2 * depth))
    return detail::random_hold(rng, options);
  switch (uniform(rng, 0, 4)) {
    case 0:
      return logic::make_and(random_formula(rng, options, depth + 1),
                             random_formula(rng, options, depth + 1));
    case 1:
      return logic::make_or(random_formula(rng, options, depth + 1),
                            random_formula(rng, options, depth + 1));
    case 2:
      return logic::make_concat(random_formula(rng, options, depth + 1),
                                random_formula(rng, options, depth + 1));
    default: {
      auto inner = random_formula(rng, options, depth + 1);
      const auto bound = static_cast<logic::Duration>(logic::time_bound(*inner));
      const auto a = static_cast<logic::Duration>(uniform(rng, 0, options.max_window));
      const auto slack = static_cast<logic::Duration>(uniform(rng, 0, options.max_window));
      return logic::make_within(std::move(inner), a, a + bound + slack);
    }
  }
}

/// A uniformly random word of `length` letters over `num_propositions` propositions.
inline logic::Word random_word(std::mt19937_64& rng, std::size_t num_propositions,
                               std::size_t length) {
  logic::Word w(length);
  const logic::Letter mask =
      num_propositions >= 32 ? ~logic::Letter{0} : ((logic::Letter{1} << num_propositions) - 1);
  for (auto& letter : w)
    letter = static_cast<logic::Letter>(detail::uniform(rng, 0, 0xFFFFFFFFu)) & mask;
  return w;
}

}  // namespace twtlkit::test
