#pragma once
// Solvers for the allocation problem (3) with lower bounds, constraint (4) (paper §4.1):
//
//   max Σ_i Σ_k P[i][k]·V[i][k]   s.t.  1 − Π_i (1 − P[i][k]·L[i][k]) ≥ P_k  (k = 1..K),
//                                       Σ_k P[i][k] = 1,  P[i][k] ≥ 0.
//
// Modes:
//  * Stochastic (the paper's): the best exactly certified point over several starts, each polished by
//    an interior-point method (twtlkit's own, or Ipopt; exact first and second derivatives) on the log
//    form Σ_i log(1 − P·L) ≤ log(1 − P_k) − margin: the uniform point(s), the warm start, a greedy
//    fill, the root relaxation's point of the global mode, and the deterministic 0–1 optimum (or Cbc's
//    best incumbent within a small budget). Every 0–1 allocation is a stochastic one, so with the 0–1
//    start the answer is never below the deterministic optimum. Not proven optimal; the relaxation
//    gives an upper bound, so the gap is reported.
//  * Deterministic: P ∈ {0, 1}; the 0–1 program Σ_i x·(−log(1 − L)) ≥ −log(1 − P_k), one task per
//    robot, solved to proven optimality by Cbc (COIN-OR branch and cut over Clp LPs).
//  * Global: spatial branch and bound; each −log(1 − L·x) is convex, so its chord on a box over-
//    estimates it, making an LP relaxation (Clp) whose optimum bounds the true optimum from above;
//    incumbents from Ipopt. Reports objective, upper bound and gap.
//
// Every reported allocation is EXACTLY feasible: entries are dyadic doubles (grid 2^-40), rows sum to 1
// in rationals and (4) holds for the exact input decimals — certified by an interval filter with
// outward rounding, or decided in exact rational arithmetic (CGAL) when the filter cannot; the
// solvers use a small safety margin and a repair step, and a point that fails the exact check is never
// reported as feasible. Infeasible instances (Assumption 2 fails) report which tasks cannot be met.
//
// Thread safety: all Ipopt solves in the process are serialized by one global mutex (MUMPS in
// Ipopt 3.11 is not thread-safe); the other code, including the own interior-point solver, is reentrant.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "twtlkit/alloc/problem.hpp"

