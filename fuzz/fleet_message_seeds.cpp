// Writes the seed corpus of fleet_message_fuzzer (fuzz/corpus/fleet_message/): one message of each
// topic that passes fleet::check under the harness's expectations, encoded and serialized by the
// endpoints' own codec and type support, prefixed with the topic byte. Built with the tests, not run
// by ctest: `build/fuzz/fleet_message_seeds fuzz/corpus/fleet_message` regenerates the files (the
// fuzz_replay_fleet_message test then checks every property on them).

#include <cstdio>
#include <fstream>
#include <string>

#include "codec.hpp"
#include "wire_types.hpp"

using namespace twtlkit;
using namespace twtlkit::fleet;
using eprosima::fastrtps::rtps::SerializedPayload_t;

namespace {

template <dds::Topic T>
void write_seed(const std::string& dir, const std::string& name, typename dds::Wire<T>::Type& sample) {
  typename dds::Wire<T>::Support support;
  SerializedPayload_t payload(support.getSerializedSizeProvider(&sample)());
  if (!support.serialize(&sample, &payload)) throw std::runtime_error("cannot serialize " + name);
  std::ofstream out(dir + "/" + name, std::ios::binary);
  const char topic = static_cast<char>(T);
  out.write(&topic, 1);
  out.write(reinterpret_cast<const char*>(payload.data), payload.length);
  if (!out) throw std::runtime_error("cannot write " + dir + "/" + name);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: fleet_message_seeds DIR\n");
    return 2;
  }
  const std::string dir = argv[1];
  const Envelope loop{.fleet = "lab", .run_id = "run-1", .sender = "host/1/ab/0", .sequence = 7};
  const Envelope start{.fleet = "lab", .run_id = "", .sender = "host/2/cd/0", .sequence = 1};
  try {
    {
      dds::Wire<dds::Topic::RobotPresence>::Type w;
      dds::codec::encode(start, RobotPresence{PresenceKind::Announce, "r1", 0, "0123abcd"}, w);
      write_seed<dds::Topic::RobotPresence>(dir, "presence-announce", w);
    }
    {
      CoordinatorStatus m{.phase = RunPhase::Running, .episode = 3,
                          .accepted = {{"r1", "host/1/ab/0"}, {"r2", "host/3/ef/0"}},
                          .refused = {{"r9", "host/4/00/0", RefusalReason::UnknownRobot, "no robot r9"}},
                          .message = "running"};
      dds::Wire<dds::Topic::CoordinatorStatus>::Type w;
      dds::codec::encode(start, m, w);
      write_seed<dds::Topic::CoordinatorStatus>(dir, "status-running", w);
    }
    {
      RunParameters m;
      m.scenario_name = "tiny";
      m.scenario_sha256 = "0123abcd";
      m.episodes = 10;
      m.task_names = {"phi1", "phi2"};
      m.thresholds = {0.9, 0.5};
      m.robot_ids = {"r1", "r2"};
      dds::Wire<dds::Topic::RunParameters>::Type w;
      dds::codec::encode(loop, m, w);
      write_seed<dds::Topic::RunParameters>(dir, "run-parameters", w);
    }
    {
      StatsMessage m{.episode = 2, .robot_id = "r2", .stats = {}};
      m.stats.robot = RobotId(1);
      m.stats.state = mdp::MdpState(4);
      m.stats.tasks = {TaskStats{0.5, 0.25, 0.75, 0.75, 12, 9, true, "s4"},
                       TaskStats{0.125, 0.5, 0.0, 0.5, 0, 0, false, ""}};
      m.stats.unassigned_value = -1.5;
      dds::Wire<dds::Topic::RobotStats>::Type w;
      dds::codec::encode(loop, m, w);
      write_seed<dds::Topic::RobotStats>(dir, "stats", w);
    }
    {
      AssignmentMessage m{.episode = 2, .robot_id = "r1", .robot_index = 0,
                          .assignment = {{0.5, 0.25, 0.25}}, .bounds_used = BoundKind::Static,
                          .fell_back = true};
      dds::Wire<dds::Topic::Assignment>::Type w;
      dds::codec::encode(loop, m, w);
      write_seed<dds::Topic::Assignment>(dir, "assignment", w);
    }
    for (const bool virtual_task : {false, true}) {
      OutcomeMessage m{.episode = 2, .robot_id = "r1", .outcome = {}};
      m.outcome.robot = RobotId(0);
      m.outcome.role = virtual_task ? Role::virtual_task() : Role::on_task(TaskId(1));
      m.outcome.satisfied = !virtual_task;
      m.outcome.reward = 3.25;
      m.outcome.start_state = mdp::MdpState(4);
      m.outcome.end_state = mdp::MdpState(9);
      dds::Wire<dds::Topic::EpisodeOutcome>::Type w;
      dds::codec::encode(loop, m, 2, w);
      write_seed<dds::Topic::EpisodeOutcome>(dir, virtual_task ? "outcome-virtual" : "outcome-task", w);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fleet_message_seeds: %s\n", e.what());
    return 1;
  }
  return 0;
}
