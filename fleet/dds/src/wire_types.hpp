#pragma once
// The generated wire type of each topic and the type support the endpoints register for it.
// Internal to fleet/dds (and fuzz/fleet_message_fuzzer.cpp, which feeds the same type support
// arbitrary bytes).
//
// Why a wrapper around fastddsgen's type support: its deserialize() catches only
// fastcdr's NotEnoughMemoryException, but fastcdr also throws BadParamException on bytes no
// sender of ours writes (a boolean byte other than 0 or 1, an unknown encapsulation kind). Fast DDS
// calls deserialize() inside DataReader::take_next_sample, on its own thread: an exception there
// ends the process — any participant of the domain could stop a robot or the coordinator with one
// malformed sample. GuardedSupport turns every fastcdr exception into `false`, the failure result
// TopicDataType::deserialize documents (found by fuzz/fleet_message_fuzzer.cpp).

#include <fastcdr/exceptions/Exception.h>

#include "twtlkit/fleet/dds/bus.hpp"
#include "twtlkit_msgs.h"
#include "twtlkit_msgsPubSubTypes.h"

namespace twtlkit::fleet::dds {

namespace wire = twtlkit_msgs::msg::dds_;

template <typename Support>
class GuardedSupport final : public Support {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    try {
      return Support::deserialize(payload, data);
    } catch (const eprosima::fastcdr::exception::Exception&) {
      return false;
    }
  }
};

/// Generated type (and the type support the endpoints register) of each topic.
template <Topic T> struct Wire;
template <> struct Wire<Topic::RobotPresence> { using Type = wire::RobotPresence_; using Support = GuardedSupport<wire::RobotPresence_PubSubType>; };
template <> struct Wire<Topic::CoordinatorStatus> { using Type = wire::CoordinatorStatus_; using Support = GuardedSupport<wire::CoordinatorStatus_PubSubType>; };
template <> struct Wire<Topic::RunParameters> { using Type = wire::RunParameters_; using Support = GuardedSupport<wire::RunParameters_PubSubType>; };
template <> struct Wire<Topic::RobotStats> { using Type = wire::RobotStats_; using Support = GuardedSupport<wire::RobotStats_PubSubType>; };
template <> struct Wire<Topic::Assignment> { using Type = wire::Assignment_; using Support = GuardedSupport<wire::Assignment_PubSubType>; };
template <> struct Wire<Topic::EpisodeOutcome> { using Type = wire::EpisodeOutcome_; using Support = GuardedSupport<wire::EpisodeOutcome_PubSubType>; };

/// Calls f.template operator()<T>() for the runtime topic `topic`.
template <typename F>
decltype(auto) with_topic(Topic topic, F&& f) {
  switch (topic) {
    case Topic::RobotPresence: return f.template operator()<Topic::RobotPresence>();
    case Topic::CoordinatorStatus: return f.template operator()<Topic::CoordinatorStatus>();
    case Topic::RunParameters: return f.template operator()<Topic::RunParameters>();
    case Topic::RobotStats: return f.template operator()<Topic::RobotStats>();
    case Topic::Assignment: return f.template operator()<Topic::Assignment>();
    case Topic::EpisodeOutcome: break;
  }
  return f.template operator()<Topic::EpisodeOutcome>();
}

}  // namespace twtlkit::fleet::dds