namespace twtlkit::alloc {

enum class Mode { Stochastic, Deterministic, Global };
/// The local NLP solver of stochastic mode (and of the global mode's incumbent).
///  * InteriorPoint: twtlkit's own primal-dual interior-point method for this problem's structure
///    (O(N·K² + K³) per iteration, no global lock, so parallel solves scale); solves from the uniform
///    point and, when a warm start is given, from it too, keeping the better point. Falls back to Ipopt
///    when it does not converge, and uses Ipopt outright above 64 non-vacuous tasks.
///  * Ipopt: Ipopt 3.11 (MUMPS), one solve from the warm start or the uniform point; serialized.
enum class LocalSolver { InteriorPoint, Ipopt };
enum class SolveStatus {
  Optimal,     ///< proven optimal (deterministic; global within the requested gap)
  Feasible,    ///< exactly feasible, optimality not proven (stochastic local optimum; global at a limit)
  Infeasible,  ///< proven infeasible (see InfeasibilityReport)
  Unknown      ///< no feasible point found and infeasibility not proven (time limit / solver failure)
};

/// Where the stochastic answer came from (the start whose polished or raw point won).
enum class StartKind {
  Uniform,         ///< the uniform point, initial barrier parameter 0.1 (Ipopt: its one cold start)
  UniformCentral,  ///< the uniform point, initial barrier parameter 1 (a different central path)
  Warm,            ///< options.warm_start (polished, or itself when nothing beat it)
  Greedy,          ///< greedy fill: robots onto tasks by reach per value lost, until (4) holds
  Relaxation,      ///< the global mode's root LP relaxation point, polished
  ZeroOne,         ///< the deterministic 0–1 optimum or Cbc's incumbent (polished, or itself)
  BranchAndBound   ///< the feasibility search of the global mode (only when every start failed)
};
[[nodiscard]] const char* to_string(StartKind start);

[[nodiscard]] const char* to_string(Mode mode);
[[nodiscard]] const char* to_string(LocalSolver solver);
[[nodiscard]] const char* to_string(SolveStatus status);

/// Where the global branch and bound stands (for a progress display).
struct SearchProgress {
  std::uint64_t nodes = 0;          ///< nodes explored so far
  std::optional<double> incumbent;  ///< objective of the best exactly feasible allocation
  double upper_bound = 0.0;         ///< the LP relaxations' bound on the optimum (float)
  double seconds = 0.0;             ///< elapsed
  double time_limit = 0.0;
};

struct SolveOptions {
  Mode mode = Mode::Stochastic;
  LocalSolver local_solver = LocalSolver::InteriorPoint;
  double gap = 1e-6;            ///< global: stop when (upper − objective) ≤ gap·max(1, |upper|)
  double time_limit = 60.0;     ///< seconds; stochastic: no further start begins, and an interior-point solve stops, after it
  double safety_margin = 1e-9;  ///< subtracted from log(1 − P_k) in the float models
  std::optional<Allocation> warm_start;  ///< stochastic/global: start Ipopt from this point
  int max_iterations = 3000;    ///< Ipopt iteration cap
  /// Global mode: called every few branch-and-bound nodes; may be empty. (The library never
  /// prints; the CLI renders this on a terminal.)
  std::function<void(const SearchProgress&)> progress = {};
  /// Stochastic mode's extra starts (issue 12). Each costs about one local solve; the 0–1 start also
  /// one Cbc run, capped by zero_one_time and skipped above max_start_variables N·(K+1) (as is the
  /// relaxation, one LP over all N·(K+1) variables).
  /// The default is the paper's behaviour (uniform starts and the warm start only), so the bi-level
  /// loop's results are unchanged; multistart() turns the others on (`twtlkit allocate` and the global
  /// mode's incumbent use it). With a warm start (the loop re-solves a nearby problem every episode)
  /// the relaxation and 0–1 starts run only when with_warm_start is set.
  struct Starts {
    bool greedy = false;
    /// Nodes of the global mode's branch and bound run as the relaxation start (its root LP bound is
    /// the reported upper bound; every node's LP point is polished by the local solver); 0 = off.
    std::uint64_t relaxation_nodes = 0;
    bool zero_one = false;
    double zero_one_time = 0.25;                  ///< seconds for Cbc's 0–1 start
    std::size_t max_start_variables = 20000;      ///< N·(K+1) above which relaxation and 0–1 are skipped
    bool with_warm_start = false;                 ///< run relaxation and 0–1 starts also when warm
    /// Offer the warm start itself as a candidate, so a warm solve never ends below its start. Off by
    /// default: it changes which point the bi-level loop keeps, and so the paper runs' results.
    bool warm_itself = false;
  } starts;
};

/// Every start of issue 12: greedy, 64 relaxation nodes, the 0–1 optimum (Cbc, 0.25 s), the warm start itself.
[[nodiscard]] inline SolveOptions::Starts multistart() {
  SolveOptions::Starts s;
  s.greedy = true;
  s.relaxation_nodes = 64;
  s.zero_one = true;
  s.warm_itself = true;
  return s;
}

struct InfeasibilityReport {
  /// 1 − Π_i (1 − L[i][k]) for every task: the highest probability task k can reach with every robot
  /// on it (alone).
  std::vector<double> max_probability;
  /// Tasks whose threshold exceeds max_probability (checked exactly); each alone is unreachable.
  std::vector<TaskId> unreachable;
  /// True when every task is reachable alone but not all together (proven by branch and bound).
  bool jointly_infeasible = false;
};

struct AllocationResult {
  SolveStatus status = SolveStatus::Unknown;
  Mode mode = Mode::Stochastic;
  Allocation allocation;                 ///< set iff status is Optimal or Feasible
  double objective = 0.0;                ///< Σ P·V of `allocation` (float)
  /// Bound on the optimum: proven (global, deterministic; the global mode's relaxation bound carries
  /// Clp's LP tolerance, ~1e-9); stochastic: the root relaxation's bound (same guarantee), when run.
  std::optional<double> upper_bound;
  std::optional<double> gap;             ///< (upper − objective) / max(1, |upper|)
  std::vector<double> task_probability;  ///< 1 − Π_i (1 − P·L) per task (float, for display)
  /// A guaranteed lower bound on the exact margin 1 − Π(1 − P·L) − P_k per task: the lower end of a
  /// certified interval enclosure when that is ≥ 0, else the exact rational margin rounded DOWN to a
  /// double. It is ≥ 0 iff (4) holds.
  std::vector<double> task_margin;
  bool exactly_verified = false;         ///< (3c), (3d) and (4) certified (see ExactCheck)
  InfeasibilityReport infeasibility;
  double solve_seconds = 0.0;
  std::uint64_t nodes = 0;               ///< branch-and-bound nodes (global/deterministic)
  std::optional<StartKind> start;        ///< stochastic (and global's first incumbent): the winning start
  /// Stochastic: every start tried, with its best certified objective (none: no certified point) and
  /// its time (local solves, plus the LP / Cbc work of the relaxation and 0–1 starts).
  struct StartRecord {
    StartKind kind;
    std::optional<double> objective;
    double seconds = 0.0;
  };
  std::vector<StartRecord> starts;
  /// Stochastic: the exactly certified objective of the 0–1 start (the deterministic optimum when Cbc
  /// proved it within the budget), when that start ran and found a point.
  std::optional<double> zero_one_objective;
  bool zero_one_proven = false;          ///< zero_one_objective is the proven 0–1 optimum
  std::string message;                   ///< one line on how the answer was obtained
};

/// Solves problem (3)/(4) in options.mode. Never throws on infeasible or hard inputs (reports them);
/// throws std::invalid_argument when validate(problem) fails.
/// Cost: stochastic O(Ipopt iterations · N·K); deterministic/global exponential in the worst case,
/// bounded by options.time_limit.
[[nodiscard]] AllocationResult solve_allocation(const AllocationProblem& problem, const SolveOptions& options);

/// Result of the exact feasibility check of an allocation. (3c)/(3d) in rationals; (4) per task by an
/// interval filter (CGAL::Interval_nt, outward rounding, inputs widened by their rounding error),
/// and in exact rationals (CGAL) whenever the filter cannot decide the sign — so the verdict is
/// exact either way. Throws std::invalid_argument when validate(problem) fails.
struct ExactCheck {
  bool rows_ok = false;                  ///< (3c) every row sums to exactly 1 and (3d) entries ≥ 0
  bool constraints_ok = false;           ///< (4) for every task
  std::vector<double> margin;            ///< guaranteed lower bound on the exact margin per task
  std::optional<TaskId> first_violated;  ///< first task violating (4)
};
[[nodiscard]] ExactCheck check_allocation_exact(const AllocationProblem& problem, const Allocation& allocation);

/// 1 − Π_i (1 − L[i][k]) per task and the tasks (exactly) below their threshold. O(N·K) exact.
[[nodiscard]] InfeasibilityReport single_task_reachability(const AllocationProblem& problem);

/// Objective Σ P·V (float).
[[nodiscard]] double objective_value(const AllocationProblem& problem, const Allocation& allocation);

/// Re-planning (paper Remark 3). `failed` robots drop out (their rows become the virtual task);
/// `committed` robots keep their current rows. The remaining robots are re-allocated by solving
/// problem (3) on them with residual thresholds P'_k = 1 − (1 − P_k)/Π_{committed}(1 − P·L) (exact),
/// so that the combined allocation satisfies (4) again; tasks already met by committed robots become
/// vacuous. The result is checked exactly on the full problem (failed rows set to the virtual task).
struct ReplanRequest {
  std::vector<RobotId> failed;
  std::vector<RobotId> committed;
};
struct ReplanResult {
  AllocationResult result;            ///< allocation over ALL robots of the original problem
  std::vector<TaskId> affected_tasks; ///< tasks whose (4) the failures broke
  std::vector<RobotId> reallocated;   ///< robots whose rows were re-optimized
  /// P'_k of the sub-problem the free robots were re-allocated against (rounded up, never below the
  /// exact residual); empty when no task was affected.
  std::vector<ExactValue> residual_thresholds;
};
[[nodiscard]] ReplanResult replan(const AllocationProblem& problem, const Allocation& current,
                                  const ReplanRequest& request, const SolveOptions& options);

}  // namespace twtlkit::alloc
