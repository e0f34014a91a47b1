// The exact check of (4) (check_allocation_exact, used on every solver answer) is decided by an
// interval filter first and by rationals when the filter is inconclusive. This test builds thresholds
// whose margin is EXACTLY zero, or ±10^-40 from zero — differences no double can see — and compares the
// verdict with an independent rational computation in the test (CGAL's Exact_rational, own decimal
// printing); plus random allocations against the same oracle.
#include <gtest/gtest.h>

#include <CGAL/Exact_rational.h>
#include <CGAL/Fraction_traits.h>

#include <cmath>
#include <sstream>
#include <string>

#include "twtlkit/alloc/problem.hpp"
#include "twtlkit/alloc/solve.hpp"

namespace {

using namespace twtlkit::alloc;
using Q = CGAL::Exact_rational;
using FT = CGAL::Fraction_traits<Q>;
using Z = FT::Numerator_type;

struct Rng {
  std::uint64_t s;
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  int below(int n) { return static_cast<int>(next() % static_cast<std::uint64_t>(n)); }
};

// Exact decimal text of a rational whose denominator divides a power of ten (≥ 0).
std::string decimal_text(const Q& q) {
  Z num, den;
  FT::Decompose()(q, num, den);
  Z scale(1);
  int digits = 0;
  while (Z(scale % den) != Z(0)) {
    scale *= Z(10);
    ++digits;
    if (digits > 400) throw std::logic_error("not a terminating decimal");
  }
  std::ostringstream out;
  out << Z(num * Z(scale / den));
  std::string s = out.str();
  if (digits == 0) return s;
  if (static_cast<int>(s.size()) <= digits) s.insert(0, static_cast<std::size_t>(digits) + 1 - s.size(), '0');
  s.insert(s.size() - static_cast<std::size_t>(digits), ".");
  return s;
}

Q q_of_decimal(int value, int digits) {  // value · 10^-digits
  Z den(1);
  for (int d = 0; d < digits; ++d) den *= Z(10);
  return FT::Compose()(Z(value), den);
}

TEST(ExactCheck, ThresholdsAtTheExactMarginAndOneHairAway) {
  Rng rng{42};
  const Q hair = q_of_decimal(1, 40);
  int cases = 0;
  for (int c = 0; c < 300; ++c) {
    const std::size_t n = 1 + static_cast<std::size_t>(rng.below(6));
    std::vector<std::string> robots;
    std::vector<double> value, lower, p(n);
    std::vector<Q> l_exact(n), p_exact(n);
    Q miss(1);
    for (std::size_t i = 0; i < n; ++i) {
      robots.push_back("r" + std::to_string(i));
      const int l4 = 1 + rng.below(10000);  // L = l4 / 10^4 ∈ (0, 1]
      l_exact[i] = q_of_decimal(l4, 4);
      lower.push_back(CGAL::to_double(l_exact[i]));
      const int p10 = rng.below(1025);  // P = p10 / 2^10 ∈ [0, 1], exact in double
      p[i] = p10 / 1024.0;
      p_exact[i] = Q(p[i]);
      miss *= Q(1) - p_exact[i] * l_exact[i];
      value.insert(value.end(), {1.0, 0.0});
    }
    const Q zero_margin_threshold = Q(1) - miss;  // exact margin 0 (a terminating decimal)
    if (!(zero_margin_threshold > hair) || !(zero_margin_threshold + hair < Q(1))) continue;
    AllocationProblem problem = make_problem("hair", {"a"}, {0.5}, robots, value, lower);
    for (std::size_t i = 0; i < n; ++i) problem.lower_bound[i].text = decimal_text(l_exact[i]);
    Allocation a{n, 2, {}};
    for (std::size_t i = 0; i < n; ++i) a.p.insert(a.p.end(), {p[i], 1.0 - p[i]});
    struct Probe {
      Q threshold;
      bool feasible;
    };
    // The stored doubles may be off from their texts by as much as validate() allows (4ε for values
    // in [0, 1]); the adversarial direction is L's double above its text and P_k's below. Each
    // combination of shifts by exactly 4ε = 2^-50 (exact for values below 1) is probed.
    const double shift = std::ldexp(1.0, -50);
    for (int l_shift : {-1, 0, 1})
      for (int t_shift : {-1, 0, 1})
        for (const Probe& probe : {Probe{zero_margin_threshold, true}, Probe{zero_margin_threshold - hair, true},
                                   Probe{zero_margin_threshold + hair, false}}) {
          for (std::size_t i = 0; i < n; ++i) {
            const double d = CGAL::to_double(l_exact[i]);
            const double moved = d + l_shift * shift;
            problem.lower_bound[i].value = moved >= 0.0 && moved <= 1.0 ? moved : d;
          }
          const double t = CGAL::to_double(probe.threshold);
          problem.tasks[0].threshold = ExactValue{t + t_shift * shift, decimal_text(probe.threshold)};
          ASSERT_FALSE(validate(problem).has_value()) << *validate(problem);
          const ExactCheck check = check_allocation_exact(problem, a);
          EXPECT_TRUE(check.rows_ok);
          EXPECT_EQ(check.constraints_ok, probe.feasible)
              << "case " << c << " threshold " << problem.tasks[0].threshold.text << " shifts " << l_shift << "," << t_shift;
          ASSERT_EQ(check.margin.size(), 1u);
          // The reported margin is a lower bound on the exact one (here 0 or ±10^-40).
          EXPECT_LE(Q(check.margin[0]), zero_margin_threshold - probe.threshold) << "case " << c;
        }
    ++cases;
  }
  EXPECT_GE(cases, 200);
}

TEST(ExactCheck, RandomAllocationsAgreeWithRationals) {
  // Margins far from zero are settled by the filter; its verdicts and lower bounds must match.
  Rng rng{7};
  for (int c = 0; c < 300; ++c) {
    const std::size_t n = 1 + static_cast<std::size_t>(rng.below(8)), k_count = 1 + static_cast<std::size_t>(rng.below(3));
    std::vector<std::string> robots, tasks;
    std::vector<double> value, lower, thresholds;
    for (std::size_t k = 0; k < k_count; ++k) {
      tasks.push_back("t" + std::to_string(k));
      thresholds.push_back(rng.below(9000) / 10000.0);
    }
    for (std::size_t i = 0; i < n; ++i) {
      robots.push_back("r" + std::to_string(i));
      for (std::size_t k = 0; k < k_count; ++k) lower.push_back(rng.below(10001) / 10000.0);
      for (std::size_t k = 0; k <= k_count; ++k) value.push_back(1.0);
    }
    const AllocationProblem problem = make_problem("rand", tasks, thresholds, robots, value, lower);
    Allocation a{n, k_count + 1, std::vector<double>(n * (k_count + 1), 0.0)};
    for (std::size_t i = 0; i < n; ++i) {
      int left = 1024;
      for (std::size_t k = 0; k < k_count; ++k) {
        const int take = rng.below(left + 1);
        a.at(i, k) = take / 1024.0;
        left -= take;
      }
      a.at(i, k_count) = left / 1024.0;
    }
    const ExactCheck check = check_allocation_exact(problem, a);
    bool all = true;
    for (std::size_t k = 0; k < k_count; ++k) {
      // make_problem's exact inputs are the doubles' exact values.
      Q miss(1);
      for (std::size_t i = 0; i < n; ++i) miss *= Q(1) - Q(a.at(i, k)) * Q(problem.l(i, k));
      const Q margin = Q(1) - miss - Q(thresholds[k]);
      all = all && margin >= Q(0);
      EXPECT_LE(Q(check.margin[k]), margin) << "case " << c << " task " << k;
      EXPECT_LE(CGAL::to_double(margin) - check.margin[k], 1e-12) << "case " << c << " task " << k;
    }
    EXPECT_EQ(check.constraints_ok, all) << "case " << c;
  }
}

}  // namespace
