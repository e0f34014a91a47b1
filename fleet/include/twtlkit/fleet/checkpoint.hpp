#pragma once
// A robot's checkpoint (issue 11): what a robot process needs to resume a run after a crash without
// losing anything it learned — its LearnedState (robot_agent.hpp: current cell, TD(0) values,
// counts n and n_S per task and initial state, Q-table), the position of its random stream, and how
// many episodes of which run it has done — bound to the robot id and the scenario's SHA-256, and
// sealed by the SHA-256 of its own text. Decoding refuses, with a message that says why, a text
// that is cut short or altered (checksum), another robot's or another scenario's (foreign), or one
// whose numbers do not fit (never a silently trusted state).
//
// Format: UTF-8 text, one "key value…" line per item, doubles as C99 hexadecimal floats (exact
// round trip), the Mersenne Twister state as the standard library writes it (operator<<, exact),
// and a last line "sha256 HEX" over every byte before it. Writing it atomically to disk is the
// caller's business (cli/io.hpp write_atomic). O(size of the state) both ways.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "twtlkit/fleet/robot_agent.hpp"

namespace twtlkit::fleet {

struct RobotCheckpoint {
  std::string robot_id;
  std::uint32_t robot_index = 0;
  std::string scenario_sha256;
  std::string run_id;               ///< the coordinator's run (Envelope::run_id)
  std::uint64_t episodes_done = 0;  ///< the next episode the robot would run
  LearnedState learned;
  std::string stream;  ///< the random stream's state (mdp::Rng, operator<<)
  friend bool operator==(const RobotCheckpoint&, const RobotCheckpoint&) = default;
};

[[nodiscard]] std::string encode_checkpoint(const RobotCheckpoint& checkpoint);

struct CheckpointRead {
  std::optional<RobotCheckpoint> checkpoint;
  std::string error;  ///< why not, when checkpoint is empty
};

/// Decodes `text` and checks that it is robot `robot_id`'s for the scenario with `scenario_sha256`.
[[nodiscard]] CheckpointRead decode_checkpoint(std::string_view text, std::string_view robot_id,
                                               std::string_view scenario_sha256);

}  // namespace twtlkit::fleet
