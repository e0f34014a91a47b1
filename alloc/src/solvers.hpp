#pragma once
// Private interfaces between solve.cpp and the solver back ends (one heavy header each, in its own .cpp).
#include <chrono>
#include <cmath>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "twtlkit/alloc/problem.hpp"
#include "twtlkit/alloc/solve.hpp"

namespace twtlkit::alloc::detail {

/// Below this slack 1 − x·L the log is continued by its tangent (concave, so the continuation lies above
/// log and the constraint stays conservative); this keeps L = 1 finite.
inline constexpr double kLogFloor = 1e-10;

/// h(x) = log(1 − x·L) for 1 − xL ≥ kLogFloor, tangent continuation below (log(f) + (u − f)/f at
/// u = 1 − xL, f = kLogFloor), and h', h''. Inline: the solvers' inner loops call them per variable.
struct LogTermSlope {
  double d1, d2;
};
[[nodiscard]] inline double log_term_value(double x, double l) {
  const double u = 1.0 - x * l;
  return u >= kLogFloor ? std::log(u) : std::log(kLogFloor) + (u - kLogFloor) / kLogFloor;
}
/// h' and h'' without the logarithm (for derivatives at a point whose h is already known).
[[nodiscard]] inline LogTermSlope log_term_slope(double x, double l) {
  const double u = 1.0 - x * l;
  if (u >= kLogFloor) return {-l / u, -(l * l) / (u * u)};
  return {-l / kLogFloor, 0.0};
}


/// Result of a local solve (Ipopt or the own interior-point method).
struct LocalOutcome {
  bool converged = false;  ///< the solver reported success / acceptable level
  std::vector<double> x;   ///< N × (K+1)
  double objective = 0.0;
  std::string status;
  int iterations = 0;
  bool out_of_time = false;  ///< stopped at its deadline (its last iterate is in x)
};

/// Ipopt on the log form. rhs[k] = log(1 − P_k) − margin, or +inf for a vacuous task.
/// lo/hi (optional, N×(K+1)) restrict the box; start (optional) is the initial point (warm start).
/// Serialized by the global Ipopt mutex.
[[nodiscard]] LocalOutcome ipopt_solve(const AllocationProblem& problem, const std::vector<double>& rhs,
                                       const std::vector<double>* start, const std::vector<double>* lo,
                                       const std::vector<double>* hi, int max_iterations, double time_limit);

/// Options of the own interior-point method (interior_point.cpp). Cold starts use Ipopt's defaults
/// (μ₀ = 0.1, bound push 10⁻²); a warm start is pushed only slightly into the interior so that the
/// solve stays near the given point.
struct InteriorPointOptions {
  int max_iterations = 300;
  double tol = 1e-9;  ///< scaled KKT error at which the solve stops (Ipopt's `tol`)
  double mu_init = 0.1;
  double bound_push = 1e-2;
  double warm_mu_init = 1e-4;
  double warm_bound_push = 1e-6;
  double phase1_margin = 1e-3;  ///< phase 1 stops at max_r (g_r − c_r) < −phase1_margin
  /// The solve stops (status "time limit", its last iterate returned) once this point is passed.
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
};
/// Above this many non-vacuous tasks the dense K'×K' Schur complement is not worth it; use Ipopt.
inline constexpr std::size_t kInteriorPointMaxTasks = 64;

/// The own primal-dual interior-point method on the same log-form model as ipopt_solve (x ≥ 0 only,
/// no box). O(N·K'² + K'³) per iteration, reentrant (no global state), so solves may run in parallel.
/// rhs as for ipopt_solve; start (optional, N×(K+1)) is a warm start.
[[nodiscard]] LocalOutcome interior_point_solve(const AllocationProblem& problem, const std::vector<double>& rhs,
                                                const std::vector<double>* start,
                                                const InteriorPointOptions& options);

struct MilpOutcome {
  enum class Status { Optimal, Infeasible, Limit, Error } status = Status::Error;
  std::vector<double> x;  ///< N × (K+1), 0/1
  double objective = 0.0, bound = 0.0;
  std::uint64_t nodes = 0;
};
/// Cbc on the deterministic 0–1 program with cover rows Σ w·x ≥ b[k] (b[k] ≤ 0 means vacuous).
/// Cbc checks time_limit only while branching: its root work can overrun a small limit.
[[nodiscard]] MilpOutcome cbc_solve(const AllocationProblem& problem, const std::vector<double>& b, double time_limit);

struct GlobalOptions {
  double gap = 1e-6;
  double time_limit = 60.0;
  bool feasibility_only = false;  ///< stop at the first exactly feasible point
  std::function<void(const SearchProgress&)> progress = {};  ///< see SolveOptions::progress
  std::uint64_t node_limit = 0;   ///< stop after this many nodes (0: no limit); 1 = the root relaxation only
};
struct GlobalOutcome {
  std::optional<Allocation> incumbent;  ///< exactly feasible
  double objective = 0.0;
  double upper_bound = 0.0;
  bool infeasible = false;   ///< proven: every node's relaxation infeasible
  bool finished = false;     ///< gap reached (or tree exhausted)
  std::uint64_t nodes = 0;
  std::uint64_t tightened = 0;  ///< variable bounds tightened by reduced costs
};
/// Spatial branch and bound (global.cpp). `start` is an exactly feasible allocation or nullptr.
[[nodiscard]] GlobalOutcome global_solve(const AllocationProblem& problem, const Allocation* start,
                                         const GlobalOptions& options);

/// Rounds a float point onto the 2^-40 grid (rows sum to exactly 1) and repairs (4) exactly by moving
/// mass from the virtual task to the best robot of a violated task; nullopt when that fails. (solve.cpp)
[[nodiscard]] std::optional<Allocation> round_and_repair(const AllocationProblem& problem, const std::vector<double>& x);

}  // namespace twtlkit::alloc::detail
