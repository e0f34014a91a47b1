// The fleet survives faults (issue 11), as processes on loopback: a robot process killed with
// SIGKILL mid-run is found dead within --robot-timeout, recorded failed from the episode it owed,
// re-planned around, and the run goes on; restarted with its --state-dir it resumes from its last
// checkpoint (its counts exactly those of the file) and rejoins at the next episode boundary; every
// certificate written meanwhile audits VALID. When the robots left cannot meet the thresholds even
// with the static bounds, the coordinator stops with the tasks and exits 1, results so far written.
// Every process is bounded by its own timeouts and this test's watchdog (own PIDs only).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>

#include <cstdlib>
#include <random>
#include <regex>

#include "process_test_util.hpp"

namespace twtlkit::cli {
namespace {

const std::string kTight = std::string(TWTLKIT_FLEET_TEST_DATA) + "/small-tight.yaml";

/// The value of the "KEY v" line of a checkpoint, -1 if none.
long long checkpoint_number(const std::string& text, const std::string& key) {
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (line.rfind(key + " ", 0) == 0) return std::stoll(line.substr(key.size() + 1));
  return -1;
}

/// Σ of every count on the "KEY k size v…" lines of a checkpoint (read here independently of the
/// library's decoder).
unsigned long long checkpoint_sum(const std::string& text, const std::string& key) {
  std::istringstream in(text);
  unsigned long long sum = 0;
  for (std::string line; std::getline(in, line);) {
    std::istringstream w(line);
    std::string k;
    std::size_t task = 0, size = 0;
    if (!(w >> k) || k != key || !(w >> task >> size)) continue;
    for (std::size_t i = 0; i < size; ++i) {
      unsigned long long x = 0;
      w >> x;
      sum += x;
    }
  }
  return sum;
}

/// Waits (bounded) until robot `id`'s checkpoint in `dir` says at least `episodes`.
bool wait_for_checkpoint(const fs::path& dir, const std::string& id, long long episodes) {
  const auto deadline = Clock::now() + 60s;
  while (Clock::now() < deadline) {
    if (checkpoint_number(slurp(dir / (id + ".state")), "episodes") >= episodes) return true;
    std::this_thread::sleep_for(10ms);
  }
  return false;
}

/// Occurrences of `text` in `haystack`.
std::size_t occurrences(const std::string& haystack, const std::string& text) {
  std::size_t n = 0;
  for (std::size_t at = haystack.find(text); at != std::string::npos;
       at = haystack.find(text, at + 1))
    ++n;
  return n;
}

/// Starts robots d1, g1, g2 of `scenario`, one process each, checkpointing into `state`.
void start_robots(std::vector<Child>& children, const std::string& scenario, const fs::path& state,
                  const std::vector<std::string>& fleet, const fs::path& dir) {
  for (const char* id : {"d1", "g1", "g2"})
    children.push_back(start(id,
                             cat({"robot", scenario, "--id", id, "--state-dir", state.string(),
                                  "--coordinator-timeout", "60"},
                                 fleet),
                             dir / (std::string(id) + ".log")));
}

int audit(const fs::path& certificate, const fs::path& log) {
  return run({"audit", certificate.string()}, log, 60s);
}

TEST(FleetFaults, KilledRobotIsReplannedAroundThenRestartsFromItsCheckpoint) {
  const fs::path dir = scratch("kill-restart");
  const fs::path state = dir / "state";
  const auto fleet = dds("faults_kill", 170);
  const double timeout = 2.0;
  std::vector<Child> children;
  children.push_back(start(
      "coordinator",
      cat({"coordinator", kSmall, "--episodes", "600", "--iterations", "1", "--bounds", "adaptive",
           "--robot-timeout", "2", "--out", (dir / "out").string(), "--certificates", "every=25",
           // Paced, so the run outlasts the restart even on a fast machine (≥ 12 s in all).
           "--episode-period", "0.02"},
          fleet),
      dir / "coordinator.log"));
  start_robots(children, kSmall, state, fleet, dir);
  ASSERT_TRUE(wait_for_checkpoint(state, "g2", 80)) << slurp(dir / "coordinator.log");
  ASSERT_EQ(kill(children[3].pid, SIGKILL), 0);  // g2, by its own PID
  const auto killed_at = Clock::now();
  ASSERT_TRUE(wait_for(dir / "coordinator.log", "robot g2 FAILED", 30s))
      << slurp(dir / "coordinator.log");
  const double latency = std::chrono::duration<double>(Clock::now() - killed_at).count();
  std::cout << "detection latency " << latency << " s (robot timeout " << timeout << " s)\n";
  RecordProperty("detection_latency_seconds", std::to_string(latency));
  // Silence counts from g2's last message, sent at most a retry interval (0.5 s) before the kill.
  EXPECT_GE(latency, timeout - 0.6);
  EXPECT_LE(latency, timeout + 1.5);  // + the coordinator's polling and a loaded machine

  // What the restarted robot must resume: the file as the killed process left it.
  const std::string saved = slurp(state / "g2.state");
  const long long done = checkpoint_number(saved, "episodes");
  children.push_back(start("g2 again",
                           cat({"robot", kSmall, "--id", "g2", "--state-dir", state.string(),
                                "--coordinator-timeout", "60"},
                               fleet),
                           dir / "g2-again.log"));
  supervise(children, Clock::now() + 120s, 3s, 0, 20s);
  EXPECT_EQ(children[0].exit_code, 0) << slurp(dir / "coordinator.log");
  EXPECT_EQ(children[1].exit_code, 0) << slurp(dir / "d1.log");
  EXPECT_EQ(children[2].exit_code, 0) << slurp(dir / "g1.log");
  EXPECT_EQ(children[3].exit_code, 128 + SIGKILL);
  EXPECT_EQ(children[4].exit_code, 0) << slurp(dir / "g2-again.log");

  // Failure at the episode g2 owed: the one after its last checkpoint's, or the one whose outcome
  // it had not sent yet (the checkpoint goes to disk before the outcome goes out).
  const std::string summary = slurp(dir / "out/summary.txt");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(
      summary, m, std::regex("failure: robot g2 from episode (\\d+): no (stats|outcome)")))
      << summary;
  const long long failed_at = std::stoll(m[1]);
  EXPECT_TRUE(failed_at == done || failed_at == done - 1) << failed_at << " vs checkpoint " << done;
  EXPECT_NE(summary.find("re-plan of episode " + std::to_string(failed_at) + " (failed: g2)"),
            std::string::npos)
      << summary;
  ASSERT_TRUE(
      std::regex_search(summary, m, std::regex("restart: robot g2 back from episode (\\d+)")))
      << summary;
  EXPECT_GT(std::stoll(m[1]), failed_at);
  // The restarted process resumed exactly the file's counts (summed here from the file itself).
  const std::string again = slurp(dir / "g2-again.log");
  EXPECT_NE(again.find("from its checkpoint after " + std::to_string(done) +
                       " episodes (sum n = " + std::to_string(checkpoint_sum(saved, "n")) +
                       ", sum n_S = " + std::to_string(checkpoint_sum(saved, "n_success")) + ","),
            std::string::npos)
      << again << "\n"
      << saved.substr(0, 400);
  // Its last checkpoint is that of the run's end, and it learned on from the resumed counts.
  const std::string final_state = slurp(state / "g2.state");
  EXPECT_EQ(checkpoint_number(final_state, "episodes"), 600);
  EXPECT_GE(checkpoint_sum(final_state, "n"), checkpoint_sum(saved, "n"));

