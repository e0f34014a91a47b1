// Full-precision, directed decimal printing of probabilities (see probability_text.hpp).
#include "twtlkit/verify/probability_text.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "rational.hpp"

namespace twtlkit::verify {
namespace {

using detail::Rational;
using FT = CGAL::Fraction_traits<Rational>;
using Integer = FT::Numerator_type;

Rational power_of_ten(int k) {  // 10^k for any integer k
  Rational p(1);
  for (int i = 0; i < std::abs(k); ++i) p *= Rational(10);
  return k >= 0 ? p : Rational(1) / p;
}

// ⌊q⌋ or ⌈q⌉ as an integer.
Integer round_integer(const Rational& q, bool up) {
  Integer num;
  FT::Denominator_type den;
  FT::Decompose()(q, num, den);
  if (den < FT::Denominator_type(0)) {
    num = -num;
    den = -den;
  }
  Integer whole = num / den;  // truncates toward zero
  if (whole * den > num) whole = whole - Integer(1);  // now ⌊q⌋
  if (up && whole * den != num) whole = whole + Integer(1);
  return whole;
}

std::string digits_of(const Integer& n) {
  std::ostringstream out;
  out << n;
  return out.str();
}

std::string format(const Rational& q, bool round_up, int significant) {
  if (q == Rational(0)) return "0";
  const bool negative = q < Rational(0);
  const Rational a = negative ? -q : q;
  // Rounding |q| toward zero or away from it gives q's rounding down or up by the sign.
  const bool away = negative ? !round_up : round_up;
  // E = ⌊log10 a⌋: 10^E ≤ a < 10^(E+1).
  // Start from the double's estimate (exact for all but the last step), then make it exact.
  const double approx = CGAL::to_double(a);
  int e = approx > 0 && std::isfinite(approx) ? static_cast<int>(std::floor(std::log10(approx))) : 0;
  while (a >= power_of_ten(e + 1)) ++e;
  while (a < power_of_ten(e)) --e;
  // N = a / 10^(E − s + 1) rounded: s digits (or 10^s after rounding up: one more power).
  Integer n = round_integer(a / power_of_ten(e - significant + 1), away);
  std::string d = digits_of(n);
  if (static_cast<int>(d.size()) > significant) {  // 99…9 rounded up to 10…0
    ++e;
    d.pop_back();
  }
  // d holds `significant` digits; value = 0.d × 10^(e+1).
  std::string out = negative ? "-" : "";
  if (e >= -5 && e < 15) {
    if (e >= 0) {
      std::string whole = d.substr(0, static_cast<std::size_t>(e + 1));
      std::string frac = d.substr(static_cast<std::size_t>(e + 1));
      while (!frac.empty() && frac.back() == '0') frac.pop_back();
      out += whole;
      if (!frac.empty()) out += "." + frac;
    } else {
      std::string frac(static_cast<std::size_t>(-e - 1), '0');
      frac += d;
      while (!frac.empty() && frac.back() == '0') frac.pop_back();
      out += "0." + frac;
    }
    return out;
  }
  std::string mantissa = d.substr(0, 1);
  std::string rest = d.substr(1);
  while (!rest.empty() && rest.back() == '0') rest.pop_back();
  if (!rest.empty()) mantissa += "." + rest;
  return out + mantissa + "e" + (e < 0 ? "-" : "+") + std::to_string(std::abs(e));
}

}  // namespace

std::string probability_text(double value, Rounding direction, int significant) {
  return probability_text(exact_from_double(value), direction, significant);
}

std::string probability_text(const ExactNumber& value, Rounding direction, int significant) {
  return format(detail::from_text(value.text), direction == Rounding::Up, std::clamp(significant, 15, 40));
}

std::string shortest_decimal(double value) {
  char buffer[64];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
  if (ec != std::errc()) throw std::invalid_argument("shortest_decimal: cannot print");
  return std::string(buffer, end);
}

}  // namespace twtlkit::verify
