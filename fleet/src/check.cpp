// Checking a received fleet message (check.hpp).
#include "twtlkit/fleet/check.hpp"

#include <cmath>
#include <numeric>
#include <type_traits>

namespace twtlkit::fleet {

const char* run_phase_name(RunPhase phase) {
  switch (phase) {
    case RunPhase::WaitingForRobots: return "waiting-for-robots";
    case RunPhase::Running: return "running";
    case RunPhase::Finished: return "finished";
    case RunPhase::Aborted: return "aborted";
  }
  return "?";
}

const char* refusal_reason_name(RefusalReason reason) {
  switch (reason) {
    case RefusalReason::UnknownRobot: return "unknown robot";
    case RefusalReason::DuplicateId: return "duplicate id";
    case RefusalReason::ScenarioMismatch: return "scenario mismatch";
  }
  return "?";
}

const char* reject_reason_name(RejectReason reason) {
  switch (reason) {
    case RejectReason::Malformed: return "malformed";
    case RejectReason::WrongFleet: return "wrong fleet";
    case RejectReason::WrongRun: return "wrong run";
    case RejectReason::UnknownRobot: return "unknown robot";
    case RejectReason::WrongTaskCount: return "wrong number of tasks";
    case RejectReason::NotFinite: return "not finite";
    case RejectReason::OutOfRange: return "out of range";
    case RejectReason::Inconsistent: return "inconsistent";
    case RejectReason::WrongIdentity: return "wrong identity";
  }
  return "?";
}

std::uint64_t RejectionCounts::total() const {
  return std::accumulate(by_reason.begin(), by_reason.end(), std::uint64_t{0});
}

namespace {

using Result = std::optional<Rejection>;

Result reject(RejectReason reason, std::string detail) {
  return Rejection{reason, std::move(detail), {}};
}

/// A finite number; `what` names the field for the message.
Result finite(double x, const std::string& what) {
  if (std::isfinite(x)) return std::nullopt;
  return reject(RejectReason::NotFinite, what + " is " + std::to_string(x));
}

/// A probability: finite and in [0, 1].
Result probability(double x, const std::string& what) {
  if (Result r = finite(x, what)) return r;
  if (x >= 0.0 && x <= 1.0) return std::nullopt;
  return reject(RejectReason::OutOfRange, what + " = " + std::to_string(x) + " is outside [0, 1]");
}

Result robot(std::uint32_t index, const std::string& id, const Expectations& e,
             const char* message) {
  if (index < e.robot_ids.size() && e.robot_ids[index] == id) return std::nullopt;
  return reject(RejectReason::UnknownRobot,
                std::string(message) + " of robot '" + id + "' (index " + std::to_string(index) +
                    ") names no robot of the scenario");
}

Result check_stats(const StatsMessage& m, const Expectations& e) {
  const std::string who = "stats of robot " + m.robot_id + ", episode " + std::to_string(m.episode);
  if (Result r = robot(m.stats.robot.value(), m.robot_id, e, "stats")) return r;
  if (m.stats.tasks.size() != e.task_names.size())
    return reject(RejectReason::WrongTaskCount, who + ": " + std::to_string(m.stats.tasks.size()) +
                                                    " tasks, expected " +
                                                    std::to_string(e.task_names.size()));
  if (Result r = finite(m.stats.unassigned_value, who + ": unassigned value")) return r;
  for (std::size_t k = 0; k < m.stats.tasks.size(); ++k) {
    const fleet::TaskStats& t = m.stats.tasks[k];
    const std::string field = who + ", task " + e.task_names[k] + ": ";
    if (Result r = finite(t.value, field + "value")) return r;
    if (Result r = probability(t.static_bound, field + "static bound")) return r;
    if (Result r = probability(t.confidence_bound, field + "confidence bound")) return r;
    if (Result r = probability(t.adaptive_bound, field + "adaptive bound")) return r;
    if (t.n_success > t.n)
      return reject(RejectReason::Inconsistent, field + std::to_string(t.n_success) +
                                                    " successes in " + std::to_string(t.n) +
                                                    " episodes");
    // Alg. 2 line 37: the adaptive bound IS one of the two others (a copy, so exact equality).
    const double expected = t.from_data ? t.confidence_bound : t.static_bound;
    if (t.adaptive_bound != expected)
      return reject(RejectReason::Inconsistent,
                    field + "adaptive bound " + std::to_string(t.adaptive_bound) + " is not the " +
                        (t.from_data ? "confidence" : "static") + " bound " +
                        std::to_string(expected));
  }
  return std::nullopt;
}

Result check_assignment(const AssignmentMessage& m, const Expectations& e) {
  const std::string who =
      "assignment of robot " + m.robot_id + ", episode " + std::to_string(m.episode);
  if (Result r = robot(m.robot_index, m.robot_id, e, "assignment")) return r;
  const std::vector<double>& p = m.assignment.distribution;
  if (p.size() != e.task_names.size() + 1)
    return reject(RejectReason::WrongTaskCount, who + ": " + std::to_string(p.size()) +
                                                    " entries, expected K + 1 = " +
                                                    std::to_string(e.task_names.size() + 1));
  double sum = 0.0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    if (Result r = probability(p[k], who + ": P[" + std::to_string(k) + "]")) return r;
    sum += p[k];
  }
  // The solver's rows sum to 1 up to rounding (K + 1 ≤ a few hundred terms).
  if (std::abs(sum - 1.0) > 1e-6)
    return reject(RejectReason::Inconsistent,
                  who + ": the distribution sums to " + std::to_string(sum) + ", not 1");
  return std::nullopt;
}

Result check_outcome(const OutcomeMessage& m, const Expectations& e) {
  const std::string who =
      "outcome of robot " + m.robot_id + ", episode " + std::to_string(m.episode);
  if (Result r = robot(m.outcome.robot.value(), m.robot_id, e, "outcome")) return r;
  const std::size_t k_count = e.task_names.size();
  const Role role = m.outcome.role;
  if (role.is_task() && role.task.index() >= k_count)
    return reject(RejectReason::OutOfRange, who + ": task " + std::to_string(role.task.index()) +
                                                " past the virtual task K = " +
                                                std::to_string(k_count));
  if (role.kind == RoleKind::Failed)
    return reject(RejectReason::Inconsistent, who + ": a failed robot runs no episode");
  if (!role.is_task() && m.outcome.satisfied)
    return reject(RejectReason::Inconsistent, who + ": the virtual task cannot be satisfied");
  return finite(m.outcome.reward, who + ": reward");
}

Result check_run(const RunParameters& m, const Expectations& e) {
  const std::string who = "run parameters of run " + std::to_string(m.run_index);
  if (m.task_names != e.task_names)
    return reject(RejectReason::WrongTaskCount, who + ": the coordinator's tasks are not this "
                                                      "scenario's");
  if (m.thresholds.size() != m.task_names.size())
    return reject(RejectReason::WrongTaskCount,
                  who + ": " + std::to_string(m.thresholds.size()) + " thresholds for " +
                      std::to_string(m.task_names.size()) + " tasks");
  for (std::size_t k = 0; k < m.thresholds.size(); ++k)
    if (Result r = probability(m.thresholds[k], who + ": threshold of " + m.task_names[k]))
      return r;
  if (m.robot_ids != e.robot_ids)
    return reject(RejectReason::UnknownRobot, who + ": the coordinator's robots are not this "
                                                    "scenario's");
  if (m.episodes == 0) return reject(RejectReason::OutOfRange, who + ": zero episodes");
  const fleet::AgentOptions& a = m.agent;
  for (const auto& [value, name] :
       {std::pair{a.td.alpha, "TD alpha"}, std::pair{a.td.gamma, "TD gamma"},
        std::pair{a.q.alpha, "Q alpha"}, std::pair{a.q.gamma, "Q gamma"},
        std::pair{a.q.exploration, "Q exploration"}, std::pair{a.confidence.alpha, "confidence alpha"}})
    if (Result r = probability(value, who + ": " + name)) return r;
  if (Result r = finite(a.confidence.z, who + ": confidence z")) return r;
  if (a.confidence.z < 0.0)
    return reject(RejectReason::OutOfRange, who + ": negative confidence z");
  return std::nullopt;
}

}  // namespace

