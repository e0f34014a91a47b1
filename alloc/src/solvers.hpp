#pragma once
// Private interfaces between solve.cpp and the solver back ends (one heavy header each, in its own .cpp).
#include <optional>
#include <string>
#include <vector>

#include "twtlkit/alloc/problem.hpp"

namespace twtlkit::alloc::detail {

/// Below this slack 1 − x·L the log is continued by its tangent (concave, so the continuation lies above
/// log and the constraint stays conservative); this keeps L = 1 finite.
inline constexpr double kLogFloor = 1e-10;

/// h(x) = log(1 − x·L) for 1 − xL ≥ kLogFloor, tangent continuation below; h' and h''.
struct LogTerm {
  double value, d1, d2;
};
[[nodiscard]] LogTerm log_term(double x, double l);

struct IpoptOutcome {
  bool converged = false;  ///< Ipopt reported success / acceptable level
  std::vector<double> x;   ///< N × (K+1)
  double objective = 0.0;
  std::string status;
  int iterations = 0;
};

/// Ipopt on the log form. rhs[k] = log(1 − P_k) − margin, or +inf for a vacuous task.
/// lo/hi (optional, N×(K+1)) restrict the box; start (optional) is the initial point (warm start).
/// Serialized by the global Ipopt mutex.
[[nodiscard]] IpoptOutcome ipopt_solve(const AllocationProblem& problem, const std::vector<double>& rhs,
                                       const std::vector<double>* start, const std::vector<double>* lo,
                                       const std::vector<double>* hi, int max_iterations, double time_limit);

struct MilpOutcome {
  enum class Status { Optimal, Infeasible, Limit, Error } status = Status::Error;
  std::vector<double> x;  ///< N × (K+1), 0/1
  double objective = 0.0, bound = 0.0;
  std::uint64_t nodes = 0;
};
/// Cbc on the deterministic 0–1 program with cover rows Σ w·x ≥ b[k] (b[k] ≤ 0 means vacuous).
[[nodiscard]] MilpOutcome cbc_solve(const AllocationProblem& problem, const std::vector<double>& b, double time_limit);

struct GlobalOptions {
  double gap = 1e-6;
  double time_limit = 60.0;
  bool feasibility_only = false;  ///< stop at the first exactly feasible point
};
struct GlobalOutcome {
  std::optional<Allocation> incumbent;  ///< exactly feasible
  double objective = 0.0;
  double upper_bound = 0.0;
  bool infeasible = false;   ///< proven: every node's relaxation infeasible
  bool finished = false;     ///< gap reached (or tree exhausted)
  std::uint64_t nodes = 0;
};
/// Spatial branch and bound (global.cpp). `start` is an exactly feasible allocation or nullptr.
[[nodiscard]] GlobalOutcome global_solve(const AllocationProblem& problem, const Allocation* start,
                                         const GlobalOptions& options);

/// Rounds a float point onto the 2^-40 grid (rows sum to exactly 1) and repairs (4) exactly by moving
/// mass from the virtual task to the best robot of a violated task; nullopt when that fails. (solve.cpp)
[[nodiscard]] std::optional<Allocation> round_and_repair(const AllocationProblem& problem, const std::vector<double>& x);

}  // namespace twtlkit::alloc::detail
