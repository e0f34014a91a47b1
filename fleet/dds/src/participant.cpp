// A DDS participant, loopback-only by default (bus.hpp), and the fleet's topics and their QoS.
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include <cctype>
#include <ctime>
#include <filesystem>

#include "participant_impl.hpp"

namespace twtlkit::fleet::dds {

namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;

// ---------------------------------------------------------------- topics

const char* topic_suffix(Topic topic) {
  switch (topic) {
    case Topic::RobotPresence: return "robot_presence";
    case Topic::CoordinatorStatus: return "coordinator_status";
    case Topic::RunParameters: return "run_parameters";
    case Topic::RobotStats: return "robot_stats";
    case Topic::Assignment: return "assignment";
    case Topic::EpisodeOutcome: return "episode_outcome";
  }
  return "?";
}

std::string topic_name(std::string_view fleet, Topic topic) {
  // ROS 2: topic /twtlkit/<fleet>/x is the DDS topic rt/twtlkit/<fleet>/x.
  return "rt/twtlkit/" + std::string(fleet) + "/" + topic_suffix(topic);
}

const char* type_name(Topic topic) {
  switch (topic) {
    case Topic::RobotPresence: return "twtlkit_msgs::msg::dds_::RobotPresence_";
    case Topic::CoordinatorStatus: return "twtlkit_msgs::msg::dds_::CoordinatorStatus_";
    case Topic::RunParameters: return "twtlkit_msgs::msg::dds_::RunParameters_";
    case Topic::RobotStats: return "twtlkit_msgs::msg::dds_::RobotStats_";
    case Topic::Assignment: return "twtlkit_msgs::msg::dds_::Assignment_";
    case Topic::EpisodeOutcome: return "twtlkit_msgs::msg::dds_::EpisodeOutcome_";
  }
  return "?";
}

Topic topic_of(const Message& message) {
  static constexpr Topic by_index[] = {Topic::RobotPresence, Topic::CoordinatorStatus,
                                       Topic::RunParameters, Topic::RobotStats,
                                       Topic::Assignment,    Topic::EpisodeOutcome};
  static_assert(std::variant_size_v<Message> == std::size(by_index));
  return by_index[message.index()];
}

TopicQos topic_qos(Topic topic) {
  switch (topic) {
    case Topic::CoordinatorStatus:
      return {true, true, 1,
              "transient-local, keep-last 1: a state, not a stream; a robot that starts late (or "
              "refused) still sees the current one"};
    case Topic::RunParameters:
      return {true, true, 1,
              "transient-local, keep-last 1: a robot that joins after the run was announced must "
              "still learn it"};
    case Topic::RobotPresence:
    case Topic::RobotStats:
    case Topic::Assignment:
    case Topic::EpisodeOutcome:
      break;
  }
  return {true, false, 10, "ROS 2 default (reliable, volatile, keep-last 10)"};
}

std::string fleet_name_problem(std::string_view fleet) {
  if (fleet.empty()) return "the fleet name is empty";
  if (std::isdigit(static_cast<unsigned char>(fleet.front())))
    return "the fleet name '" + std::string(fleet) + "' starts with a digit";
  for (char c : fleet)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_')
      return "the fleet name '" + std::string(fleet) +
             "' may hold only letters, digits and '_' (it is a ROS 2 name token)";
  return {};
}

fdds::Topic* Participant::Impl::topic(const std::string& name, fdds::TypeSupport type,
                                      const TopicQos& qos) {
  std::lock_guard lock(mutex);
  if (auto it = topics.find(name); it != topics.end()) return it->second;
  if (type.register_type(participant) != ReturnCode_t::RETCODE_OK &&
      participant->find_type(type.get_type_name()).empty())
    throw DdsError("cannot register DDS type " + type.get_type_name());
  fdds::TopicQos tq = fdds::TOPIC_QOS_DEFAULT;
  tq.reliability().kind = qos.reliable ? fdds::RELIABLE_RELIABILITY_QOS : fdds::BEST_EFFORT_RELIABILITY_QOS;
  tq.durability().kind = qos.transient_local ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS : fdds::VOLATILE_DURABILITY_QOS;
  tq.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  tq.history().depth = static_cast<std::int32_t>(qos.depth);
  fdds::Topic* t = participant->create_topic(name, type.get_type_name(), tq);
  if (!t) throw DdsError("cannot create DDS topic " + name);
  topics.emplace(name, t);
  return t;
}

// ---------------------------------------------------------------- the participant

namespace {

rtps::Locator_t udp_locator(const std::string& address, std::uint32_t port = 0) {
  rtps::Locator_t loc;
  loc.kind = LOCATOR_KIND_UDPv4;
  if (!rtps::IPLocator::setIPv4(loc, address) || !rtps::IPLocator::isIPv4(address))
    throw DdsError("'" + address + "' is not an IPv4 address");
  loc.port = port;  // 0: Fast DDS derives the ports from domain and participant id (RTPS 9.6.1.1)
  return loc;
}

fdds::DomainParticipantQos loopback_qos(const ParticipantOptions& o, std::string& description) {
  // Start from the built-in defaults, not the factory's (an XML file in the environment could have
  // changed those), and say everything the project's network rule needs explicitly.
  fdds::DomainParticipantQos qos;
  qos.name(o.name);
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->maxInitialPeersRange = o.max_participants_per_host;
  const bool loopback = o.peers.empty();
  if (loopback) udp->interfaceWhiteList = {"127.0.0.1"};
  qos.transport().use_builtin_transports = false;  // no shared memory, no UDPv4 on every interface
  qos.transport().user_transports.push_back(udp);

  auto& builtin = qos.wire_protocol().builtin;
  builtin.initialPeersList.push_back(udp_locator("127.0.0.1"));
  for (const std::string& peer : o.peers) builtin.initialPeersList.push_back(udp_locator(peer));
  if (loopback) {
    builtin.metatrafficUnicastLocatorList.push_back(udp_locator("127.0.0.1"));
    qos.wire_protocol().default_unicast_locator_list.push_back(udp_locator("127.0.0.1"));
  }
  // No multicast at all: no multicast locators, and SPDP's built-in multicast avoided.
  builtin.metatrafficMulticastLocatorList.clear();
  builtin.avoid_builtin_multicast = true;
  qos.wire_protocol().default_multicast_locator_list.clear();

  // Discovery within a fraction of a second on one machine: several quick initial announcements
  // (SPDP is best effort), then the regular period.
  auto& discovery = builtin.discovery_config;
  discovery.discoveryProtocol = eprosima::fastrtps::rtps::DiscoveryProtocol_t::SIMPLE;
  discovery.initial_announcements.count = o.initial_announcements;
  discovery.initial_announcements.period =
      eprosima::fastrtps::Duration_t(static_cast<double>(o.initial_period.count()) / 1000.0);
  discovery.leaseDuration_announcementperiod =
      eprosima::fastrtps::Duration_t(static_cast<double>(o.announcement_period.count()) / 1000.0);
  discovery.leaseDuration =
      eprosima::fastrtps::Duration_t(static_cast<double>(o.lease_duration.count()) / 1000.0);

  description = loopback ? "loopback only (UDPv4 on 127.0.0.1, unicast discovery, no multicast)"
                         : "UDPv4 on all interfaces, unicast discovery with 127.0.0.1";
  for (const std::string& peer : o.peers) description += ", " + peer;
  return qos;
}

/// The builtin security plugins on `qos`, with `files` (Fast DDS wants file:// URIs).
void add_security(fdds::DomainParticipantQos& qos, const SecurityFiles& files) {
  auto uri = [](const std::string& path) { return "file://" + std::filesystem::absolute(path).string(); };
  auto& p = qos.properties().properties();
  const std::string auth = "dds.sec.auth.builtin.PKI-DH.", access = "dds.sec.access.builtin.Access-Permissions.";
  p.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
  p.emplace_back(auth + "identity_ca", uri(files.identity_ca));
  p.emplace_back(auth + "identity_certificate", uri(files.certificate));
  p.emplace_back(auth + "private_key", uri(files.private_key));
  p.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
  p.emplace_back(access + "permissions_ca", uri(files.permissions_ca));
  p.emplace_back(access + "governance", uri(files.governance));
  p.emplace_back(access + "permissions", uri(files.permissions));
  p.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

}  // namespace

Participant::Participant(const ParticipantOptions& options) : impl_(std::make_unique<Impl>()) {
  if (options.domain > 232)
    throw DdsError("DDS domain " + std::to_string(options.domain) + " is outside 0…232");
  fdds::DomainParticipantFactory* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos;
  if (!options.profile_file.empty()) {
    if (factory->load_XML_profiles_file(options.profile_file) != ReturnCode_t::RETCODE_OK)
      throw DdsError(options.profile_file + ": not a loadable Fast DDS XML profiles file");
    if (factory->get_participant_qos_from_profile("twtlkit_participant", qos) != ReturnCode_t::RETCODE_OK)
      throw DdsError(options.profile_file + ": no participant profile 'twtlkit_participant'");
    impl_->description = "Fast DDS profile twtlkit_participant of " + options.profile_file;
  } else {
    qos = loopback_qos(options, impl_->description);
  }
  impl_->description += ", domain " + std::to_string(options.domain);
  if (options.security) {
    // Checked here, file by file: Fast DDS reports a bad file only as "cannot create participant".
    const std::string problem =
        security_problem(options.security->files, options.security->fleet, options.domain, std::time(nullptr));
    if (!problem.empty()) throw SecurityError(problem);
    add_security(qos, options.security->files);
    impl_->description += ", DDS Security (PKI-DH, Access-Permissions, AES-GCM-GMAC; " +
                          options.security->files.certificate + ")";
  }
  impl_->participant = factory->create_participant(options.domain, qos);
  if (!impl_->participant)
    throw DdsError("cannot create a DDS participant on domain " + std::to_string(options.domain) +
                   (options.security ? " with DDS Security (the security plugins refused the files)" : ""));
  impl_->publisher = impl_->participant->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  impl_->subscriber = impl_->participant->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (!impl_->publisher || !impl_->subscriber) {
    factory->delete_participant(impl_->participant);
    throw DdsError("cannot create a DDS publisher/subscriber");
  }
}

Participant::~Participant() {
  if (!impl_ || !impl_->participant) return;
  impl_->participant->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(impl_->participant);
}

const std::string& Participant::description() const { return impl_->description; }

}  // namespace twtlkit::fleet::dds
