#pragma once
// Checking a message that arrived from another process before the loop may use it. A transport
// that crosses a process boundary (DDS) passes a message on only when `check` finds nothing wrong;
// otherwise the message is dropped, the Rejection counted and reported (never a crash, never a
// changed allocation). What is checked (all O(K) per message):
//   - the envelope: the fleet is ours, the sender is named, sequence numbers start at 1;
//   - the run: loop messages (stats, assignment, outcome) belong to the expected run;
//   - the robot: index and id name the same robot of the scenario;
//   - the contents: K task entries (K+1 for a distribution), every number finite, probabilities and
//     bounds in [0, 1], a distribution summing to 1, n_success ≤ n, the adaptive bound equal to the
//     confidence bound when it comes from data and to the static bound otherwise (Alg. 2 line 37),
//     an executed task in 0…K, "satisfied" only for a real task;
//   - run parameters: the coordinator's tasks and robots are the receiver's scenario's.
// A robot id that is not in the scenario is NOT a rejection for presence messages: refusing a claim
// is the coordinator's decision, which it publishes (CoordinatorStatus::refused).

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "twtlkit/fleet/protocol.hpp"

namespace twtlkit::fleet {

enum class RejectReason : std::uint8_t {
  Malformed,        ///< not decodable into the protocol (unknown enum value, …)
  WrongFleet,
  WrongRun,
  UnknownRobot,
  WrongTaskCount,
  NotFinite,        ///< NaN or infinity
  OutOfRange,       ///< a probability / bound outside [0, 1], a task index past K, …
  Inconsistent,     ///< fields that contradict each other
  WrongIdentity,    ///< DDS Security: a robot's message from a participant not authenticated as it
};
inline constexpr std::size_t kRejectReasons = 9;
[[nodiscard]] const char* reject_reason_name(RejectReason reason);

struct Rejection {
  RejectReason reason = RejectReason::Malformed;
  std::string detail;   ///< names the message, robot, field and value
  std::string sender;   ///< Envelope::sender, for the log
};

/// Rejections so far, by reason.
struct RejectionCounts {
  std::array<std::uint64_t, kRejectReasons> by_reason{};
  [[nodiscard]] std::uint64_t total() const;
  void add(RejectReason reason) { ++by_reason[static_cast<std::size_t>(reason)]; }
};

/// What the receiver knows: its fleet, the scenario's robots and tasks, and the run in progress.
struct Expectations {
  std::string fleet;
  std::vector<std::string> robot_ids;  ///< the scenario's, in order
  std::vector<std::string> task_names; ///< the scenario's, in order (K = size)
  std::string run_id;                  ///< empty: loop messages of any run are accepted
};

/// nullopt when `message` may be used; otherwise why not.
[[nodiscard]] std::optional<Rejection> check(const Received& message, const Expectations& expect);

}  // namespace twtlkit::fleet
