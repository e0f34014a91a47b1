// The loop over the DDS transport (coordinator and robots as threads of this process, each on its
// own participant, on loopback) gives exactly the numbers of the direct loop over RobotAgents (the
// oracle, direct_loop_oracle.hpp; loop_test.cpp checks the in-process transport against it).
// Exact equality: same streams, same order.
#include <gtest/gtest.h>

#include <thread>

#include "twtlkit/fleet/dds/hosts.hpp"
#include "twtlkit/fleet/loop.hpp"
#include "direct_loop_oracle.hpp"
#include "fleet_test_util.hpp"

namespace twtlkit::fleet {
namespace {

using testing::small_setup;

fleet::SimulationOptions options(fleet::BoundKind bounds, std::uint64_t seed, std::uint64_t iteration) {
  fleet::SimulationOptions so;
  so.episodes = 40;
  so.bounds = bounds;
  so.seed = seed;
  so.iteration = iteration;
  return so;
}

TEST(FleetLoop, DdsTransportIsSimulate) {
  const fleet::SimulationSetup& setup = small_setup();
  const Expectations expect{"loop_test", setup.robot_names, setup.task_names, {}};
  dds::ParticipantOptions po;
  po.domain = 214;
  dds::Participant robots_side(po), coordinator_side(po);

  // The robots start first (start-up order must not matter) and run until the coordinator finishes.
  std::vector<RobotNode> nodes;
  for (std::size_t i = 0; i < setup.models.size(); ++i)
    nodes.emplace_back(static_cast<std::uint32_t>(i), setup.robot_names[i], setup.models[i], setup.starts[i]);
  std::vector<dds::RobotReport> reports(nodes.size());
  std::vector<std::thread> threads;
  dds::RobotOptions ro;
  ro.scenario_sha256 = "sha";
  ro.coordinator_timeout = std::chrono::seconds(30);
  for (std::size_t i = 0; i < nodes.size(); ++i)
    threads.emplace_back([&, i] { reports[i] = dds::run_robot(robots_side, nodes[i], expect, ro, {}); });

  dds::LinkOptions lo;
  lo.scenario_sha256 = "sha";
  lo.startup_timeout = std::chrono::seconds(20);
  lo.robot_timeout = std::chrono::seconds(20);
  std::vector<std::string> log;
  std::mutex log_mutex;
  std::vector<fleet::SimulationResult> ours, oracle;
  {
    dds::RobotLink link(coordinator_side, expect, lo, [&](const std::string& line) {
      std::lock_guard lock(log_mutex);
      log.push_back(line);
    });
    link.admit_robots();
    // Two runs back to back: robots restart learning for the second (a fresh run id).
    for (fleet::BoundKind bounds : {fleet::BoundKind::Adaptive, fleet::BoundKind::Static}) {
      const fleet::SimulationOptions so = options(bounds, 3, bounds == fleet::BoundKind::Static ? 1 : 0);
      ours.push_back(run_loop(setup, so, fleet::stochastic_solver(), link));
      oracle.push_back(testing::direct_loop(setup, so, fleet::stochastic_solver()));
    }
    link.finish(true, "done");
    const dds::LinkCounters c = link.counters();
    EXPECT_EQ(c.refusals, 0u);
    EXPECT_EQ(c.rejected.total(), 0u);
  }
  for (auto& t : threads) t.join();
  for (std::size_t r = 0; r < ours.size(); ++r) testing::expect_same_episodes(ours[r], oracle[r]);
  for (const dds::RobotReport& r : reports) {
    EXPECT_EQ(r.exit, dds::RobotExit::Finished) << r.detail;
    EXPECT_EQ(r.runs, 2u);
    EXPECT_EQ(r.episodes, 80u);
  }
}

}  // namespace
}  // namespace twtlkit::fleet
