// The fleet as processes (twtlkit coordinator | robot | fleet) on loopback: the same numbers as
// `twtlkit simulate` (rates/rewards/shares CSVs byte-identical, certificates identical but for the
// solve's wall time), whatever the process layout or start-up order; an id that is not in the
// scenario and a second claim of an id are refused; missing robots end the coordinator with a
// report. Every test has its own DDS domain and fleet name; every process is bounded by its own
// timeouts and by this test's watchdog, which signals only the PIDs the test started.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "launch.hpp"
#include "process_test_util.hpp"

namespace twtlkit::cli {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
namespace fs = std::filesystem;

/// The run outputs of two directories are the same: CSVs byte by byte, certificates as JSON with
/// the solver's wall time (not a number of the run) left out.
void expect_same_results(const fs::path& a, const fs::path& b, bool certificates) {
  for (const char* f : {"rates.csv", "rewards.csv", "shares.csv"}) {
    ASSERT_TRUE(fs::exists(a / f)) << a / f;
    ASSERT_TRUE(fs::exists(b / f)) << b / f;
    EXPECT_EQ(slurp(a / f), slurp(b / f)) << f;
  }
  if (!certificates) return;
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(a / "certificates")) {
    const fs::path other = b / "certificates" / e.path().filename();
    ASSERT_TRUE(fs::exists(other)) << other;
    nlohmann::json x = nlohmann::json::parse(slurp(e.path())), y = nlohmann::json::parse(slurp(other));
    for (nlohmann::json* j : {&x, &y})
      if (j->contains("solver")) (*j)["solver"].erase("solve_seconds");
    EXPECT_EQ(x, y) << e.path().filename();
    ++n;
  }
  EXPECT_GE(n, 5u);  // static-bounds.json and 2 bound kinds x 2 episodes
}

const std::vector<std::string> kRun{"--episodes", "25", "--iterations", "1", "--seed", "3"};

void equivalence(int robots_per_process, int domain) {
  const fs::path dir = scratch("equivalence-" + std::to_string(robots_per_process));
  ASSERT_EQ(run(cat({"simulate", kCase1, "--out", (dir / "simulate").string(), "--certificates", "every=10"}, kRun),
                dir / "simulate.log"),
            0)
      << slurp(dir / "simulate.log");
  const int rc = run(cat({"fleet", kCase1, "--out", (dir / "fleet").string(), "--certificates", "every=10",
                          "--robots-per-process", std::to_string(robots_per_process), "--watchdog", "200"},
                         kRun, dds("equiv" + std::to_string(robots_per_process), domain)),
                     dir / "fleet.log");
  ASSERT_EQ(rc, 0) << slurp(dir / "fleet.log") << slurp(dir / "fleet/logs/coordinator.log");
  expect_same_results(dir / "simulate", dir / "fleet", true);
  std::size_t logs = 0;
  for (const auto& e : fs::directory_iterator(dir / "fleet/logs"))
    logs += e.path().filename().string().rfind("robots-", 0) == 0 ? 1 : 0;
  EXPECT_EQ(logs, static_cast<std::size_t>(8 / robots_per_process)) << "robot processes";
}

TEST(FleetProcesses, SameResultsAsSimulateEightProcesses) { equivalence(1, 150); }

TEST(FleetProcesses, SameResultsAsSimulateTwoProcesses) { equivalence(4, 151); }

/// Coordinator and one robot process hosting every robot of small.yaml, one of them started
/// `delay` after the other; the results equal simulate's.
void late_start(bool coordinator_late, int domain) {
  const fs::path dir = scratch(coordinator_late ? "late-coordinator" : "late-robots");
  const std::vector<std::string> run_flags{"--episodes", "20", "--iterations", "1", "--bounds", "adaptive"};
  ASSERT_EQ(run(cat({"simulate", kSmall, "--out", (dir / "simulate").string()}, run_flags), dir / "simulate.log"), 0);
  const std::string fleet = coordinator_late ? "late_c" : "late_r";
  const auto coordinator = [&] {
    return start("coordinator",
                 cat({"coordinator", kSmall, "--out", (dir / "fleet").string(), "--startup-timeout", "60"},
                     run_flags, dds(fleet, domain)),
                 dir / "coordinator.log");
  };
  const auto robots = [&] {
    return start("robots", cat({"robot", kSmall, "--id", "d1", "g1", "g2"}, dds(fleet, domain)), dir / "robots.log");
  };
  std::vector<Child> children;
  children.push_back(coordinator_late ? robots() : coordinator());
  std::this_thread::sleep_for(2s);
  children.push_back(coordinator_late ? coordinator() : robots());
  supervise(children, Clock::now() + 120s, 3s, coordinator_late ? 1 : 0, 20s);
  for (const Child& c : children)
    EXPECT_EQ(c.exit_code, 0) << c.name << ":\n" << slurp(c.log);
  expect_same_results(dir / "simulate", dir / "fleet", false);
}

