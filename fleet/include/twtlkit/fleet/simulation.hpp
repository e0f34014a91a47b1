#pragma once
// One run of the bi-level loop (paper Alg. 3 around Alg. 2) on a scenario: E episodes of
//   stats() from every live robot → Coordinator::allocate → each robot samples its task →
//   (robot failures: re-planning among the uncommitted robots, Remark 3) → each robot runs its
//   episode in the true dynamics → a task counts as satisfied when at least one robot assigned to
//   it satisfied its formula (§2.3).
//
// Setup (Alg. 1 + Alg. 2 line 6) is done once per scenario and shared by all runs: per robot TYPE
// the grid model, per task the normal DFA, the product MDP, π^ε and the static lower bounds from
// every start cell — verify's scenario pipeline (verify/scenario_bounds.hpp), the very code of
// `twtlkit bound --from all --policy pi-eps`; robots of one type share that model.
//
// Certified static bounds: with SetupOptions::bound_certificate_source, build_setup also writes the
// bound certificate of those static bounds (SimulationSetup::bound_certificate) in the format of
// `twtlkit bound SCENARIO --from all --policy pi-eps --cert FILE` — one pi-eps entry per robot and
// task (robots whose types carry the same knowledge share one model by "model_ref",
// verify::share_models), one claim per start cell, each claim exactly the double
// the loop uses (the same StaticBound, not a recomputation), the scenario's SHA-256 and path as its
// source so the audit can re-derive the models. Every cell is a start because episodes chain
// (Alg. 2 line 27): a robot starts an episode wherever the last one ended. With
// SimulationOptions::static_certificate naming that file, every static L[i][k] of the episode
// problems cites it (coordinator.hpp), so `twtlkit audit` checks static bounds too. Size: Case 1
// (8 robots, 4 tasks, 8×8 grid, T = 47) gives 3.3 MB, audited in about 1.2 s.
//
// Reproducibility: robot i of iteration m draws from make_stream(seed, m, i) only, and the solver
// is deterministic, so a run's numbers do not depend on threads (case_study.hpp runs iterations in
// parallel). Complexity per episode: O(N·K) for the messages, N·T simulated steps, one solve.

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "twtlkit/alloc/solve.hpp"
#include "twtlkit/fleet/coordinator.hpp"
#include "twtlkit/fleet/robot_agent.hpp"
#include "twtlkit/mdp/scenario.hpp"
#include "twtlkit/verify/certificate.hpp"

