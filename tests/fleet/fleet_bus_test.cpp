// The fleet protocol on Fast DDS, two participants in one process on loopback: discovery is quick,
// every message type survives the wire unchanged, bad contents are rejected on arrival (counted,
// reported) and the transient-local topics reach a late joiner. Each test has its own domain id.
#include <gtest/gtest.h>

#include <chrono>
#include <limits>

#include "twtlkit/fleet/dds/bus.hpp"

namespace twtlkit::fleet::dds {
namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

Expectations expect(std::string run = {}) {
  return Expectations{"bus_test", {"r1", "r2"}, {"phi1", "phi2"}, std::move(run)};
}

ParticipantOptions on_domain(std::uint32_t domain) {
  ParticipantOptions o;
  o.domain = domain;
  return o;
}

/// Waits (bounded) until `e` has matched `n` remote endpoints on `t`.
bool wait_matched(const Endpoints& e, Topic t, std::size_t n, std::chrono::milliseconds limit = 5s) {
  const auto deadline = Clock::now() + limit;
  while (e.matched(t) < n) {
    if (Clock::now() > deadline) return false;
    std::this_thread::sleep_for(5ms);
  }
  return true;
}

template <typename T>
T receive_as(Endpoints& e, Envelope* envelope = nullptr) {
  std::optional<Inbound> in = e.receive(Clock::now() + 5s);
  if (!in) throw std::runtime_error("nothing received within 5 s");
  if (auto* r = std::get_if<Rejection>(&*in)) throw std::runtime_error("rejected: " + r->detail);
  Received& got = std::get<Received>(*in);
  if (envelope) *envelope = got.envelope;
  return std::get<T>(got.message);
}

TEST(FleetBus, NamesAndQos) {
  EXPECT_EQ(topic_name("alpha", Topic::RobotStats), "rt/twtlkit/alpha/robot_stats");
  EXPECT_STREQ(type_name(Topic::Assignment), "twtlkit_msgs::msg::dds_::Assignment_");
  EXPECT_TRUE(topic_qos(Topic::RunParameters).transient_local);
  EXPECT_FALSE(topic_qos(Topic::RobotStats).transient_local);
  EXPECT_EQ(topic_qos(Topic::EpisodeOutcome).depth, 10u);
  EXPECT_TRUE(fleet_name_problem("fleet_2").empty());
  EXPECT_FALSE(fleet_name_problem("2fleet").empty());
  EXPECT_FALSE(fleet_name_problem("a/b").empty());
  EXPECT_FALSE(fleet_name_problem("").empty());
  EXPECT_EQ(topic_of(Message{OutcomeMessage{}}), Topic::EpisodeOutcome);
}

TEST(FleetBus, LoopMessagesRoundTripAndBadOnesAreRejected) {
  Participant robot_side(on_domain(211)), coordinator_side(on_domain(211));
  EXPECT_NE(robot_side.description().find("loopback only"), std::string::npos);
  const auto t0 = Clock::now();
  Endpoints robot(robot_side, {{Topic::RobotStats, Topic::EpisodeOutcome}, {Topic::Assignment},
                               expect("run-1"), "robot-r2", "r2", {}});
  Endpoints coordinator(coordinator_side,
                        {{Topic::Assignment}, {Topic::RobotStats, Topic::EpisodeOutcome}, expect("run-1"), {}, {}, {}});
  ASSERT_TRUE(wait_matched(robot, Topic::RobotStats, 1));
  ASSERT_TRUE(wait_matched(robot, Topic::EpisodeOutcome, 1));
  ASSERT_TRUE(wait_matched(coordinator, Topic::Assignment, 1));
  const double discovery = std::chrono::duration<double>(Clock::now() - t0).count();
  EXPECT_LT(discovery, 2.0) << "discovery on loopback should take well under a second (allowing for load)";
  RecordProperty("discovery_seconds", std::to_string(discovery));

  StatsMessage stats;
  stats.episode = 3;
  stats.robot_id = "r2";
  stats.stats.robot = RobotId(1);
  stats.stats.state = mdp::MdpState(17);
  stats.stats.unassigned_value = -1.25;
  stats.stats.tasks = {fleet::TaskStats{0.5, 0.25, 0.0, 0.25, 7, 3, false, "(q0,s17)"},
                       fleet::TaskStats{0.125, 0.1, 0.3, 0.3, 31, 12, true, ""}};
  EXPECT_EQ(robot.publish("run-1", stats), 1u);
  Envelope env;
  const StatsMessage got = receive_as<StatsMessage>(coordinator, &env);
  EXPECT_EQ(env.fleet, "bus_test");
  EXPECT_EQ(env.run_id, "run-1");
  EXPECT_EQ(env.sender, "robot-r2");
  EXPECT_EQ(env.sequence, 1u);
  EXPECT_EQ(got.episode, 3u);
  EXPECT_EQ(got.robot_id, "r2");
  EXPECT_EQ(got.stats.robot, RobotId(1));
  EXPECT_EQ(got.stats.state, mdp::MdpState(17));
  EXPECT_EQ(got.stats.unassigned_value, -1.25);
  ASSERT_EQ(got.stats.tasks.size(), 2u);
  EXPECT_EQ(got.stats.tasks[0].static_initial, "(q0,s17)");
  EXPECT_EQ(got.stats.tasks[1].n, 31u);
  EXPECT_EQ(got.stats.tasks[1].n_success, 12u);
  EXPECT_TRUE(got.stats.tasks[1].from_data);
  EXPECT_EQ(got.stats.tasks[1].confidence_bound, 0.3);

  AssignmentMessage a;
  a.episode = 3;
  a.robot_id = "r2";
  a.robot_index = 1;
  a.assignment.distribution = {0.1, 0.2, 0.7};
  a.bounds_used = fleet::BoundKind::Static;
  a.fell_back = true;
  coordinator.publish("run-1", a);
  const AssignmentMessage ga = receive_as<AssignmentMessage>(robot);
  EXPECT_EQ(ga.assignment.distribution, a.assignment.distribution);
  EXPECT_EQ(ga.bounds_used, fleet::BoundKind::Static);
  EXPECT_TRUE(ga.fell_back);

  OutcomeMessage o;
  o.episode = 3;
  o.robot_id = "r2";
  o.outcome = fleet::EpisodeOutcome{RobotId(1), Role::virtual_task(), false, 4.5,
                                    mdp::MdpState(17), mdp::MdpState(9)};
  robot.publish("run-1", o);
  const OutcomeMessage go = receive_as<OutcomeMessage>(coordinator);
  EXPECT_EQ(go.outcome.role, Role::virtual_task()) << "K = 2 on the wire";
  EXPECT_EQ(go.outcome.reward, 4.5);
  EXPECT_EQ(go.outcome.end_state, mdp::MdpState(9));

  // Bad contents cross the wire and are rejected on arrival: NaN, wrong run, wrong task count.
  StatsMessage bad = stats;
  bad.stats.tasks[0].value = std::numeric_limits<double>::quiet_NaN();
  robot.publish("run-1", bad);
  robot.publish("run-0", stats);
  bad = stats;
  bad.stats.tasks.pop_back();
  robot.publish("run-1", bad);
  robot.publish("run-1", stats);  // and a good one still gets through after them
  std::vector<RejectReason> reasons;
  for (int i = 0; i < 4; ++i) {
    std::optional<Inbound> in = coordinator.receive(Clock::now() + 5s);
    ASSERT_TRUE(in);
    if (auto* r = std::get_if<Rejection>(&*in)) {
      EXPECT_EQ(r->sender, "robot-r2");
      reasons.push_back(r->reason);
    } else {
      EXPECT_EQ(std::get<Received>(*in).envelope.sequence, 6u);  // stats, outcome, 3 bad, this
    }
  }
  EXPECT_EQ(reasons, (std::vector{RejectReason::NotFinite, RejectReason::WrongRun,
                                  RejectReason::WrongTaskCount}));
  EXPECT_EQ(coordinator.rejected().total(), 3u);
}

TEST(FleetBus, TransientLocalReachesALateJoiner) {
  Participant coordinator_side(on_domain(212));
  Endpoints coordinator(coordinator_side,
                        {{Topic::RunParameters, Topic::CoordinatorStatus}, {}, expect(), {}, {}, {}});
  RunParameters run;
  run.scenario_name = "small";
  run.episodes = 5;
  run.seed = 42;
  run.bounds = fleet::BoundKind::Static;
  run.agent.confidence.method = alloc::ConfidenceMethod::AnytimeClopperPearson;
  run.agent.confidence.rule = fleet::AdaptiveRule::Max;
  run.task_names = {"phi1", "phi2"};
  run.thresholds = {0.9, 0.5};
  run.robot_ids = {"r1", "r2"};
  coordinator.publish("run-a", run);
  CoordinatorStatus status;
  status.phase = RunPhase::Running;
  status.accepted = {{"r1", "x/1"}};
  status.refused = {{"r9", "y/2", RefusalReason::UnknownRobot, "r9 is not in the scenario"}};
  coordinator.publish("run-a", status);

  // The robot appears only now and still gets both (keep-last 1 each).
  Participant robot_side(on_domain(212));
  Endpoints robot(robot_side, {{}, {Topic::RunParameters, Topic::CoordinatorStatus}, expect(), {}, {}, {}});
  bool have_run = false, have_status = false;
  for (int i = 0; i < 2; ++i) {
    std::optional<Inbound> in = robot.receive(Clock::now() + 5s);
    ASSERT_TRUE(in) << "the late joiner did not get the transient-local samples";
    Received& r = std::get<Received>(*in);
    if (auto* p = std::get_if<RunParameters>(&r.message)) {
      have_run = true;
      EXPECT_EQ(r.envelope.run_id, "run-a");
      EXPECT_EQ(p->seed, 42u);
      EXPECT_EQ(p->bounds, fleet::BoundKind::Static);
      EXPECT_EQ(p->agent.confidence.method, alloc::ConfidenceMethod::AnytimeClopperPearson);
      EXPECT_EQ(p->agent.confidence.rule, fleet::AdaptiveRule::Max);
      EXPECT_EQ(p->thresholds, run.thresholds);
    } else if (auto* s = std::get_if<CoordinatorStatus>(&r.message)) {
      have_status = true;
      EXPECT_EQ(s->phase, RunPhase::Running);
      ASSERT_EQ(s->refused.size(), 1u);
      EXPECT_EQ(s->refused[0].reason, RefusalReason::UnknownRobot);
      EXPECT_EQ(s->accepted[0].instance, "x/1");
    }
  }
  EXPECT_TRUE(have_run);
  EXPECT_TRUE(have_status);
}

TEST(FleetBus, BadOptionsAreClearErrors) {
  ParticipantOptions o = on_domain(213);
  o.domain = 300;
  EXPECT_THROW(Participant{o}, DdsError);
  o = on_domain(213);
  o.peers = {"not-an-address"};
  EXPECT_THROW(Participant{o}, DdsError);
  o = on_domain(213);
  o.profile_file = "/nonexistent/profile.xml";
  EXPECT_THROW(Participant{o}, DdsError);
  Participant p(on_domain(213));
  Expectations e = expect();
  e.fleet = "bad/name";
  EXPECT_THROW((Endpoints{p, {{Topic::RobotStats}, {}, e, {}, {}, {}}}), std::invalid_argument);
  Endpoints only_reader(p, {{}, {Topic::RobotStats}, expect(), {}, {}, {}});
  EXPECT_THROW(only_reader.publish("", StatsMessage{}), std::logic_error);
}

}  // namespace
}  // namespace twtlkit::fleet::dds