TEST(FleetProcesses, RobotsFirstThenCoordinator) { late_start(true, 152); }

TEST(FleetProcesses, CoordinatorFirstThenRobots) { late_start(false, 153); }

TEST(FleetProcesses, RobotIdNotInTheScenarioIsRefused) {
  const fs::path dir = scratch("unknown");
  const int rc = run(cat({"robot", kSmall, "--id", "d1", "r9"}, dds("unknown", 154)), dir / "robot.log", 30s);
  EXPECT_EQ(rc, 1);
  EXPECT_NE(slurp(dir / "robot.log").find("refused: robot 'r9' is not a robot of scenario 'small'"), std::string::npos)
      << slurp(dir / "robot.log");
}

TEST(FleetProcesses, SecondClaimOfAnIdIsRefused) {
  const fs::path dir = scratch("duplicate");
  const auto fleet = dds("dup", 155);
  std::vector<Child> children;
  children.push_back(start("coordinator",
                           cat({"coordinator", kSmall, "--episodes", "10", "--iterations", "1", "--bounds",
                                "static", "--startup-timeout", "60"},
                               fleet),
                           dir / "coordinator.log"));
  children.push_back(start("first", cat({"robot", kSmall, "--id", "d1", "g1"}, fleet), dir / "first.log"));
  ASSERT_TRUE(wait_for(dir / "coordinator.log", "accepted robot g1")) << slurp(dir / "coordinator.log");
  // The coordinator still waits for g2: a second process claiming g1 now is refused.
  children.push_back(start("second", cat({"robot", kSmall, "--id", "g1"}, fleet), dir / "second.log"));
  ASSERT_TRUE(wait_for(dir / "second.log", "refused by the coordinator")) << slurp(dir / "second.log");
  children.push_back(start("third", cat({"robot", kSmall, "--id", "g2"}, fleet), dir / "third.log"));
  supervise(children, Clock::now() + 90s, 3s, 0, 20s);
  EXPECT_EQ(children[0].exit_code, 0) << slurp(dir / "coordinator.log");
  EXPECT_EQ(children[1].exit_code, 0) << slurp(dir / "first.log");
  EXPECT_EQ(children[2].exit_code, 1) << slurp(dir / "second.log");
  EXPECT_EQ(children[3].exit_code, 0) << slurp(dir / "third.log");
  EXPECT_NE(slurp(dir / "second.log").find("(duplicate id): robot g1 is already run by"), std::string::npos)
      << slurp(dir / "second.log");
  EXPECT_NE(slurp(dir / "coordinator.log").find("refused robot 'g1'"), std::string::npos);
}

TEST(FleetProcesses, MissingRobotsAreReportedAfterTheStartupTimeout) {
  const fs::path dir = scratch("missing");
  const auto fleet = dds("missing", 156);
  std::vector<Child> children;
  children.push_back(start("coordinator",
                           cat({"coordinator", kSmall, "--episodes", "5", "--iterations", "1", "--startup-timeout", "3"},
                               fleet),
                           dir / "coordinator.log"));
  children.push_back(start("robot", cat({"robot", kSmall, "--id", "g1"}, fleet), dir / "robot.log"));
  supervise(children, Clock::now() + 60s, 3s, 0, 20s);
  EXPECT_EQ(children[0].exit_code, 1) << slurp(dir / "coordinator.log");
  EXPECT_NE(slurp(dir / "coordinator.log").find("robot(s) d1, g2 did not announce themselves within 3"),
            std::string::npos)
      << slurp(dir / "coordinator.log");
  EXPECT_EQ(children[1].exit_code, 1) << "the robot sees the coordinator abort:\n" << slurp(dir / "robot.log");
  EXPECT_NE(slurp(dir / "robot.log").find("aborted"), std::string::npos) << slurp(dir / "robot.log");
}

}  // namespace
}  // namespace twtlkit::cli
