// `simulate`'s loop is the one loop over a transport (fleet::run_simulation = run_loop over
// InProcessTransport): it gives exactly the numbers of the direct loop over RobotAgents (the
// oracle, direct_loop_oracle.hpp) — with and without scripted failures (Remark 3), both bound
// kinds, several seeds and iterations — and certifies the same decisions at the same episodes.
// Case 1's summary of a stopped run counts the episodes that ran (hand-computed values).
#include <gtest/gtest.h>

#include <map>

#include "direct_loop_oracle.hpp"
#include "fleet_test_util.hpp"
#include "twtlkit/fleet/case_study.hpp"
#include "twtlkit/fleet/loop.hpp"

namespace twtlkit::fleet {
namespace {

using testing::small_setup;

SimulationOptions options(BoundKind bounds, std::uint64_t seed, std::uint64_t iteration,
                          std::uint64_t episodes = 40) {
  SimulationOptions so;
  so.episodes = episodes;
  so.bounds = bounds;
  so.seed = seed;
  so.iteration = iteration;
  so.certificate_every = 7;
  return so;
}

/// The certified allocations of a run, by episode (what a CertificateSink sees).
struct Certified {
  std::map<std::uint64_t, std::vector<double>> allocations;  // bit-identical: same solves
  CertificateSink sink() {
    return [this](std::uint64_t e, const AllocationDecision& d) { allocations[e] = d.allocation.p; };
  }
};

void expect_same_replans(const SimulationResult& a, const SimulationResult& b) {
  ASSERT_EQ(a.replans.size(), b.replans.size());
  for (std::size_t j = 0; j < a.replans.size(); ++j) {
    EXPECT_EQ(a.replans[j].episode, b.replans[j].episode);
    EXPECT_EQ(a.replans[j].failed, b.replans[j].failed);
    EXPECT_EQ(a.replans[j].affected, b.replans[j].affected);
    EXPECT_EQ(a.replans[j].residual_thresholds, b.replans[j].residual_thresholds);
    EXPECT_EQ(a.replans[j].feasible, b.replans[j].feasible);
    EXPECT_EQ(a.replans[j].executed, b.replans[j].executed);
  }
  ASSERT_EQ(a.failures.size(), b.failures.size());
  for (std::size_t j = 0; j < a.failures.size(); ++j) {
    EXPECT_EQ(a.failures[j].robot, b.failures[j].robot);
    EXPECT_EQ(a.failures[j].episode, b.failures[j].episode);
  }
  EXPECT_EQ(a.stopped.empty(), b.stopped.empty()) << a.stopped << " | " << b.stopped;
}

TEST(Loop, SimulateIsTheDirectLoop) {
  for (BoundKind bounds : {BoundKind::Static, BoundKind::Adaptive})
    for (std::uint64_t seed : {1u, 9u, 20261217u}) {
      const SimulationOptions so = options(bounds, seed, seed % 3);
      Certified ours_certified, oracle_certified;
      const SimulationResult ours = run_simulation(small_setup(), so, stochastic_solver(), {}, {},
                                                   ours_certified.sink());
      const SimulationResult oracle = testing::direct_loop(small_setup(), so, stochastic_solver(),
                                                           {}, oracle_certified.sink());
      testing::expect_same_episodes(ours, oracle);
      EXPECT_EQ(ours_certified.allocations, oracle_certified.allocations);
      EXPECT_EQ(ours_certified.allocations.size(), 6u);  // episodes 0, 7, …, 35
    }
}

TEST(Loop, SimulateIsTheDirectLoopWithScriptedFailures) {
  // One failure re-planned around; then two at once, the second robot left alone.
  for (const std::vector<mdp::Failure>& failures :
       {std::vector<mdp::Failure>{{2, 15}}, std::vector<mdp::Failure>{{2, 10}, {0, 10}},
        std::vector<mdp::Failure>{{1, 3}, {2, 21}}}) {
    SimulationSetup setup = small_setup();
    setup.failures = failures;
    for (std::uint64_t seed : {5u, 6u}) {
      const SimulationOptions so = options(BoundKind::Adaptive, seed, 0);
      Certified ours_certified, oracle_certified;
      const SimulationResult ours = run_simulation(setup, so, stochastic_solver(),
                                                   stochastic_replanner(), {}, ours_certified.sink());
      const SimulationResult oracle = testing::direct_loop(
          setup, so, stochastic_solver(), stochastic_replanner(), oracle_certified.sink());
      testing::expect_same_episodes(ours, oracle);
      expect_same_replans(ours, oracle);
      EXPECT_EQ(ours_certified.allocations, oracle_certified.allocations);
      ASSERT_FALSE(ours.replans.empty());
      const std::uint64_t first = failures.front().episode;
      if (ours.episodes.size() > first + 1) {
        EXPECT_EQ(ours.episodes[first + 1].assigned[failures.front().robot], Role::failed());
      }
    }
  }
}

}  // namespace
}  // namespace twtlkit::fleet

