// `simulate`'s loop is the one loop over a transport (fleet::run_simulation = run_loop over
// InProcessTransport): it gives exactly the numbers of the direct loop over RobotAgents (the
// oracle, direct_loop_oracle.hpp) — with and without scripted failures (Remark 3), both bound
// kinds, several seeds and iterations — and certifies the same decisions at the same episodes.
#include <gtest/gtest.h>

#include <map>

#include "direct_loop_oracle.hpp"
#include "fleet_test_util.hpp"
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
