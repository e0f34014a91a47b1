#pragma once
// The high-level coordinator of the bi-level loop: paper Alg. 3 (§4.3).
//
// Before each episode the coordinator receives every live robot's RobotStats (messages.hpp),
// builds problem (3) with the lower bounds substituted (constraint (4), Proposition 4.1), and
// solves it with the ADAPTIVE bounds (line 4), warm-started from the previous episode's allocation;
// if that is infeasible it solves with the STATIC bounds (lines 5–6; Assumption 2 says this is
// feasible), and if that is infeasible too it stops with CoordinatorError naming the tasks. With
// BoundKind::Static it solves with the static bounds only ("skipping line 4", §5 Case 1).
// The answer is one Assignment per robot (a distribution over the K tasks and the virtual task).
// Every lower bound of the problem carries its provenance for the allocation certificate: the
// counts and confidence parameters of an adaptive bound (re-checked exactly by the audit), or, for
// a static bound, a reference to the run's bound certificate and the claim it is taken from (robot,
// task and the claim's initial state, which the robot reports in its stats — the coordinator never
// looks into a robot's model).
//
// The solver is injected (AllocationSolver): normally alloc's stochastic mode (simulation.hpp binds
// it), in tests anything — which is how the fallback path is tested without contrived data.
// decision_certificate turns a decision into an allocation certificate after checking it exactly.
// Complexity: O(N·K) to build the problem plus the solver's time.

#include <chrono>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "twtlkit/alloc/certificate.hpp"
#include "twtlkit/alloc/problem.hpp"
#include "twtlkit/fleet/messages.hpp"
#include "twtlkit/fleet/robot_agent.hpp"

namespace twtlkit::fleet {

enum class BoundKind { Static, Adaptive };

/// "static" / "adaptive".
[[nodiscard]] const char* bound_kind_name(BoundKind kind);

using alloc::Allocation;
using alloc::AllocationProblem;

/// What a solver answers: an allocation satisfying (4) for the given problem, or infeasible.
struct SolveReply {
  bool feasible = false;
  Allocation allocation;  ///< N × (K+1) when feasible
  std::string message;    ///< why infeasible (which tasks), or the solver's status
};

/// Solves one allocation problem; `warm_start` is the previous allocation of the same shape or null.
using AllocationSolver =
    std::function<SolveReply(const AllocationProblem& problem, const Allocation* warm_start)>;

/// Raised when neither the adaptive nor the static problem is feasible (Assumption 2 fails).
class CoordinatorError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The bound certificate that certifies the static lower bounds of a run (written once per run,
/// see simulation.hpp), as an allocation certificate cites it. Empty certificate: not certified.
struct StaticBoundReference {
  std::string certificate;  ///< relative to the allocation certificates: "static-bounds.json"
  std::string sha256;       ///< hex SHA-256 of that file's bytes
};

struct CoordinatorOptions {
  BoundKind bounds = BoundKind::Adaptive;
  bool warm_start = true;  ///< pass the previous allocation to the solver
  ConfidenceOptions confidence;  ///< recorded in the adaptive provenance of the problem
  /// When set, every static L[i][k] of a problem cites it: StaticProvenance{certificate, sha256,
  /// robot name, task name, TaskStats::static_initial} (robot and task names are those of the
  /// coordinator, which are the scenario's and so the bound certificate's).
  StaticBoundReference static_certificate;
};

/// The result of one allocation round (Alg. 3 lines 2–6).
struct AllocationDecision {
  AllocationProblem problem;  ///< the problem that was solved (with its provenance)
  Allocation allocation;
  BoundKind used = BoundKind::Adaptive;  ///< which bounds the allocation satisfies
  bool fell_back = false;                ///< adaptive was infeasible, static used (line 6)
  double solve_seconds = 0.0;            ///< wall time in the solver(s), incl. waiting for Ipopt's lock
  double solve_cpu_seconds = 0.0;        ///< CPU time of this thread in the solver(s)
  std::vector<RobotId> robots;           ///< the robot of each problem row (live robots)
};

/// The allocation certificate of a decision (alloc/certificate.hpp), so `twtlkit audit` re-checks
/// it: the problem with its provenance and the allocation, which is first checked exactly
/// (alloc::check_allocation_exact); the solver block records the loop's own facts (stochastic
/// mode, exactly feasible, solve time, which bounds and whether it fell back). Throws
/// std::logic_error when the allocation fails the exact check (a decision is never certified
/// unless it holds). O(N·K) exact arithmetic.
/// `source` names the scenario the episode's problem came from, so the audit binds the certificate's
/// tasks, thresholds and robots to it.
[[nodiscard]] std::string decision_certificate(const AllocationDecision& decision,
                                               const alloc::CertificateContext& source = {});

/// Why no allocation can meet (4) on `problem`, task by task: each task whose threshold exceeds
/// 1 − Π_i (1 − L[i][k]) (every robot on it alone; alloc::single_task_reachability, exact) with the
/// most it reaches and how far short; otherwise that the tasks are reachable alone but not jointly.
/// O(N·K) exact arithmetic.
[[nodiscard]] std::string shortfall(const AllocationProblem& problem);

/// CPU time consumed by the calling thread (CLOCK_THREAD_CPUTIME_ID), in seconds: unlike wall time
/// it does not count waiting for the Ipopt lock or for a loaded machine.
[[nodiscard]] double thread_cpu_seconds();

class Coordinator {
 public:
  /// Task names and thresholds P_k (K), robot names (N, all robots of the run).
  Coordinator(std::vector<std::string> task_names, std::vector<double> thresholds,
              std::vector<std::string> robot_names, CoordinatorOptions options,
              AllocationSolver solver);

  /// Alg. 3 lines 2–6 over the robots whose stats are given (stats[j].robot is the robot; failed
  /// robots are simply absent). Throws CoordinatorError when both problems are infeasible,
  /// std::invalid_argument on malformed stats (wrong K, unknown or duplicate robot).
  [[nodiscard]] AllocationDecision allocate(const std::vector<RobotStats>& stats);

  /// The distribution of row `row` of a decision as the message for its robot.
  [[nodiscard]] static Assignment assignment(const AllocationDecision& decision, alloc::RobotId row);

  /// Builds problem (3)/(4) from stats with the chosen bounds (exposed for certificates and tests).
  [[nodiscard]] AllocationProblem build_problem(const std::vector<RobotStats>& stats,
                                                BoundKind bounds) const;

  [[nodiscard]] const CoordinatorOptions& options() const { return options_; }
  [[nodiscard]] std::size_t num_tasks() const { return task_names_.size(); }

 private:
  std::vector<std::string> task_names_;
  std::vector<double> thresholds_;
  std::vector<std::string> robot_names_;
  CoordinatorOptions options_;
  AllocationSolver solver_;
  std::optional<Allocation> previous_;             ///< for the warm start
  std::vector<RobotId> previous_robots_;           ///< rows of previous_
};

}  // namespace twtlkit::fleet
