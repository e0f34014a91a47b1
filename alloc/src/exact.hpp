#pragma once
// Private exact-arithmetic helpers of alloc (CGAL::Exact_rational). Only alloc/src/*.cpp include this.
// The audit path (audit.cpp) uses these parsers but none of the solver code.

#include <CGAL/Exact_rational.h>

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "twtlkit/alloc/problem.hpp"

namespace twtlkit::alloc::detail {

using Q = CGAL::Exact_rational;

/// Decimal text ("0.95", "1e-3", "-2") or "p/q"; nullopt when malformed or absurdly long.
[[nodiscard]] std::optional<Q> parse_q(std::string_view text);

/// Human-readable exact text: a terminating decimal when the expansion has at most 80 digits, else "p/q".
[[nodiscard]] std::string q_text(const Q& q);

/// The exact value of a double (every finite double is a rational).
[[nodiscard]] inline Q q_of(double v) { return Q(v); }

/// Nearest double (round to nearest is not guaranteed; within one ulp).
/// q_text(q) when it has at most about max_chars characters, decided before converting (at N = 10,000
/// an audit margin has ~10⁵ digits); nullopt otherwise.
[[nodiscard]] std::optional<std::string> q_text_within(const Q& q, std::size_t max_chars);
[[nodiscard]] double to_double(const Q& q);
/// Largest double ≤ q.
[[nodiscard]] double round_down(const Q& q);

/// Exact (4) for one task: 1 − Π_i (1 − P[i][k]·L[i][k]) − P_k, with L and P_k exact.
/// Products skip robots with P[i][k] = 0. O(N) rational multiplications.
[[nodiscard]] Q exact_task_margin(const std::vector<Q>& l_column, const std::vector<Q>& p_column,
                                  const Q& threshold);

/// Cached exact values of a problem's lower bounds (column-major per task) and thresholds.
struct ExactProblem {
  std::vector<std::vector<Q>> l;  ///< l[k][i]
  std::vector<Q> threshold;       ///< threshold[k]
};
[[nodiscard]] ExactProblem exact_problem(const AllocationProblem& problem);

/// Exact margins of (4) for every task of `allocation` (task k, column k).
[[nodiscard]] std::vector<Q> exact_margins(const ExactProblem& exact, const Allocation& allocation);

/// Certified filter for the sign of the (4) margin of task k, in interval arithmetic with outward
/// rounding (CGAL::Interval_nt). Sound only for a problem that passed validate(): each exact input
/// is then within 8 ulp-scaled ε of its double, which the enclosure widens by. O(N).
struct MarginFilter {
  enum class Sign { NonNegative, Negative, Unknown } sign = Sign::Unknown;
  double lower = 0.0;  ///< a guaranteed lower bound on the exact margin (meaningful when NonNegative)
};
/// `column(i)` is P[i][k] (exact doubles); k indexes the problem's tasks.
[[nodiscard]] MarginFilter filter_task_margin(const AllocationProblem& problem, std::size_t k,
                                              const std::vector<double>& column);

/// The exact values of a problem, parsed on first use (most checks are settled by the filter).
class LazyExactProblem {
 public:
  explicit LazyExactProblem(const AllocationProblem& problem) : problem_(problem) {}
  const ExactProblem& get() {
    if (!exact_) exact_ = exact_problem(problem_);
    return *exact_;
  }

 private:
  const AllocationProblem& problem_;
  std::optional<ExactProblem> exact_;
};

/// round_and_repair (solvers.hpp) with the problem's exact values computed once by the caller.
[[nodiscard]] std::optional<Allocation> round_and_repair(const AllocationProblem& problem, LazyExactProblem& exact,
                                                         const std::vector<double>& x);

/// True iff every row of `allocation` sums to exactly 1 and every entry is ≥ 0 (in rationals).
[[nodiscard]] bool exact_rows_ok(const Allocation& allocation);

}  // namespace twtlkit::alloc::detail
