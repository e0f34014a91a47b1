#pragma once
// The paper's case studies (§5) over simulation.hpp:
//  - Case 1: E episodes × M iterations with static and/or adaptive bounds; per task the satisfaction
//    rate (mean and standard deviation over iterations) against P_k, over all episodes and over the
//    first `early_episodes` (Fig. 4a/4b); total reward per episode, mean over iterations (Fig. 5a);
//    who executes what over time (assignment shares per robot and episode window).
//  - Case 2: robots duplicated ×1…×F, mean allocation time per episode vs number of robots (Fig. 5b).
// Iterations (and bound kinds) run on a pool of threads; every job has its own random streams
// (seed, iteration, robot), and Ipopt solves are serialized inside alloc, so the numbers are the
// same for every thread count. The library reports progress through a callback and never prints;
// the *_csv functions return text for the CLI to write.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "twtlkit/fleet/simulation.hpp"

namespace twtlkit::fleet {

/// Called (from worker threads, serialized) with episodes done and total over all jobs.
using ProgressCallback = std::function<void(std::uint64_t done, std::uint64_t total)>;

struct CaseOneOptions {
  std::uint64_t episodes = 2000;
  std::uint64_t iterations = 20;
  std::vector<BoundKind> bounds{BoundKind::Adaptive, BoundKind::Static};
  AgentOptions agent;
  std::uint64_t seed = 1;
  unsigned threads = 2;
  std::uint64_t early_episodes = 100;  ///< Fig. 4b's "first 100 episodes"
  std::uint64_t share_windows = 20;    ///< assignment shares are reported per window of episodes
  std::uint64_t certificate_every = 0; ///< 0: no certificates
  /// The run's bound certificate, cited by the static bounds
  /// (SimulationOptions::static_certificate).
  StaticBoundReference static_certificate;
  /// Receives (bounds, iteration, episode, decision) for certificates; called from worker threads
  /// (serialized).
  std::function<void(BoundKind, std::uint64_t, std::uint64_t, const AllocationDecision&)>
      on_certificate;
  ProgressCallback progress;
};

struct TaskRate {
  std::string name;
  double threshold = 0.0;
  double rate_mean = 0.0;   ///< over iterations of (satisfied episodes / episodes)
  double rate_std = 0.0;    ///< sample standard deviation over iterations (0 for one iteration)
  double early_mean = 0.0;  ///< same over the first early_episodes
  double early_std = 0.0;
  double min_rate = 0.0;    ///< lowest iteration rate
};

/// What happened to the robots in one iteration: failures, restarts, re-plannings (simulation.hpp).
struct IterationEvents {
  std::uint64_t iteration = 0;
  std::vector<FailureRecord> failures;
  std::vector<RestartRecord> restarts;
  std::vector<ReplanRecord> replans;
};

struct RunSummary {
  BoundKind bounds = BoundKind::Adaptive;
  std::vector<TaskRate> tasks;
  std::vector<double> reward_curve;   ///< per episode: total reward, mean over iterations
  double reward_per_episode_mean = 0.0;
  /// shares[w][robot][c]: fraction of the (episode, iteration) pairs of window w that ran in which
  /// the robot had the role of column c (role_column: task k, K = the virtual task, K+1 = failed).
  /// A stopped Case has only the windows it reached; reward_curve likewise ends where it stopped.
  std::vector<std::vector<std::vector<double>>> shares;
  std::uint64_t window_length = 0;
  double allocation_seconds_mean = 0.0;  ///< per episode, wall (incl. waiting for the Ipopt lock)
  double allocation_cpu_seconds_mean = 0.0;  ///< per episode, CPU time of the solving thread
  std::uint64_t fallbacks = 0;           ///< episodes where adaptive was infeasible
  std::uint64_t replans = 0;
  double wall_seconds = 0.0;             ///< sum of this kind's job times
  std::vector<IterationEvents> events;   ///< iterations with failures, restarts or re-plans
  /// Iterations that ran (all of them unless the Case stopped); rates and rewards are over these.
  std::uint64_t iterations_run = 0;
};

struct CaseOneResult {
  std::vector<std::string> task_names;
  std::vector<std::string> robot_names;
  std::uint64_t episodes = 0;
  std::uint64_t iterations = 0;
  std::uint64_t early_episodes = 0;
  std::vector<RunSummary> runs;  ///< one per requested bound kind, in the requested order
  double allocation_seconds_mean = 0.0;  ///< over all runs
  double allocation_seconds_total = 0.0;
  double allocation_cpu_seconds_total = 0.0;  ///< CPU time in allocation over all runs
  double cpu_seconds = 0.0;                   ///< CPU time of the whole Case 1 (all threads)
  double wall_seconds = 0.0;
  double setup_seconds = 0.0;
  unsigned threads = 1;
  /// The raw per-iteration rates [run][iteration][task], for tests of determinism.
  std::vector<std::vector<std::vector<double>>> iteration_rates;
  std::vector<std::vector<double>> iteration_rewards;  ///< [run][iteration] mean reward / episode
  /// Non-empty: a run stopped early (SimulationResult::stopped, with its bound kind and iteration);
  /// no later job was started, and the figures are over what ran.
  std::string stopped;
  /// Messages the transport ignored or rejected, by reason (filled by whoever owns the transport;
  /// empty in process).
  std::vector<std::pair<std::string, std::uint64_t>> ignored_messages;
};

/// Case 1. Throws CoordinatorError when an allocation is infeasible with both bounds.
[[nodiscard]] CaseOneResult run_case_one(const SimulationSetup& setup, const CaseOneOptions& options,
                                         const AllocationSolver& solver,
                                         const Replanner& replanner = {});

/// One job of Case 1 (one bound kind and iteration, as `options` say): what runs the loop, e.g.
/// run_simulation, or the loop over another transport (fleet/).
using CaseOneJob = std::function<SimulationResult(const SimulationOptions& options,
                                                  const EpisodeCallback& progress,
                                                  const CertificateSink& certificates)>;

/// Case 1 with every job run by `job`, on options.threads threads (1 for a job that is not
/// reentrant, such as a fleet of robot processes); the summary is computed as above.
[[nodiscard]] CaseOneResult run_case_one(const SimulationSetup& setup, const CaseOneOptions& options,
                                         const CaseOneJob& job);

struct CaseTwoOptions {
  std::vector<std::size_t> factors{1, 2, 3, 4, 5, 6};
  std::uint64_t episodes = 2000;
  AgentOptions agent;
  std::uint64_t seed = 1;
  ProgressCallback progress;
};

struct CaseTwoPoint {
  std::size_t factor = 1;
  std::size_t robots = 0;
  double allocation_seconds_mean = 0.0;
  double allocation_cpu_seconds_mean = 0.0;
  double allocation_seconds_median = 0.0;
  double allocation_seconds_max = 0.0;
  std::uint64_t fallbacks = 0;
  double wall_seconds = 0.0;
};

/// Case 2 on the scenario (adaptive bounds, one iteration per factor, run one after another so the
/// timings are not disturbed by other solves).
[[nodiscard]] std::vector<CaseTwoPoint> run_case_two(const mdp::Scenario& scenario,
                                                     const CaseTwoOptions& options,
                                                     const AllocationSolver& solver);

// ---- text outputs (CSV with a header row)

/// task,threshold,bounds,rate_mean,rate_std,early_mean,early_std,min_rate
[[nodiscard]] std::string rates_csv(const CaseOneResult& result);
/// episode,<bounds>_reward… (mean over iterations)
[[nodiscard]] std::string rewards_csv(const CaseOneResult& result);
/// bounds,window_start,window_end,robot,task,share
[[nodiscard]] std::string shares_csv(const CaseOneResult& result);
/// factor,robots,allocation_seconds_mean,allocation_cpu_seconds_mean,median,max,fallbacks,wall
[[nodiscard]] std::string case_two_csv(const std::vector<CaseTwoPoint>& points);
/// The failures, restarts, re-plannings, ignored messages and the stop of a Case 1, as text (part
/// of case_one_summary; empty when nothing happened).
[[nodiscard]] std::string run_events_text(const CaseOneResult& result);
/// A short human-readable summary of Case 1 (rates vs thresholds, rewards, who does what at the end).
[[nodiscard]] std::string case_one_summary(const CaseOneResult& result);

}  // namespace twtlkit::fleet
