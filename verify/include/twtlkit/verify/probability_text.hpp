#pragma once
// Printing probabilities at full precision, rounded in the sound direction (issue 13 §5).
//
// A bound printed with a fixed number of decimals loses a small value's digits (1.2799…e-14 was
// printed 0.00000000000001279) and cannot tell 1 − 10⁻¹⁰ from 1 in a table. probability_text
// keeps `significant` significant digits (17 by default: every double is then told apart from its
// neighbours; at least 15 are kept whatever is asked) and rounds the decimal toward −∞ for a
// lower bound (never above the number it prints) or toward +∞ for an upper bound. Plain notation
// for 10⁻⁵ ≤ |x| < 10¹⁵ ("0.59999999999999997"), scientific otherwise ("1.2799999999999999e-14");
// trailing zeros dropped; both are valid JSON numbers. Exact rational arithmetic, O(digits²).

#include <string>

#include "twtlkit/verify/exact_number.hpp"

namespace twtlkit::verify {

/// Which way a printed bound may move: Down for lower bounds, Up for upper bounds.
enum class Rounding { Down, Up };

/// The decimal text of `value` (finite) with `significant` significant digits (clamped to
/// [15, 40]), rounded in `direction`. Throws std::invalid_argument for NaN or infinity.
[[nodiscard]] std::string probability_text(double value, Rounding direction, int significant = 17);

/// The shortest decimal that reads back as `value` (std::to_chars): how an input such as a
/// scenario's P_k or ε_i was written in every ordinary case ("0.7", not the double's exact
/// 0.6999999999999999555…). Not a rounding in either direction: the text names the double itself.
[[nodiscard]] std::string shortest_decimal(double value);

/// The same for an exact value (e.g. a certificate's claimed rational).
[[nodiscard]] std::string probability_text(const ExactNumber& value, Rounding direction,
                                           int significant = 17);

}  // namespace twtlkit::verify
