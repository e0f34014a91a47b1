// A fault-injection peer for tests (issue 11): joins a running fleet on loopback as an outsider and
// publishes, in `--rounds` rounds, one message of each kind a coordinator must drop — bad contents
// (NaN, a bound outside [0, 1], the wrong number of tasks, a robot the scenario lacks, another run,
// self-contradicting fields), loop messages from a sender that holds no claim, a claim for an
// unknown robot — and an assignment with a NaN for the robots. Prints what it sent per kind; exit
// 0 when every round went out, 1 when the fleet never ran, 2 on bad usage. Bounded: --timeout.
//
// With --security DIR --as MEMBER (coordinator or a robot id) it joins a secured fleet with that
// participant's credentials and only publishes, in each round, an assignment with a NaN to every
// robot (which a robot that receives it rejects and logs): the test of "a robot's credentials
// cannot publish assignments". --governance FILE replaces the governance document (an attacker's
// own, permissive one, so that its local Fast DDS lets it create the writer: what remains is the
// remote side's check of its permissions). Prints how many assignment readers matched. Exit 3 when
// the local DDS Security plugin refused the assignment writer.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <optional>
#include <string>
#include <thread>

#include "twtlkit/fleet/dds/bus.hpp"

using namespace std::chrono_literals;
using namespace twtlkit::fleet;
using Clock = std::chrono::steady_clock;

