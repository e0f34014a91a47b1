#pragma once
// The fleet protocol (twtlkit/fleet/protocol.hpp) on DDS — Fast DDS 2.9, ROS 2's default
// middleware — behind a small header: nothing of Fast DDS is visible here (its headers stay in
// fleet/dds/src/*.cpp), so the rest of the project builds without them.
//
// Wire format (ROS 2 compatible, so a ROS 2 node on any RMW can listen and, for the robot side,
// speak without a bridge): the types of fleet/msg/twtlkit_msgs.idl (twtlkit_msgs::msg::dds_::X_,
// @final, plain CDR), topics `rt/twtlkit/<fleet>/<topic>` (ROS 2 topic /twtlkit/<fleet>/<topic>), QoS
// as `topic_qos` says.
//
// Network (hard rule of this project): by DEFAULT a Participant talks to 127.0.0.1 only — UDPv4 with
// the interface whitelist {127.0.0.1}, no built-in transports, unicast discovery with 127.0.0.1 as
// the only initial peer, 127.0.0.1 as the only metatraffic and user-data locator, no multicast — and
// its discovery announcements are tuned so that processes on one machine find each other in well
// under a second. Leaving the machine is an explicit choice: `peers` (unicast discovery with the
// given hosts, UDPv4 on every interface, still no multicast) or `profile_file` (a Fast DDS XML
// profiles file, participant profile `twtlkit_participant`, e.g. for a discovery server).
//
// Threading: DDS delivers on its own threads; an Endpoints object decodes and checks every sample
// there and queues it; `receive` pops in arrival order. `publish` may be called from any thread.

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "twtlkit/fleet/check.hpp"
#include "twtlkit/fleet/dds/security.hpp"
#include "twtlkit/fleet/protocol.hpp"

namespace twtlkit::fleet::dds {

enum class Topic : std::uint8_t {
  RobotPresence,
  CoordinatorStatus,
  RunParameters,
  RobotStats,
  Assignment,
  EpisodeOutcome,
};
inline constexpr Topic kTopics[] = {Topic::RobotPresence, Topic::CoordinatorStatus,
                                    Topic::RunParameters, Topic::RobotStats,
                                    Topic::Assignment,    Topic::EpisodeOutcome};
/// The robot side's topics (the coordinator's are the reverse): what run_robot's endpoints write
/// and read, and what a robot's DDS Security permissions allow (security.hpp).
inline constexpr Topic kRobotPublishes[] = {Topic::RobotPresence, Topic::RobotStats,
                                            Topic::EpisodeOutcome};
inline constexpr Topic kRobotSubscribes[] = {Topic::CoordinatorStatus, Topic::RunParameters,
                                             Topic::Assignment};

/// "robot_presence", "coordinator_status", "run_parameters", "robot_stats", "assignment",
/// "episode_outcome".
[[nodiscard]] const char* topic_suffix(Topic topic);
/// The DDS topic: "rt/twtlkit/<fleet>/<suffix>".
[[nodiscard]] std::string topic_name(std::string_view fleet, Topic topic);
/// The DDS type: "twtlkit_msgs::msg::dds_::RobotStats_" etc.
[[nodiscard]] const char* type_name(Topic topic);
/// The topic a message travels on.
[[nodiscard]] Topic topic_of(const Message& message);

/// QoS of a topic: ROS 2's default profile (reliable, volatile, keep-last 10) unless `why` says
/// otherwise. Writers and readers of a topic use the same.
struct TopicQos {
  bool reliable = true;
  bool transient_local = false;
  std::uint32_t depth = 10;
  const char* why = "";
};
[[nodiscard]] TopicQos topic_qos(Topic topic);

/// A fleet name is one ROS 2 name token (letters, digits, '_', not starting with a digit), so
/// that the topic names are valid ROS 2 names. Empty string: valid; otherwise why not.
[[nodiscard]] std::string fleet_name_problem(std::string_view fleet);

struct ParticipantOptions {
  std::uint32_t domain = 0;    ///< DDS domain id (0…232)
  std::string name = "twtlkit";
  /// Opt-in, multi-machine: unicast discovery peers (IPv4 addresses or host names) in addition to
  /// 127.0.0.1; UDPv4 is then not restricted to loopback (multicast stays off).
  std::vector<std::string> peers;
  /// Opt-in: a Fast DDS XML profiles file whose participant profile `twtlkit_participant` replaces
  /// the built-in loopback profile entirely (the domain id still comes from `domain`).
  std::string profile_file;
  /// Highest number of participants on one host per domain that discovery probes (ports of
  /// participant ids 0…max−1 at each peer).
  std::uint32_t max_participants_per_host = 32;
  /// Initial discovery announcements (count, period), then one every `announcement_period`.
  std::uint32_t initial_announcements = 10;
  std::chrono::milliseconds initial_period{40};
  std::chrono::milliseconds announcement_period{1000};
  std::chrono::milliseconds lease_duration{10000};
  /// Opt-in: DDS Security with the builtin plugins (PKI-DH, Access-Permissions, AES-GCM-GMAC) and
  /// these files of the fleet `fleet` (security.hpp); checked before the participant is created.
  struct Security {
    SecurityFiles files;
    std::string fleet;
  };
  std::optional<Security> security;
};

/// Raised when a DDS entity cannot be created (bad profile file, no free port, …).
class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One DDS domain participant (one per process is usual; several Endpoints share it).
class Participant {
 public:
  explicit Participant(const ParticipantOptions& options);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  /// A description of the transport set-up, for logs ("loopback-only UDPv4 127.0.0.1, domain 7").
  [[nodiscard]] const std::string& description() const;

