// Exact rational helpers for alloc (see exact.hpp).
#include "exact.hpp"

#include <CGAL/Fraction_traits.h>
#include <CGAL/Interval_nt.h>

#include <cctype>
#include <cmath>
#include <limits>
#include <sstream>

namespace twtlkit::alloc::detail {
namespace {

using FT = CGAL::Fraction_traits<Q>;
using Z = FT::Numerator_type;

constexpr std::size_t kMaxTextLength = 2048;
constexpr long kMaxExponent = 2000;

// Integer arithmetic (no gcd per step, unlike rationals): parsing was ~13 % of a simulation run.
Z pow10(long k) {
  // Decimal texts have short fractions (certificates: ≤ 40 digits for 2^-40 grid points): keep those.
  static const std::vector<Z> small = [] {
    std::vector<Z> p(64, Z(1));
    for (std::size_t j = 1; j < p.size(); ++j) p[j] = p[j - 1] * Z(10);
    return p;
  }();
  if (k >= 0 && k < static_cast<long>(small.size())) return small[static_cast<std::size_t>(k)];
  Z result(1), base(10);
  while (k > 0) {
    if (k & 1) result *= base;
    base *= base;
    k >>= 1;
  }
  return result;
}

// Integer of a digit run, 9 digits at a time.
Z digits_value(std::string_view digits) {
  Z value(0);
  for (std::size_t i = 0; i < digits.size(); i += 9) {
    const std::size_t take = std::min<std::size_t>(9, digits.size() - i);
    long chunk = 0, scale = 1;
    for (std::size_t j = 0; j < take; ++j) {
      chunk = chunk * 10 + (digits[i + j] - '0');
      scale *= 10;
    }
    value = value * Z(scale) + Z(chunk);
  }
  return value;
}

Q ratio(const Z& num, const Z& den) { return FT::Compose()(num, den); }

bool all_digits(std::string_view s) {
  if (s.empty()) return false;
  for (char c : s)
    if (c < '0' || c > '9') return false;
  return true;
}

std::string z_text(const Z& z) {
  std::ostringstream out;
  out << z;
  return out.str();
}

}  // namespace

std::optional<Q> parse_q(std::string_view text) {
  if (text.empty() || text.size() > kMaxTextLength) return std::nullopt;
  bool negative = false;
  std::string_view body = text;
  if (body[0] == '-' || body[0] == '+') {
    negative = body[0] == '-';
    body.remove_prefix(1);
  }
  if (const auto slash = body.find('/'); slash != std::string_view::npos) {
    const auto num = body.substr(0, slash), den = body.substr(slash + 1);
    if (!all_digits(num) || !all_digits(den)) return std::nullopt;
    const Z d = digits_value(den);
    if (d == Z(0)) return std::nullopt;
    Q r = ratio(digits_value(num), d);
    return negative ? Q(-r) : r;
  }
  std::size_t i = 0;
  std::string digits;
  std::size_t int_digits = 0, frac_digits = 0;
  while (i < body.size() && std::isdigit(static_cast<unsigned char>(body[i]))) {
    digits += body[i++];
    ++int_digits;
  }
  if (i < body.size() && body[i] == '.') {
    ++i;
    while (i < body.size() && std::isdigit(static_cast<unsigned char>(body[i]))) {
      digits += body[i++];
      ++frac_digits;
    }
  }
  if (int_digits + frac_digits == 0) return std::nullopt;
  long exponent = 0;
  if (i < body.size() && (body[i] == 'e' || body[i] == 'E')) {
    ++i;
    bool exp_negative = false;
    if (i < body.size() && (body[i] == '-' || body[i] == '+')) {
      exp_negative = body[i] == '-';
      ++i;
    }
    if (i == body.size()) return std::nullopt;
    while (i < body.size() && std::isdigit(static_cast<unsigned char>(body[i]))) {
      exponent = exponent * 10 + (body[i++] - '0');
      if (exponent > kMaxExponent) return std::nullopt;
    }
    if (exp_negative) exponent = -exponent;
  }
  if (i != body.size()) return std::nullopt;
  const long scale = exponent - static_cast<long>(frac_digits);
  const Z mantissa = digits_value(digits);
  Q r = scale >= 0 ? Q(mantissa * pow10(scale)) : ratio(mantissa, pow10(-scale));
  return negative ? Q(-r) : r;
}

std::string q_text(const Q& q) {
  Z num, den;
  FT::Decompose()(q, num, den);
  if (den == Z(1)) return z_text(num);
  // Terminating decimal iff den = 2^a 5^b; then q = num·2^(k−a)·5^(k−b) / 10^k with k = max(a, b).
  // Counting stops past 80 (then it is p/q anyway): dividing a 600,000-bit denominator of an
  // N = 10,000 audit by 2 once per factor was quadratic.
  constexpr long kMaxDecimals = 80;
  Z d = den;
  long a = 0, b = 0;
  while (a <= kMaxDecimals && d % Z(2) == Z(0)) { d /= Z(2); ++a; }
  while (b <= kMaxDecimals && d % Z(5) == Z(0)) { d /= Z(5); ++b; }
  const long k = std::max(a, b);
  if (d == Z(1) && k <= kMaxDecimals) {
    Z scaled = num < Z(0) ? Z(-num) : num;
    for (long j = a; j < k; ++j) scaled *= Z(2);
    for (long j = b; j < k; ++j) scaled *= Z(5);
    std::string digits = z_text(scaled);
    if (digits.size() <= static_cast<std::size_t>(k)) digits.insert(0, static_cast<std::size_t>(k) - digits.size() + 1, '0');
    std::string out = num < Z(0) ? "-" : "";
    out += digits.substr(0, digits.size() - static_cast<std::size_t>(k));
    out += ".";
    out += digits.substr(digits.size() - static_cast<std::size_t>(k));
    return out;
  }
  return z_text(num) + "/" + z_text(den);
}

std::optional<std::string> q_text_within(const Q& q, std::size_t max_chars) {
  Z num, den;
  FT::Decompose()(q, num, den);
  const Z limit = pow10(static_cast<long>(max_chars / 2) - 2);  // "p/q", the sign and a decimal point fit
  if ((num < Z(0) ? Z(-num) : num) >= limit || den >= limit) return std::nullopt;
  return q_text(q);
}

double to_double(const Q& q) { return CGAL::to_double(q); }

double round_down(const Q& q) {
  double d = to_double(q);
  while (Q(d) > q) d = std::nextafter(d, -std::numeric_limits<double>::infinity());
  return d;
}

Q exact_task_margin(const std::vector<Q>& l_column, const std::vector<Q>& p_column, const Q& threshold) {
  // Π (1 − p·l) as (Π numerators)/(Π denominators) with balanced product trees: no gcd per step,
  // so N = 1000 factors cost a few big multiplications instead of N growing gcds.
  std::vector<Z> nums, dens;
  for (std::size_t i = 0; i < l_column.size(); ++i) {
    if (p_column[i] == 0 || l_column[i] == 0) continue;
    Z num, den;
    FT::Decompose()(Q(Q(1) - p_column[i] * l_column[i]), num, den);
    nums.push_back(std::move(num));
    dens.push_back(std::move(den));
  }
  const auto tree = [](std::vector<Z>& v) {
    if (v.empty()) return Z(1);
    while (v.size() > 1) {
      std::vector<Z> next;
      next.reserve((v.size() + 1) / 2);
      for (std::size_t j = 0; j + 1 < v.size(); j += 2) next.push_back(v[j] * v[j + 1]);
      if (v.size() % 2) next.push_back(v.back());
      v.swap(next);
    }
    return v[0];
  };
  const Z num = tree(nums), den = tree(dens);
  return Q(1) - Q(num) / Q(den) - threshold;
}

MarginFilter filter_task_margin(const AllocationProblem& problem, std::size_t k, const std::vector<double>& column) {
  using I = CGAL::Interval_nt<true>;  // protected: every operation rounds outward by itself
  constexpr double kSlack = 8 * std::numeric_limits<double>::epsilon();
  // validate() guarantees |exact − double| ≤ 4ε·max(1, |d|) plus the rounding of d; widen by 8ε.
  const auto enclose = [&](double v) {
    const double w = kSlack * std::max(1.0, std::fabs(v));
    return I(v) + I(-w, w);
  };
  I product(1.0);
  for (std::size_t i = 0; i < problem.num_robots(); ++i) {
    const double p = column[i];
    if (p == 0.0) continue;
    product *= I(1.0) - I(p) * enclose(problem.l(i, k));
  }
  const I margin = I(1.0) - product - enclose(problem.tasks[k].threshold.value);
  MarginFilter f;
  if (margin.inf() >= 0) {
    f.sign = MarginFilter::Sign::NonNegative;
    f.lower = margin.inf();
  } else if (margin.sup() < 0) {
    f.sign = MarginFilter::Sign::Negative;
  }
  return f;
}

ExactProblem exact_problem(const AllocationProblem& problem) {
  ExactProblem out;
  const std::size_t n = problem.num_robots(), k_count = problem.num_tasks();
  out.l.assign(k_count, std::vector<Q>(n));
  out.threshold.resize(k_count);
  for (std::size_t k = 0; k < k_count; ++k) {
    auto t = parse_q(problem.tasks[k].threshold.text);
    out.threshold[k] = t ? *t : q_of(problem.tasks[k].threshold.value);
    for (std::size_t i = 0; i < n; ++i) {
      auto l = parse_q(problem.l_exact(i, k).text);
      out.l[k][i] = l ? *l : q_of(problem.l(i, k));
    }
  }
  return out;
}

std::vector<Q> exact_margins(const ExactProblem& exact, const Allocation& allocation) {
  std::vector<Q> margins;
  margins.reserve(exact.threshold.size());
  std::vector<Q> column(allocation.robots);
  for (std::size_t k = 0; k < exact.threshold.size(); ++k) {
    for (std::size_t i = 0; i < allocation.robots; ++i) column[i] = q_of(allocation.at(i, k));
    margins.push_back(exact_task_margin(exact.l[k], column, exact.threshold[k]));
  }
  return margins;
}

bool exact_rows_ok(const Allocation& allocation) {
  for (std::size_t i = 0; i < allocation.robots; ++i) {
    Q sum(0);
    for (std::size_t k = 0; k < allocation.columns; ++k) {
      const double v = allocation.at(i, k);
      if (!std::isfinite(v) || v < 0) return false;
      sum += q_of(v);
    }
    if (sum != 1) return false;
  }
  return true;
}

}  // namespace twtlkit::alloc::detail
