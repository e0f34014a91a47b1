#pragma once
// The fleet protocol's messages as the project sees them: the loop's own messages (RobotStats,
// Assignment, EpisodeOutcome of the bi-level loop, paper Alg. 2/3) wrapped with what a distributed
// fleet needs to correlate and check them, plus the messages only a real fleet has — robot
// presence (announce/leave), the coordinator's status and the run parameters.
//
// These are the types a transport hands to the loop. The DDS transport decodes its wire types
// (fleet/msg/twtlkit_msgs.idl) into them and passes them on only after `check` (check.hpp) accepted
// them. Every message carries an Envelope (fleet, run, sender incarnation, per-sender sequence
// number); loop messages also carry their episode and robot (index and id), so (fleet, run, episode,
// robot) names a message and (sender, sequence) orders one sender's messages — enough to drop
// duplicates and stale messages (robot restarts and message faults, issue 11).
//
// Protocol, per run (RunParameters with a fresh run_id):
//   robot: Stats(e=0) → [Assignment(e) → run episode → Outcome(e), Stats(e+1)] for e = 0…E−1;
//   coordinator: waits for Stats(e) of every robot, allocates (Alg. 3), sends one Assignment(e) per
//   robot, waits for every Outcome(e). A robot repeats its last Stats/Outcome when no Assignment
//   arrives within the retry interval, and the coordinator answers a repeated Stats(e) it already
//   decided with the same Assignment(e) — so a message lost while DDS endpoints were still matching
//   (volatile topics drop what was written before the match) costs one retry, not the run.

#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "twtlkit/fleet/coordinator.hpp"
#include "twtlkit/fleet/robot_agent.hpp"

namespace twtlkit::fleet {

/// Who sent a message, for which fleet and run, and in what order.
struct Envelope {
  std::string fleet;
  std::string run_id;           ///< empty before a run exists (presence, start-up status)
  std::string sender;           ///< the sender's incarnation (unique per process start, endpoint set)
  std::uint64_t sequence = 0;   ///< per sender, strictly increasing from 1
};

// ---------------------------------------------------------------- fleet membership

enum class PresenceKind : std::uint8_t { Announce = 0, Leave = 1 };

/// Robot → coordinator: a robot claims (or releases) its scenario id.
struct RobotPresence {
  PresenceKind kind = PresenceKind::Announce;
  std::string robot_id;
  std::uint32_t robot_index = 0;
  std::string scenario_sha256;  ///< hex SHA-256 of the scenario file the robot runs
};

enum class RunPhase : std::uint8_t { WaitingForRobots = 0, Running = 1, Finished = 2, Aborted = 3 };
[[nodiscard]] const char* run_phase_name(RunPhase phase);

struct RobotClaim {
  std::string robot_id;
  std::string instance;  ///< Envelope::sender of the robot's endpoint set
};

enum class RefusalReason : std::uint8_t { UnknownRobot = 0, DuplicateId = 1, ScenarioMismatch = 2 };
[[nodiscard]] const char* refusal_reason_name(RefusalReason reason);

struct RobotRefusal {
  std::string robot_id;
  std::string instance;
  RefusalReason reason = RefusalReason::UnknownRobot;
  std::string detail;
};

/// Coordinator → all: the coordinator's current state (republished on every change).
struct CoordinatorStatus {
  RunPhase phase = RunPhase::WaitingForRobots;
  std::uint64_t episode = 0;
  std::vector<RobotClaim> accepted;
  std::vector<RobotRefusal> refused;
  std::string message;
};

/// Coordinator → robots: one run of the loop. A robot starts every run from fresh learned state
/// and the random stream make_stream(seed, iteration, robot_index), as simulate does, so the run's
/// numbers depend only on these parameters, not on the transport.
struct RunParameters {
  std::string scenario_name;
  std::string scenario_sha256;
  std::uint32_t run_index = 0;
  std::uint64_t iteration = 0;
  std::uint64_t seed = 1;
  std::uint64_t episodes = 0;
  fleet::BoundKind bounds = fleet::BoundKind::Adaptive;
  fleet::AgentOptions agent;
  std::vector<std::string> task_names;
  std::vector<double> thresholds;
  std::vector<std::string> robot_ids;
};

// ---------------------------------------------------------------- the loop's messages

/// Robot → coordinator before episode `episode`; stats.robot is the robot's index.
struct StatsMessage {
  std::uint64_t episode = 0;
  std::string robot_id;
  fleet::RobotStats stats;
};

/// Coordinator → robot for episode `episode`.
struct AssignmentMessage {
  std::uint64_t episode = 0;
  std::string robot_id;
  std::uint32_t robot_index = 0;
  fleet::Assignment assignment;          ///< K+1 entries, the last one the virtual task
  fleet::BoundKind bounds_used = fleet::BoundKind::Adaptive;
  bool fell_back = false;
};

/// Robot → coordinator after episode `episode`; outcome.robot is the robot's index.
struct OutcomeMessage {
  std::uint64_t episode = 0;
  std::string robot_id;
  fleet::EpisodeOutcome outcome;
};

using Message = std::variant<RobotPresence, CoordinatorStatus, RunParameters, StatsMessage,
                             AssignmentMessage, OutcomeMessage>;

/// A message with its envelope, as a transport delivers it.
struct Received {
  Envelope envelope;
  Message message;
};

}  // namespace twtlkit::fleet