namespace twtlkit::fleet {

/// Everything a run needs that does not change between runs.
struct SimulationSetup {
  std::string scenario_name;
  std::vector<std::string> task_names;
  std::vector<double> thresholds;
  std::vector<std::string> robot_names;
  std::vector<std::shared_ptr<const RobotModel>> models;  ///< per robot (shared per type)
  std::vector<mdp::MdpState> starts;                      ///< per robot
  std::vector<mdp::Failure> failures;
  std::uint64_t episode_length = 0;
  double setup_seconds = 0.0;  ///< time to build DFAs, products, policies and static bounds
  /// With SetupOptions::bound_certificate_source: the bound certificate (JSON text) of the static
  /// bounds of every robot × task × start cell; empty otherwise.
  std::string bound_certificate;
};

struct SetupOptions {
  /// When set, build_setup also writes SimulationSetup::bound_certificate with this source
  /// (kind "scenario", the scenario file as given, the SHA-256 of its bytes).
  std::optional<verify::CertificateSource> bound_certificate_source;
};

/// Builds the setup of a validated scenario: O(types · tasks · product size · T); with a bound
/// certificate also O(interval model size) memory during the call and the certificate text, whose
/// size is O(robots · tasks · cells) for the claims plus O(types · tasks · product transitions)
/// for the models. Throws std::invalid_argument when a robot's start is not a state of its model.
[[nodiscard]] SimulationSetup build_setup(const mdp::Scenario& scenario,
                                          const SetupOptions& options = {});

/// The scenario with its robots duplicated `factor` times (ids suffixed "#2", "#3", …; failures
/// kept for the originals only) — Case 2 of §5.
[[nodiscard]] mdp::Scenario duplicate_robots(const mdp::Scenario& scenario, std::size_t factor);

struct SimulationOptions {
  std::uint64_t episodes = 2000;
  BoundKind bounds = BoundKind::Adaptive;
  AgentOptions agent;
  std::uint64_t seed = 1;
  std::uint64_t iteration = 0;  ///< stream index m (make_stream(seed, m, robot))
  bool warm_start = true;
  /// Every k-th episode (k > 0) the allocation certificate is passed to `on_certificate`.
  std::uint64_t certificate_every = 0;
  /// The written SimulationSetup::bound_certificate, cited by every static lower bound (empty: the
  /// static provenance stays without a certificate). Needs a setup built with a certificate.
  StaticBoundReference static_certificate;
};

/// Per episode, what the case studies report.
struct EpisodeRecord {
  std::vector<std::uint8_t> satisfied;  ///< K: some robot assigned to task k satisfied φ_k
  std::vector<Role> assigned;           ///< N: what each robot executed (Failed once it failed)
  double reward = 0.0;                  ///< total undiscounted reward of all robots
  double allocation_seconds = 0.0;      ///< wall time of Alg. 3 lines 4–6 (+ re-planning)
  double allocation_cpu_seconds = 0.0;  ///< CPU time of the same (no lock waits)
  bool fell_back = false;               ///< adaptive infeasible, static used
  bool replanned = false;               ///< a failure triggered re-planning
};

/// A robot out of the run (Remark 3) from `episode` on: scripted by the scenario, or detected by a
/// transport (a robot process that died or left).
struct FailureRecord {
  RobotId robot;
  std::uint64_t episode = 0;  ///< the first episode the robot does not complete
  std::string cause;
};

/// A robot back in the run from `episode` on (a restarted robot process that resumed from its
/// checkpoint); `detail` says from which of its episodes its learned state comes.
struct RestartRecord {
  RobotId robot;
  std::uint64_t episode = 0;
  std::string detail;
};

/// One Remark-3 re-planning of episode `episode` after failures.
struct ReplanRecord {
  std::uint64_t episode = 0;
  std::vector<RobotId> failed;
  std::vector<TaskId> affected;                  ///< tasks whose (4) the failures broke
  std::vector<std::string> residual_thresholds;  ///< P'_k (exact decimals) of the free robots
  bool feasible = false;                         ///< the free robots can restore (4) exactly
  /// Whether the free robots executed the re-planned rows. False when the failure was noticed only
  /// after every robot had run the episode (a robot process that died during it): the re-plan then
  /// records exactly what the failure cost that episode, and the next episode is allocated among
  /// the robots left.
  bool executed = false;
  std::string message;
};

struct SimulationResult {
  std::vector<EpisodeRecord> episodes;  ///< fewer than asked when the run stopped
  std::vector<FailureRecord> failures;
  std::vector<RestartRecord> restarts;
  std::vector<ReplanRecord> replans;
  /// Non-empty: the run stopped before its last episode and why (the robots left cannot meet the
  /// thresholds even with the static bounds: which tasks, how far short).
  std::string stopped;
  double wall_seconds = 0.0;
};

/// Called with (episode index, the decision) every certificate_every episodes; it may write an
/// allocation certificate.
using CertificateSink = std::function<void(std::uint64_t episode, const AllocationDecision&)>;
/// Called after every episode with the number of episodes done.
using EpisodeCallback = std::function<void(std::uint64_t done)>;

/// What a re-planning answers (alloc::ReplanResult without the solver's details).
struct ReplanReport {
  /// The combined allocation over every row (failed rows on the virtual task, committed rows
  /// unchanged), exactly checked on the full problem; nullopt when infeasible.
  std::optional<Allocation> allocation;
  std::vector<TaskId> affected;                        ///< tasks whose (4) the failures broke
  std::vector<alloc::ExactValue> residual_thresholds;  ///< P'_k; empty when none is affected
  std::string message;
};

/// Re-planning hook (Remark 3): given the problem of this episode, the rows of failed robots and of
/// robots committed to a TWTL task, and the current allocation in which every committed row puts
/// mass 1 on the task that robot sampled, returns the new allocation or why there is none.
using Replanner =
    std::function<ReplanReport(const AllocationProblem& problem,
                               const alloc::ReplanRequest& request, const Allocation& current)>;

/// Remark 3 on one episode's decision, the one place the loop (run_loop, loop.hpp) calls
/// the replanner: rows of `failed` robots drop out, live robots whose role is a TWTL task are
/// committed to it (their row becomes that task), the others are free. When the re-plan holds,
/// decision.allocation becomes it. Adds the re-planning time to `record` and sets its `replanned`.
/// O(N·K) plus the replanner.
[[nodiscard]] ReplanRecord replan_episode(const Replanner& replanner, std::uint64_t episode,
                                          AllocationDecision& decision,
                                          const std::vector<RobotId>& failed,
                                          const std::vector<Role>& role_of,
                                          const std::vector<bool>& alive, EpisodeRecord& record);

/// The paper's solver: alloc's stochastic mode (own interior point or Ipopt, per `base`),
/// warm-started when a previous allocation is given; Optimal/Feasible answers (exactly verified by
/// solve_allocation) count as feasible, anything else as infeasible with the solver's message.
[[nodiscard]] AllocationSolver stochastic_solver(alloc::SolveOptions base = {});

/// Re-planning (Remark 3): a thin adapter over alloc::replan in the stochastic mode — residual
/// thresholds in exact arithmetic for the uncommitted live robots, the combined allocation checked
/// exactly on the full problem; nullopt unless that check holds.
[[nodiscard]] Replanner stochastic_replanner(alloc::SolveOptions base = {});

/// Runs one iteration in this process: run_loop (loop.hpp) over an InProcessTransport of the
/// setup's robots. When an allocation is infeasible with both bounds the run stops there:
/// SimulationResult::stopped says why, the episodes so far are kept.
[[nodiscard]] SimulationResult run_simulation(const SimulationSetup& setup,
                                              const SimulationOptions& options,
                                              const AllocationSolver& solver,
                                              const Replanner& replanner = {},
                                              const EpisodeCallback& progress = {},
                                              const CertificateSink& certificates = {});

}  // namespace twtlkit::fleet