int main(int argc, char** argv) {
  std::string fleet;
  std::uint32_t domain = 0;
  int rounds = 20;
  double timeout = 60;
  std::string security, as, governance;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i], value = argv[i + 1];
    if (flag == "--fleet")
      fleet = value;
    else if (flag == "--domain")
      domain = static_cast<std::uint32_t>(std::stoul(value));
    else if (flag == "--rounds")
      rounds = std::stoi(value);
    else if (flag == "--timeout")
      timeout = std::stod(value);
    else if (flag == "--security")
      security = value;
    else if (flag == "--as")
      as = value;
    else if (flag == "--governance")
      governance = value;
    else {
      std::fprintf(stderr, "fault_injector: unknown flag %s\n", flag.c_str());
      return 2;
    }
  }
  if (fleet.empty()) {
    std::fprintf(stderr,
                 "usage: fault_injector --fleet NAME --domain D [--rounds N] [--timeout S] "
                 "[--security DIR --as coordinator|ROBOT [--governance FILE]]\n");
    return 2;
  }
  // small.yaml's robots and tasks (what the coordinator under test runs).
  const std::vector<std::string> robots{"d1", "g1", "g2"}, tasks{"shuttle", "visitB"};
  dds::ParticipantOptions po;
  po.domain = domain;
  po.name = "fault injector";
  if (!security.empty()) {
    po.security = dds::ParticipantOptions::Security{
        dds::security_files(security, {as == "coordinator", as == "coordinator" ? "" : as}), fleet};
    if (!governance.empty()) po.security->files.governance = governance;
  }
  std::optional<dds::Participant> participant_storage;
  try {
    participant_storage.emplace(po);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fault_injector: %s\n", e.what());
    return 2;
  }
  dds::Participant& participant = *participant_storage;
  std::vector<dds::Topic> publish{dds::Topic::RobotStats, dds::Topic::EpisodeOutcome,
                                  dds::Topic::RobotPresence, dds::Topic::Assignment};
  // What it listens to, to learn the run: the coordinator's status and run parameters — or, with
  // the coordinator's credentials (which may not read those), the robots' stats.
  std::vector<dds::Topic> subscribe{dds::Topic::CoordinatorStatus, dds::Topic::RunParameters};
  if (!security.empty()) publish = {dds::Topic::Assignment};
  if (as == "coordinator") subscribe = {dds::Topic::RobotStats};
  std::optional<dds::Endpoints> endpoints;
  try {
    endpoints.emplace(participant, dds::EndpointOptions{publish,
                                                        subscribe,
                                                        {fleet, robots, tasks, {}},
                                                        {},
                                                        {},
                                                        {}});
  } catch (const dds::DdsError& e) {
    std::printf("fault_injector: refused locally: %s\n", e.what());
    return 3;
  }
  dds::Endpoints& bus = *endpoints;
  const auto deadline =
      Clock::now() + std::chrono::milliseconds(static_cast<long long>(timeout * 1000));
  // Wait for the run: its id (transient-local run parameters) and the coordinator running.
  std::string run_id;
  bool running = false;
  while (Clock::now() < deadline && !(running && !run_id.empty())) {
    std::optional<dds::Inbound> in = bus.receive(Clock::now() + 50ms);
    if (!in) continue;
    if (auto* r = std::get_if<Received>(&*in)) {
      if (std::holds_alternative<RunParameters>(r->message)) run_id = r->envelope.run_id;
      if (std::holds_alternative<StatsMessage>(r->message)) {
        run_id = r->envelope.run_id;  // robots send stats only while a run goes on
        running = true;
      }
      if (auto* s = std::get_if<CoordinatorStatus>(&r->message))
        running = s->phase == RunPhase::Running;
    }
  }
  if (run_id.empty() || !running) {
    std::fprintf(stderr, "fault_injector: the fleet %s never ran\n", fleet.c_str());
    return 1;
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (!security.empty()) {
    // Robots' assignment readers: matched within a few seconds when the remote side lets this
    // participant write assignments, never otherwise (the wait is bounded).
    const auto match_deadline = std::min(deadline, Clock::now() + 8s);
    while (Clock::now() < match_deadline && bus.matched(dds::Topic::Assignment) < robots.size())
      std::this_thread::sleep_for(20ms);
    const std::size_t matched = bus.matched(dds::Topic::Assignment);
    for (int r = 0; r < rounds && Clock::now() < deadline; ++r) {
      for (std::uint32_t i = 0; i < robots.size(); ++i)
        bus.publish(run_id, AssignmentMessage{1, robots[i], i, Assignment{{nan, 0.5, 0.5}}, BoundKind::Adaptive, false});
      std::this_thread::sleep_for(5ms);
    }
    bus.flush(2000ms);
    std::printf("fault_injector: as %s: %zu assignment readers matched; sent %d rounds of %zu NaN assignments\n",
                as.c_str(), matched, rounds, robots.size());
    return 0;
  }
  // Readers of the coordinator (and robots) matched, so reliable delivery covers every sample.
  while (Clock::now() < deadline &&
         (bus.matched(dds::Topic::RobotStats) == 0 ||
          bus.matched(dds::Topic::EpisodeOutcome) == 0 || bus.matched(dds::Topic::Assignment) == 0))
    std::this_thread::sleep_for(20ms);

  auto good_stats = [&](std::uint32_t index) {
    StatsMessage m;
    m.episode = 1;
    m.robot_id = robots.at(index);
    m.stats.robot = RobotId(index);
    m.stats.state = twtlkit::mdp::MdpState(0);
    m.stats.tasks = {TaskStats{0.5, 0.6, 0.0, 0.6, 1, 1, false, "q0"},
                     TaskStats{0.5, 0.6, 0.0, 0.6, 1, 1, false, "q0"}};
    return m;
  };
  int sent = 0;
  for (int r = 0; r < rounds && Clock::now() < deadline; ++r) {
    StatsMessage m = good_stats(0);
    m.stats.tasks[0].value = nan;  // not finite
    bus.publish(run_id, m);
    m = good_stats(1);
    m.stats.tasks[1].static_bound = m.stats.tasks[1].adaptive_bound = 1.5;  // out of range
    bus.publish(run_id, m);
    m = good_stats(2);
    m.stats.tasks.push_back(m.stats.tasks[0]);  // wrong number of tasks
    bus.publish(run_id, m);
    m = good_stats(0);
    m.robot_id = "r9";  // a robot the scenario lacks
    m.stats.robot = RobotId(9);
    bus.publish(run_id, m);
    bus.publish("another-run", good_stats(1));  // wrong run
    m = good_stats(2);
    m.stats.tasks[0].n_success = 5;  // 5 successes in 1 episode: inconsistent
    bus.publish(run_id, m);
    bus.publish(run_id, good_stats(0));  // well-formed, but this sender holds no claim: foreign
    OutcomeMessage o{1, robots[1],
                     EpisodeOutcome{RobotId(1), Role::on_task(TaskId(7)), false, 1.0,
                                    twtlkit::mdp::MdpState(0), twtlkit::mdp::MdpState(0)}};
    bus.publish(run_id, o);  // task 7 of 2: out of range
    AssignmentMessage a{1, robots[0], 0, Assignment{{nan, 0.5, 0.5}}, BoundKind::Adaptive, false};
    bus.publish(run_id, a);  // to the robots: not finite
    sent += 9;
    std::this_thread::sleep_for(5ms);
  }
  bus.publish(
      {}, RobotPresence{PresenceKind::Announce, "r9", 9, "sha"});  // a claim for an unknown robot
  bus.flush(2000ms);
  std::printf(
      "fault_injector: sent %d rounds (%d loop messages): per round 1 not finite, 1 out of range, "
      "1 wrong "
      "number of tasks, 1 unknown robot, 1 wrong run, 1 inconsistent, 1 foreign, 1 outcome out of "
      "range, "
      "1 assignment not finite; 1 unknown claim\n",
      rounds, sent);
  return 0;
}