std::optional<Rejection> check(const Received& message, const Expectations& expect) {
  const Envelope& env = message.envelope;
  Result r;
  if (env.fleet != expect.fleet)
    r = reject(RejectReason::WrongFleet, "fleet '" + env.fleet + "', expected '" + expect.fleet + "'");
  else if (env.sender.empty())
    r = reject(RejectReason::Malformed, "no sender in the envelope");
  else if (env.sequence == 0)
    r = reject(RejectReason::Malformed, "sequence number 0 (numbering starts at 1)");
  else
    r = std::visit(
        [&](const auto& m) -> Result {
          using T = std::decay_t<decltype(m)>;
          constexpr bool loop = std::is_same_v<T, StatsMessage> ||
                                std::is_same_v<T, AssignmentMessage> ||
                                std::is_same_v<T, OutcomeMessage>;
          if constexpr (loop)
            if (!expect.run_id.empty() && env.run_id != expect.run_id)
              return reject(RejectReason::WrongRun, "run '" + env.run_id + "', expected '" +
                                                        expect.run_id + "'");
          if constexpr (std::is_same_v<T, StatsMessage>) return check_stats(m, expect);
          else if constexpr (std::is_same_v<T, AssignmentMessage>) return check_assignment(m, expect);
          else if constexpr (std::is_same_v<T, OutcomeMessage>) return check_outcome(m, expect);
          else if constexpr (std::is_same_v<T, RunParameters>) {
            if (env.run_id.empty()) return reject(RejectReason::Malformed, "run parameters without a run id");
            return check_run(m, expect);
          } else
            return std::nullopt;  // presence and status: the envelope is all there is to check
        },
        message.message);
  if (r) r->sender = env.sender;
  return r;
}

}  // namespace twtlkit::fleet