  // Every certificate of the run audits VALID, those around the failure included.
  std::size_t audited = 0;
  for (const auto& e : fs::directory_iterator(dir / "out/certificates")) {
    if (e.path().filename() == "static-bounds.json") continue;
    const fs::path log = dir / ("audit-" + e.path().stem().string() + ".log");
    EXPECT_EQ(audit(e.path(), log), 0) << slurp(log);
    EXPECT_NE(slurp(log).find("VALID"), std::string::npos) << slurp(log);
    ++audited;
  }
  EXPECT_EQ(audited, 24u);  // episodes 0, 25, …, 575
}

TEST(FleetFaults, RobotsLeftBelowTheThresholdsStopTheRunWithAReport) {
  const fs::path dir = scratch("kill-stop");
  const auto fleet = dds("faults_stop", 171);
  std::vector<Child> children;
  children.push_back(start(
      "coordinator",
      cat({"coordinator", kTight, "--episodes", "400", "--iterations", "1", "--bounds", "static",
           "--robot-timeout", "1.5", "--out", (dir / "out").string(), "--format", "json"},
          fleet),
      dir / "coordinator.log"));
  start_robots(children, kTight, dir / "state", fleet, dir);
  ASSERT_TRUE(wait_for_checkpoint(dir / "state", "d1", 40)) << slurp(dir / "coordinator.log");
  ASSERT_EQ(kill(children[1].pid, SIGKILL), 0);  // the drone d1
  supervise(children, Clock::now() + 90s, 3s, 0, 20s);
  const std::string log = slurp(dir / "coordinator.log");
  EXPECT_EQ(children[0].exit_code, 1) << log;
  EXPECT_NE(log.find("the run stopped: static bounds, iteration 0, episode "), std::string::npos)
      << log;
  EXPECT_NE(log.find("allocation infeasible with the static lower bounds (Assumption 2 fails) for "
                     "the 2 robot(s) left"),
            std::string::npos)
      << log;
  // The results so far are written, the stop and the failure in them.
  for (const char* f : {"rates.csv", "rewards.csv", "shares.csv", "summary.txt"})
    EXPECT_TRUE(fs::exists(dir / "out" / f)) << f;
  const std::string summary = slurp(dir / "out/summary.txt");
  EXPECT_NE(summary.find("failure: robot d1 from episode"), std::string::npos) << summary;
  EXPECT_NE(summary.find("STOPPED: static bounds, iteration 0, episode"), std::string::npos)
      << summary;
  EXPECT_NE(log.find("\"stopped\":"), std::string::npos) << log;  // --format json says it too
  EXPECT_NE(log.find("\"failures\":"), std::string::npos) << log;
  // The robots left were told the run was aborted and left by themselves.
  EXPECT_EQ(children[2].exit_code, 1) << slurp(dir / "g1.log");
  EXPECT_NE(slurp(dir / "g1.log").find("aborted"), std::string::npos) << slurp(dir / "g1.log");
}

/// The count of `reason` on the summary's "messages ignored or rejected:" line.
long long ignored(const std::string& summary, const std::string& reason) {
  std::smatch m;
  if (!std::regex_search(summary, m, std::regex("[:;] " + reason + " (\\d+)(;|\n)"))) return -1;
  return std::stoll(m[1]);
}

TEST(FleetFaults, InjectedBadMessagesAreDroppedCountedAndChangeNothing) {
  const fs::path dir = scratch("inject");
  const std::vector<std::string> flags{"--episodes",     "2000",     "--iterations", "1",
                                       "--bounds",       "adaptive", "--seed",       "4",
                                       "--certificates", "every=40"};
  ASSERT_EQ(run(cat({"simulate", kSmall, "--out", (dir / "simulate").string()}, flags),
                dir / "simulate.log"),
            0)
      << slurp(dir / "simulate.log");
  const auto fleet = dds("faults_inject", 172);
  std::vector<Child> children;
  children.push_back(start(
      "coordinator", cat({"coordinator", kSmall, "--out", (dir / "fleet").string()}, flags, fleet),
      dir / "coordinator.log"));
  children.push_back(
      start("robots", cat({"robot", kSmall, "--id", "d1", "g1", "g2"}, fleet), dir / "robots.log"));
  Child injector;
  injector.name = "fault injector";
  injector.log = (dir / "injector.log").string();
  std::string error;
  const std::vector<std::string> argv{TWTLKIT_FAULT_INJECTOR,
                                      "--fleet",
                                      fleet[1],
                                      "--domain",
                                      fleet[3],
                                      "--rounds",
                                      "20",
                                      "--timeout",
                                      "60"};
  ASSERT_TRUE(spawn(injector, argv, error)) << error;
  children.push_back(injector);
  supervise(children, Clock::now() + 120s, 3s, 0, 20s);
  EXPECT_EQ(children[0].exit_code, 0) << slurp(dir / "coordinator.log");
  EXPECT_EQ(children[1].exit_code, 0) << slurp(dir / "robots.log");
  ASSERT_EQ(children[2].exit_code, 0) << slurp(dir / "injector.log");
  // Nothing changed: the run's outputs are simulate's (same seed), allocations of the certificates
  // too.
  for (const char* f : {"rates.csv", "rewards.csv", "shares.csv"})
    EXPECT_EQ(slurp(dir / "fleet" / f), slurp(dir / "simulate" / f)) << f;
  std::size_t compared = 0;
  for (const auto& e : fs::directory_iterator(dir / "simulate/certificates")) {
    if (e.path().filename() == "static-bounds.json") continue;
    const std::string a = slurp(e.path()),
                      b = slurp(dir / "fleet/certificates" / e.path().filename());
    const std::regex seconds("\"solve_seconds\": *[0-9.e+-]+");
    EXPECT_EQ(std::regex_replace(a, seconds, ""), std::regex_replace(b, seconds, ""))
        << e.path().filename();
    ++compared;
  }
  EXPECT_EQ(compared, 50u);
  // Every injected message was dropped and counted by its reason (20 rounds of each).
  const std::string summary = slurp(dir / "fleet/summary.txt");
  EXPECT_EQ(ignored(summary, "rejected: not finite"), 20) << summary;
  EXPECT_EQ(ignored(summary, "rejected: out of range"), 40)
      << summary;  // a bound and an outcome's task
  EXPECT_EQ(ignored(summary, "rejected: wrong number of tasks"), 20) << summary;
  EXPECT_EQ(ignored(summary, "rejected: unknown robot"), 20) << summary;
  EXPECT_EQ(ignored(summary, "rejected: wrong run"), 20) << summary;
  EXPECT_EQ(ignored(summary, "rejected: inconsistent"), 20) << summary;
  EXPECT_EQ(ignored(summary, "from an unaccepted sender"), 20) << summary;
  const std::string log = slurp(dir / "coordinator.log");
  EXPECT_NE(log.find("refused robot 'r9'"), std::string::npos) << log;
  // The robots dropped the NaN assignment (each of the 20, logged).
  const std::string robots = slurp(dir / "robots.log");
  EXPECT_NE(robots.find("(not finite): assignment of robot d1, episode 1: P[0] is nan"),
            std::string::npos)
      << robots;
}

TEST(FleetFaults, StalledRobotIsCountedOutThenRejoinsByItself) {
  const fs::path dir = scratch("stall");
  const auto fleet = dds("faults_stall", 174);
  std::vector<Child> children;
  children.push_back(
      start("coordinator",
            cat({"coordinator", kSmall, "--episodes", "1500", "--iterations", "1", "--bounds",
                 "adaptive", "--robot-timeout", "1", "--out", (dir / "out").string(),
                 "--episode-period", "0.005"},  // the run outlasts the rejoin (≥ 7.5 s)
                fleet),
            dir / "coordinator.log"));
  start_robots(children, kSmall, dir / "state", fleet, dir);
  ASSERT_TRUE(wait_for_checkpoint(dir / "state", "g1", 60)) << slurp(dir / "coordinator.log");
  ASSERT_EQ(kill(children[2].pid, SIGSTOP), 0);  // g1 stalls (by its own PID)
  const bool counted_out = wait_for(dir / "coordinator.log", "robot g1 FAILED", 30s);
  ASSERT_EQ(kill(children[2].pid, SIGCONT), 0);
  ASSERT_TRUE(counted_out) << slurp(dir / "coordinator.log");
  supervise(children, Clock::now() + 90s, 3s, 0, 20s);
  EXPECT_EQ(children[0].exit_code, 0) << slurp(dir / "coordinator.log");
  EXPECT_EQ(children[2].exit_code, 0) << slurp(dir / "g1.log");
  EXPECT_NE(
      slurp(dir / "g1.log").find("counts this robot out of the run; announcing again to rejoin"),
      std::string::npos)
      << slurp(dir / "g1.log");
  const std::string summary = slurp(dir / "out/summary.txt");
  EXPECT_EQ(occurrences(summary, "  failure: robot g1 from episode "), 1u) << summary;
  EXPECT_EQ(occurrences(summary, "  restart: robot g1 back from episode "), 1u) << summary;
  // Same process, nothing lost: it ends the run with the others.
  EXPECT_EQ(checkpoint_number(slurp(dir / "state/g1.state"), "episodes"), 1500);
}

// The soak test: a run with random robot kills (SIGKILL) and restarts from the state dir every few
// hundred episodes; nothing is lost — every kill is one failure and one restart in the summary,
// every restarted process resumed exactly its file's counts, every robot ends with the run's last
// episode in its checkpoint. Short for CI (2000 episodes); TWTLKIT_SOAK_EPISODES=N makes it longer.
TEST(FleetFaults, SoakRandomKillsAndRestartsLoseNothing) {
  const char* env = std::getenv("TWTLKIT_SOAK_EPISODES");
  const long long episodes = env ? std::max(1000LL, std::atoll(env)) : 2000;
  const fs::path dir = scratch("soak");
  const fs::path state = dir / "state";
  const auto fleet = dds("faults_soak", 173);
  const std::vector<std::string> ids{"d1", "g1", "g2"};
  std::vector<Child> children;
  children.push_back(
      start("coordinator",
            cat({"coordinator", kSmall, "--episodes", std::to_string(episodes), "--iterations", "1",
                 "--bounds", "adaptive", "--robot-timeout", "1", "--out", (dir / "out").string(),
                 // Paced: the 300 episodes after the last kill (≥ 3 s) outlast its rejoin.
                 "--episode-period", "0.01"},
                fleet),
            dir / "coordinator.log"));
  start_robots(children, kSmall, state, fleet, dir);
  std::vector<std::size_t> process_of{1, 2, 3};  // the current process of each robot
  std::mt19937 random(20261217);
  const auto deadline = Clock::now() + std::chrono::seconds(60 + episodes / 20);
  struct Kill {
    std::string robot, saved, log;
  };
  std::vector<Kill> kills;
  long long next_kill = 200 + static_cast<long long>(random() % 300);
  while (Clock::now() < deadline && next_kill < episodes - 300) {
    const std::size_t r = random() % ids.size();
    const std::string& id = ids[r];
    // Kill it once it has done `next_kill` episodes (bounded wait; the run may end first).
    bool due = false;
    while (Clock::now() < deadline && !children[0].exit_code) {
      if (checkpoint_number(slurp(state / (id + ".state")), "episodes") >= next_kill) {
        due = true;
        break;
      }
      std::this_thread::sleep_for(5ms);
      int status = 0;
      if (waitpid(children[0].pid, &status, WNOHANG) == children[0].pid)
        children[0].exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    }
    if (!due) break;
    ASSERT_EQ(kill(children[process_of[r]].pid, SIGKILL), 0);
    const std::string failed = "robot " + id + " FAILED",
                      back = "robot " + id + " rejoins at episode";
    const std::size_t failures_before = occurrences(slurp(dir / "coordinator.log"), failed);
    const std::size_t rejoins_before = occurrences(slurp(dir / "coordinator.log"), back);
    bool detected = false;
    while (Clock::now() < deadline && !detected) {
      detected = occurrences(slurp(dir / "coordinator.log"), failed) > failures_before;
      std::this_thread::sleep_for(10ms);
    }
    ASSERT_TRUE(detected) << slurp(dir / "coordinator.log");
    const fs::path log = dir / (id + "-" + std::to_string(kills.size()) + ".log");
    kills.push_back({id, slurp(state / (id + ".state")), log.string()});
    children.push_back(start(id + " again",
                             cat({"robot", kSmall, "--id", id, "--state-dir", state.string(),
                                  "--coordinator-timeout", "60"},
                                 fleet),
                             log));
    process_of[r] = children.size() - 1;
    bool rejoined = false;
    while (Clock::now() < deadline && !rejoined) {
      rejoined = occurrences(slurp(dir / "coordinator.log"), back) > rejoins_before;
      std::this_thread::sleep_for(10ms);
    }
    ASSERT_TRUE(rejoined) << slurp(dir / "coordinator.log");
    next_kill = checkpoint_number(kills.back().saved, "episodes") + 150 +
                static_cast<long long>(random() % 250);
  }
  supervise(children, std::max(deadline, Clock::now() + 30s), 3s, 0, 20s);
  EXPECT_EQ(children[0].exit_code, 0) << slurp(dir / "coordinator.log");
  EXPECT_GE(kills.size(), 2u) << "the run ended before the kills";
  for (std::size_t r = 0; r < ids.size(); ++r) {
    EXPECT_EQ(children[process_of[r]].exit_code, 0) << slurp(children[process_of[r]].log);
    EXPECT_EQ(checkpoint_number(slurp(state / (ids[r] + ".state")), "episodes"), episodes)
        << ids[r];
  }
  const std::string summary = slurp(dir / "out/summary.txt");
  EXPECT_EQ(occurrences(summary, "  failure: robot "), kills.size()) << summary;
  EXPECT_EQ(occurrences(summary, "  restart: robot "), kills.size()) << summary;
  for (const Kill& k : kills) {
    const std::string again = slurp(k.log);
    EXPECT_NE(
        again.find("from its checkpoint after " +
                   std::to_string(checkpoint_number(k.saved, "episodes")) +
                   " episodes (sum n = " + std::to_string(checkpoint_sum(k.saved, "n")) +
                   ", sum n_S = " + std::to_string(checkpoint_sum(k.saved, "n_success")) + ","),
        std::string::npos)
        << again;
  }
  std::smatch m;
  std::regex_search(summary, m, std::regex("messages ignored or rejected:[^\n]*"));
  std::cout << "soak: " << episodes << " episodes, " << kills.size() << " kills, "
            << occurrences(summary, "  restart: robot ") << " restarts; " << m.str() << "\n";
}

}  // namespace
}  // namespace twtlkit::cli