namespace twtlkit::fleet {
namespace {

/// A scripted iteration for Case 1's summary: robot 0 on `task` throughout, the others on the
/// virtual task, task k satisfied per `sat(k, e)`, 1 s of allocation per episode; it stops after
/// `ran` episodes (when fewer than planned).
SimulationResult scripted_iteration(std::uint64_t ran, std::uint64_t planned, std::uint32_t task,
                                    const std::function<bool(std::size_t, std::uint64_t)>& sat) {
  SimulationResult res;
  for (std::uint64_t e = 0; e < ran; ++e) {
    EpisodeRecord rec;
    rec.satisfied = {static_cast<std::uint8_t>(sat(0, e)), static_cast<std::uint8_t>(sat(1, e))};
    rec.assigned = {Role::on_task(TaskId(task)), Role::virtual_task(), Role::virtual_task()};
    rec.allocation_seconds = rec.allocation_cpu_seconds = 1.0;
    res.episodes.push_back(rec);
  }
  if (ran < planned) res.stopped = "episode " + std::to_string(ran) + ": scripted stop";
  return res;
}

CaseOneOptions summary_options(std::uint64_t iterations) {
  CaseOneOptions o;
  o.episodes = 100;
  o.iterations = iterations;
  o.bounds = {BoundKind::Adaptive};
  o.threads = 1;
  o.early_episodes = 50;
  o.share_windows = 4;  // windows of 25 episodes
  return o;
}

// Issue 11: a stopped run's shares, early rates and allocation means are over the episodes that
// ran, not the episodes planned (hand-computed values; they equal the plain ones when all ran).
TEST(CaseOneSummary, AStoppedIterationCountsOnlyTheEpisodesItRan) {
  const CaseOneResult r = run_case_one(
      testing::small_setup(), summary_options(2),
      [](const SimulationOptions& so, const EpisodeCallback&, const CertificateSink&) {
        return so.iteration == 0
                   ? scripted_iteration(100, 100, 0, [](std::size_t k, std::uint64_t e) {
                       return k == 0 || e % 2 == 0;
                     })
                   : scripted_iteration(30, 100, 1, [](std::size_t k, std::uint64_t) { return k == 1; });
      });
  ASSERT_EQ(r.runs.size(), 1u);
  const RunSummary& run = r.runs[0];
  ASSERT_EQ(run.shares.size(), 4u);
  // Window 0: 50 (episode, iteration) pairs, robot 0 on task 0 in 25, on task 1 in 25.
  EXPECT_DOUBLE_EQ(run.shares[0][0][0], 0.5);
  EXPECT_DOUBLE_EQ(run.shares[0][0][1], 0.5);
  // Window 1: 25 pairs of iteration 0 and 5 of iteration 1 (episodes 25–29).
  EXPECT_DOUBLE_EQ(run.shares[1][0][0], 25.0 / 30.0);
  EXPECT_DOUBLE_EQ(run.shares[1][0][1], 5.0 / 30.0);
  EXPECT_DOUBLE_EQ(run.shares[1][1][2], 1.0);  // robot 1 on the virtual task throughout
  EXPECT_DOUBLE_EQ(run.shares[3][0][0], 1.0);
  // First 50 episodes: iteration 0 satisfies task 1 in 25 of 50, iteration 1 in 30 of its 30.
  EXPECT_DOUBLE_EQ(run.tasks[1].early_mean, (25.0 / 50.0 + 30.0 / 30.0) / 2.0);
  EXPECT_DOUBLE_EQ(run.tasks[0].early_mean, (1.0 + 0.0) / 2.0);
  EXPECT_DOUBLE_EQ(run.allocation_seconds_mean, 1.0);  // 130 s over the 130 episodes run
  EXPECT_FALSE(r.stopped.empty());
}

TEST(CaseOneSummary, WindowsAndEpisodesNoIterationReachedAreLeftOut) {
  const CaseOneResult r = run_case_one(
      testing::small_setup(), summary_options(1),
      [](const SimulationOptions&, const EpisodeCallback&, const CertificateSink&) {
        return scripted_iteration(30, 100, 0, [](std::size_t, std::uint64_t) { return true; });
      });
  const RunSummary& run = r.runs.at(0);
  ASSERT_EQ(run.shares.size(), 2u);  // episodes 0–24 and 25–29
  EXPECT_DOUBLE_EQ(run.shares[1][0][0], 1.0);
  EXPECT_EQ(run.reward_curve.size(), 30u);
  EXPECT_DOUBLE_EQ(run.tasks[0].early_mean, 1.0);  // 30 of the 30 early episodes it ran
  const std::string rewards = rewards_csv(r);
  EXPECT_NE(rewards.find("\n29,0.000000\n30,\n"), std::string::npos) << rewards.substr(0, 400);
  EXPECT_EQ(shares_csv(r).find("adaptive,50,"), std::string::npos);
}

}  // namespace
}  // namespace twtlkit::fleet