  struct Impl;
  [[nodiscard]] Impl& impl() { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

/// What `receive` yields: a checked message, or why one was dropped.
using Inbound = std::variant<Received, Rejection>;

struct EndpointOptions {
  std::vector<Topic> publish;    ///< a DataWriter per topic
  std::vector<Topic> subscribe;  ///< a DataReader per topic
  Expectations expect;           ///< the fleet (also the topic namespace), robots, tasks, run
  /// This endpoint set's incarnation name (Envelope::sender); empty: generated, unique per
  /// process start (host, pid, a random number, a counter).
  std::string sender;
  /// Non-empty: the assignment reader passes on only this robot's assignments (dropped on arrival,
  /// before decoding checks and queueing; not counted as rejections).
  std::string only_robot;
  /// DDS Security (issue 11): non-empty, one per robot of expect.robot_ids, the subject hash of the
  /// robot's certificate (security.hpp); a robot's announcement, stats or outcome is then rejected
  /// (WrongIdentity) unless the writing participant is authenticated as that robot.
  std::vector<SubjectHash> robot_identities;
};

/// One endpoint set: writers and readers of some fleet topics on a Participant.
class Endpoints {
 public:
  /// Throws DdsError when a topic, writer or reader cannot be created, std::invalid_argument on a
  /// bad fleet name.
  Endpoints(Participant& participant, EndpointOptions options);
  ~Endpoints();
  Endpoints(const Endpoints&) = delete;
  Endpoints& operator=(const Endpoints&) = delete;

  [[nodiscard]] const std::string& sender() const;

  /// Writes `message` on its topic with the envelope (fleet, `run_id`, sender, next sequence
  /// number). Returns the sequence number used. Throws std::logic_error when this endpoint set
  /// has no writer for the topic, DdsError when DDS refuses the write.
  std::uint64_t publish(const std::string& run_id, const Message& message);

  /// The next checked message or rejection, waiting until `deadline`; nullopt on timeout.
  [[nodiscard]] std::optional<Inbound> receive(std::chrono::steady_clock::time_point deadline);

  /// The run whose loop messages are accepted from now on (empty: any).
  void expect_run(const std::string& run_id);

  /// Remote endpoints currently matched with this set's writer or reader of `topic`.
  [[nodiscard]] std::size_t matched(Topic topic) const;

  [[nodiscard]] RejectionCounts rejected() const;

  /// Waits (at most `timeout`) until every matched reader acknowledged what was written — before
  /// an endpoint set is destroyed, so its last messages (a LEAVE, a FINISHED status) go out.
  void flush(std::chrono::milliseconds timeout);

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace twtlkit::fleet::dds
