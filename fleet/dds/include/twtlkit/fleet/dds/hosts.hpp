#pragma once
// The two ends of the fleet protocol (protocol.hpp) on DDS:
//   - run_robot: one robot (a RobotNode) in a robot process — announces itself until the
//   coordinator
//     accepts or refuses it, then answers every run's assignments until the coordinator finishes;
//     counted out of a run while still alive (it stalled past the robot timeout), it announces
//     itself again and rejoins with what it learned;
//   - RobotLink: the coordinator's end — admits the scenario's robots (refusing unknown ids, a
//   second
//     claim of an id, another scenario), then per episode gathers every robot's stats, sends the
//     assignments and gathers the outcomes.
// Start-up order does not matter: robots announce repeatedly, run parameters and status are
// transient-local. A message lost while endpoints were still matching is repaired by the robot's
// retry (it repeats its last stats/outcome after `retry` without an answer) and the coordinator's
// answer to a repeated stats (it repeats that robot's assignment). Duplicates, stale episodes and
// messages of unaccepted instances are ignored and counted. Both ends log through a callback (the
// library never prints).

#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "twtlkit/fleet/dds/bus.hpp"
#include "twtlkit/fleet/robot_node.hpp"
#include "twtlkit/fleet/transport.hpp"

namespace twtlkit::fleet::dds {

using LogSink = std::function<void(const std::string& line)>;

/// What the coordinator could not do with its robots (missing at start-up, silent past the
/// timeout); the message names the robots.
class FleetError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// ---------------------------------------------------------------- robot side

struct RobotOptions {
  std::string scenario_sha256;
  std::optional<std::uint64_t> seed;  ///< when set, a run with another seed is refused
  std::chrono::milliseconds retry{500};
  /// Give up when the coordinator has said nothing for this long.
  std::chrono::milliseconds coordinator_timeout{60000};
  /// Robot restart (issue 11): asked when a run starts; a checkpoint of that run (run id) makes the
  /// robot resume from it (RobotNode::resume_run) and rejoin at the coordinator's next episode.
  std::function<std::optional<RobotCheckpoint>(const std::string& run_id)> resume;
  /// Called after every episode, before its outcome is sent, with the checkpoint of the robot then
  /// (so that what the coordinator counts is on disk first); an exception ends the robot (Aborted).
  std::function<void(const RobotCheckpoint&)> checkpoint;
};

enum class RobotExit { Finished, Refused, Aborted, TimedOut, SeedMismatch };
[[nodiscard]] const char* robot_exit_name(RobotExit exit);

struct RobotReport {
  RobotExit exit = RobotExit::TimedOut;
  std::string detail;
  std::uint64_t runs = 0;
  std::uint64_t episodes = 0;
  std::uint64_t retries = 0;      ///< repeated stats/outcomes
  std::uint64_t duplicates = 0;   ///< assignments ignored as already executed / stale
  std::uint64_t resumed_from = 0;  ///< episodes done according to the checkpoint resumed (0: none)
  bool resumed = false;
  std::uint64_t readmissions =
      0;  ///< times it found itself out of the run (still alive) and rejoined
  RejectionCounts rejected;
};

/// Runs `node` on its own endpoint set of `participant` until the coordinator finishes or aborts,
/// refuses the robot, or stays silent past the timeout. Blocking; one thread per hosted robot.
RobotReport run_robot(Participant& participant, RobotNode& node, const Expectations& expect,
                      const RobotOptions& options, const LogSink& log);

// ---------------------------------------------------------------- coordinator side

struct LinkOptions {
  std::string scenario_sha256;
  std::chrono::milliseconds startup_timeout{60000};  ///< for every robot to announce itself
  /// Silence of a robot that owes a message after which it is out of the run (a robot waiting for
  /// an answer repeats its last message every RobotOptions::retry, so a live one is never silent
  /// that long; keep it well above the retry interval).
  std::chrono::milliseconds robot_timeout{30000};
  std::chrono::milliseconds heartbeat{1000};          ///< status republished while waiting
  /// Least wall time from one episode's start to the next (0: as fast as the robots answer). A
  /// real fleet's episodes take physical time; this lets a run on loopback take it too.
  std::chrono::milliseconds episode_period{0};
  std::chrono::milliseconds linger{3000};            ///< waiting for robots to leave at the end
  /// DDS Security: per robot of the scenario, its certificate's subject hash; a robot's messages
  /// are then accepted only from a participant authenticated as it (EndpointOptions).
  std::vector<SubjectHash> robot_identities;
};

struct LinkCounters {
  std::uint64_t refusals = 0;
  std::uint64_t duplicates = 0;          ///< repeated stats/outcomes ignored
  std::uint64_t stale = 0;               ///< messages of a past episode
  std::uint64_t foreign = 0;             ///< loop messages of an instance that holds no claim
  std::uint64_t resent_assignments = 0;  ///< answers to a robot's repeated stats
  RejectionCounts rejected;
};

/// The DDS transport: the coordinator's end of the fleet protocol.
class RobotLink final : public Transport {
 public:
  /// `expect` names the fleet, robots and tasks; `log` receives one line per event worth a log.
  RobotLink(Participant& participant, Expectations expect, LinkOptions options, LogSink log);
  ~RobotLink() override;
  RobotLink(const RobotLink&) = delete;
  RobotLink& operator=(const RobotLink&) = delete;

  /// Blocks until every robot of the scenario has been accepted. Throws FleetError naming the
  /// missing robots after the start-up timeout (the status says ABORTED then).
  void admit_robots();

  /// Announces a run (RunParameters, transient-local) under a fresh run id (run_id()).
  void begin_run(const RunParameters& run) override;
  [[nodiscard]] const std::string& run_id() const;

  /// The stats for `episode` of every live robot (alive[i] and not found dead), in robot order,
  /// plus those of restarted robots re-admitted since (they rejoin here). A robot is found dead by
  /// a missed deadline: it owes its stats and has sent nothing for the robot timeout (counted from
  /// the start of the wait or its last message, whichever is later) — or it announced that it
  /// leaves. It is then out of the run (take_events), and its instance's messages are foreign.
  [[nodiscard]] std::vector<fleet::RobotStats> stats(std::uint64_t episode,
                                                    const std::vector<bool>& alive) override;

  /// Sends the assignments and returns the outcomes of the robots that answered, robot order;
  /// robots found dead meanwhile (as for stats) are left out and reported by take_events.
  [[nodiscard]] std::vector<fleet::EpisodeOutcome> execute(
      std::uint64_t episode, const std::vector<AssignmentMessage>& assignments) override;

  [[nodiscard]] TransportEvents take_events() override;

  /// Status FINISHED (ok) or ABORTED (message), then waits (bounded) for the robots to leave.
  void finish(bool ok, const std::string& message);

  [[nodiscard]] LinkCounters counters() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace twtlkit::fleet::dds
