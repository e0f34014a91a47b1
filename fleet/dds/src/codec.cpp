// Generated wire types <-> protocol types (codec.hpp).
#include "codec.hpp"

#include <stdexcept>

#include <string>

namespace twtlkit::fleet::dds::codec {

namespace consts = twtlkit_msgs::msg;

namespace {

void put(const Envelope& e, wire::Envelope_& out) {
  out.fleet(e.fleet);
  out.run_id(e.run_id);
  out.sender(e.sender);
  out.sequence_number(e.sequence);
}

Envelope get(const wire::Envelope_& in) {
  return Envelope{in.fleet(), in.run_id(), in.sender(), in.sequence_number()};
}

Rejection malformed(const wire::Envelope_& e, std::string what) {
  return Rejection{RejectReason::Malformed, std::move(what), e.sender()};
}

std::uint8_t bounds_code(fleet::BoundKind kind) {
  return kind == fleet::BoundKind::Static ? consts::RunParameters_Constants::BOUNDS_STATIC
                                          : consts::RunParameters_Constants::BOUNDS_ADAPTIVE;
}

/// The BoundKind of a wire code; nullopt for an unknown code.
std::optional<fleet::BoundKind> bound_kind(std::uint8_t code) {
  if (code == consts::RunParameters_Constants::BOUNDS_STATIC) return fleet::BoundKind::Static;
  if (code == consts::RunParameters_Constants::BOUNDS_ADAPTIVE) return fleet::BoundKind::Adaptive;
  return std::nullopt;
}

}  // namespace

// ---------------------------------------------------------------- presence

void encode(const Envelope& e, const RobotPresence& m, wire::RobotPresence_& out) {
  put(e, out.envelope());
  out.kind(m.kind == PresenceKind::Announce ? consts::RobotPresence_Constants::ANNOUNCE
                                            : consts::RobotPresence_Constants::LEAVE);
  out.robot_id(m.robot_id);
  out.robot_index(m.robot_index);
  out.scenario_sha256(m.scenario_sha256);
}

Decoded decode(const wire::RobotPresence_& in) {
  RobotPresence m;
  if (in.kind() == consts::RobotPresence_Constants::ANNOUNCE) m.kind = PresenceKind::Announce;
  else if (in.kind() == consts::RobotPresence_Constants::LEAVE) m.kind = PresenceKind::Leave;
  else return malformed(in.envelope(), "robot presence: unknown kind " + std::to_string(in.kind()));
  m.robot_id = in.robot_id();
  m.robot_index = in.robot_index();
  m.scenario_sha256 = in.scenario_sha256();
  return Received{get(in.envelope()), std::move(m)};
}

// ---------------------------------------------------------------- coordinator status

void encode(const Envelope& e, const CoordinatorStatus& m, wire::CoordinatorStatus_& out) {
  put(e, out.envelope());
  out.phase(static_cast<std::uint8_t>(m.phase));
  out.episode(m.episode);
  out.accepted().clear();
  for (const RobotClaim& c : m.accepted) {
    wire::RobotClaim_ w;
    w.robot_id(c.robot_id);
    w.instance(c.instance);
    out.accepted().push_back(std::move(w));
  }
  out.refused().clear();
  for (const RobotRefusal& r : m.refused) {
    wire::RobotRefusal_ w;
    w.robot_id(r.robot_id);
    w.instance(r.instance);
    w.reason(static_cast<std::uint8_t>(r.reason));
    w.detail(r.detail);
    out.refused().push_back(std::move(w));
  }
  out.message(m.message);
}

Decoded decode(const wire::CoordinatorStatus_& in) {
  // The enum values are the wire constants (static_asserts below).
  CoordinatorStatus m;
  if (in.phase() > consts::CoordinatorStatus_Constants::ABORTED)
    return malformed(in.envelope(), "coordinator status: unknown phase " + std::to_string(in.phase()));
  m.phase = static_cast<RunPhase>(in.phase());
  m.episode = in.episode();
  for (const wire::RobotClaim_& c : in.accepted()) m.accepted.push_back({c.robot_id(), c.instance()});
  for (const wire::RobotRefusal_& r : in.refused()) {
    if (r.reason() > consts::RobotRefusal_Constants::SCENARIO_MISMATCH)
      return malformed(in.envelope(),
                       "coordinator status: unknown refusal reason " + std::to_string(r.reason()));
    m.refused.push_back({r.robot_id(), r.instance(), static_cast<RefusalReason>(r.reason()), r.detail()});
  }
  m.message = in.message();
  return Received{get(in.envelope()), std::move(m)};
}

static_assert(static_cast<std::uint8_t>(RunPhase::WaitingForRobots) ==
              consts::CoordinatorStatus_Constants::WAITING_FOR_ROBOTS);
static_assert(static_cast<std::uint8_t>(RunPhase::Running) == consts::CoordinatorStatus_Constants::RUNNING);
static_assert(static_cast<std::uint8_t>(RunPhase::Finished) == consts::CoordinatorStatus_Constants::FINISHED);
static_assert(static_cast<std::uint8_t>(RunPhase::Aborted) == consts::CoordinatorStatus_Constants::ABORTED);
static_assert(static_cast<std::uint8_t>(RefusalReason::UnknownRobot) ==
              consts::RobotRefusal_Constants::UNKNOWN_ROBOT);
static_assert(static_cast<std::uint8_t>(RefusalReason::DuplicateId) ==
              consts::RobotRefusal_Constants::DUPLICATE_ID);
static_assert(static_cast<std::uint8_t>(RefusalReason::ScenarioMismatch) ==
              consts::RobotRefusal_Constants::SCENARIO_MISMATCH);

// ---------------------------------------------------------------- run parameters

void encode(const Envelope& e, const RunParameters& m, wire::RunParameters_& out) {
  put(e, out.envelope());
  out.scenario_name(m.scenario_name);
  out.scenario_sha256(m.scenario_sha256);
  out.run_index(m.run_index);
  out.iteration(m.iteration);
  out.seed(m.seed);
  out.episodes(m.episodes);
  out.bounds(bounds_code(m.bounds));
  const fleet::ConfidenceOptions& c = m.agent.confidence;
  namespace C = consts::RunParameters_Constants;
  switch (c.method) {
    case alloc::ConfidenceMethod::Wilson: out.confidence_method(C::CONFIDENCE_WILSON); break;
    case alloc::ConfidenceMethod::ClopperPearson:
      out.confidence_method(C::CONFIDENCE_CLOPPER_PEARSON);
      break;
    case alloc::ConfidenceMethod::AnytimeClopperPearson:
      out.confidence_method(C::CONFIDENCE_ANYTIME_CLOPPER_PEARSON);
      break;
  }
  out.confidence_z(c.z);
  out.confidence_alpha(c.alpha);
  out.switch_after(c.switch_after);
  out.adaptive_rule(c.rule == fleet::AdaptiveRule::Paper ? C::ADAPTIVE_RULE_PAPER
                                                         : C::ADAPTIVE_RULE_MAX);
  out.td_alpha(m.agent.td.alpha);
  out.td_gamma(m.agent.td.gamma);
  out.q_alpha(m.agent.q.alpha);
  out.q_gamma(m.agent.q.gamma);
  out.q_exploration(m.agent.q.exploration);
  out.task_names(m.task_names);
  out.thresholds(m.thresholds);
  out.robot_ids(m.robot_ids);
}

Decoded decode(const wire::RunParameters_& in) {
  RunParameters m;
  m.scenario_name = in.scenario_name();
  m.scenario_sha256 = in.scenario_sha256();
  m.run_index = in.run_index();
  m.iteration = in.iteration();
  m.seed = in.seed();
  m.episodes = in.episodes();
  const std::optional<fleet::BoundKind> bounds = bound_kind(in.bounds());
  if (!bounds)
    return malformed(in.envelope(), "run parameters: unknown bounds " + std::to_string(in.bounds()));
  m.bounds = *bounds;
  fleet::ConfidenceOptions& c = m.agent.confidence;
  namespace C = consts::RunParameters_Constants;
  if (in.confidence_method() == C::CONFIDENCE_WILSON)
    c.method = alloc::ConfidenceMethod::Wilson;
  else if (in.confidence_method() == C::CONFIDENCE_CLOPPER_PEARSON)
    c.method = alloc::ConfidenceMethod::ClopperPearson;
  else if (in.confidence_method() == C::CONFIDENCE_ANYTIME_CLOPPER_PEARSON)
    c.method = alloc::ConfidenceMethod::AnytimeClopperPearson;
  else
    return malformed(in.envelope(), "run parameters: unknown confidence method " +
                                        std::to_string(in.confidence_method()));
  c.z = in.confidence_z();
  c.alpha = in.confidence_alpha();
  c.switch_after = in.switch_after();
  if (in.adaptive_rule() == C::ADAPTIVE_RULE_PAPER)
    c.rule = fleet::AdaptiveRule::Paper;
  else if (in.adaptive_rule() == C::ADAPTIVE_RULE_MAX)
    c.rule = fleet::AdaptiveRule::Max;
  else
    return malformed(in.envelope(), "run parameters: unknown adaptive rule " +
                                        std::to_string(in.adaptive_rule()));
  m.agent.td.alpha = in.td_alpha();
  m.agent.td.gamma = in.td_gamma();
  m.agent.q.alpha = in.q_alpha();
  m.agent.q.gamma = in.q_gamma();
  m.agent.q.exploration = in.q_exploration();
  m.task_names = in.task_names();
  m.thresholds = in.thresholds();
  m.robot_ids = in.robot_ids();
  return Received{get(in.envelope()), std::move(m)};
}

// ---------------------------------------------------------------- the loop's messages

void encode(const Envelope& e, const StatsMessage& m, wire::RobotStats_& out) {
  put(e, out.envelope());
  out.episode(m.episode);
  out.robot_id(m.robot_id);
  out.robot_index(m.stats.robot.value());
  out.state(m.stats.state.value());
  out.tasks().resize(m.stats.tasks.size());
  for (std::size_t k = 0; k < m.stats.tasks.size(); ++k) {
    const fleet::TaskStats& t = m.stats.tasks[k];
    wire::TaskStats_& w = out.tasks()[k];
    w.value(t.value);
    w.static_bound(t.static_bound);
    w.confidence_bound(t.confidence_bound);
    w.adaptive_bound(t.adaptive_bound);
    w.n(t.n);
    w.n_success(t.n_success);
    w.from_data(t.from_data);
    w.static_initial(t.static_initial);
  }
  out.unassigned_value(m.stats.unassigned_value);
}

Decoded decode(const wire::RobotStats_& in) {
  StatsMessage m;
  m.episode = in.episode();
  m.robot_id = in.robot_id();
  m.stats.robot = RobotId(in.robot_index());
  m.stats.state = mdp::MdpState(in.state());
  m.stats.tasks.reserve(in.tasks().size());
  for (const wire::TaskStats_& w : in.tasks())
    m.stats.tasks.push_back(fleet::TaskStats{w.value(), w.static_bound(), w.confidence_bound(),
                                             w.adaptive_bound(), w.n(), w.n_success(),
                                             w.from_data(), w.static_initial()});
  m.stats.unassigned_value = in.unassigned_value();
  return Received{get(in.envelope()), std::move(m)};
}

void encode(const Envelope& e, const AssignmentMessage& m, wire::Assignment_& out) {
  put(e, out.envelope());
  out.episode(m.episode);
  out.robot_id(m.robot_id);
  out.robot_index(m.robot_index);
  out.distribution(m.assignment.distribution);
  out.bounds_used(bounds_code(m.bounds_used));
  out.fell_back(m.fell_back);
}

Decoded decode(const wire::Assignment_& in) {
  AssignmentMessage m;
  m.episode = in.episode();
  m.robot_id = in.robot_id();
  m.robot_index = in.robot_index();
  m.assignment.distribution = in.distribution();
  const std::optional<fleet::BoundKind> bounds = bound_kind(in.bounds_used());
  if (!bounds)
    return malformed(in.envelope(), "assignment: unknown bounds " + std::to_string(in.bounds_used()));
  m.bounds_used = *bounds;
  m.fell_back = in.fell_back();
  return Received{get(in.envelope()), std::move(m)};
}

// The wire's task field is the ROS-style integer (0..K-1 a task, K the virtual task); the protocol
// type holds a fleet::Role. A failed robot runs no episode, so it sends no outcome.
void encode(const Envelope& e, const OutcomeMessage& m, std::size_t num_tasks,
            wire::EpisodeOutcome_& out) {
  if (m.outcome.role.kind == RoleKind::Failed)
    throw std::logic_error("codec: an outcome of a failed robot has no wire form");
  put(e, out.envelope());
  out.episode(m.episode);
  out.robot_id(m.robot_id);
  out.robot_index(m.outcome.robot.value());
  out.task(static_cast<std::uint32_t>(role_column(m.outcome.role, num_tasks)));
  out.satisfied(m.outcome.satisfied);
  out.reward(m.outcome.reward);
  out.start_state(m.outcome.start_state.value());
  out.end_state(m.outcome.end_state.value());
}

Decoded decode(const wire::EpisodeOutcome_& in, std::size_t num_tasks) {
  OutcomeMessage m;
  m.episode = in.episode();
  m.robot_id = in.robot_id();
  m.outcome.robot = RobotId(in.robot_index());
  // A task past K stays a (bad) task id, for fleet::check to reject with its number.
  m.outcome.role = in.task() == num_tasks ? Role::virtual_task() : Role::on_task(TaskId(in.task()));
  m.outcome.satisfied = in.satisfied();
  m.outcome.reward = in.reward();
  m.outcome.start_state = mdp::MdpState(in.start_state());
  m.outcome.end_state = mdp::MdpState(in.end_state());
  return Received{get(in.envelope()), std::move(m)};
}

}  // namespace twtlkit::fleet::dds::codec
