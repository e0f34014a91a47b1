// The robot and coordinator ends of the fleet protocol on DDS (hosts.hpp).
#include "twtlkit/fleet/dds/hosts.hpp"

#include <algorithm>
#include <map>
#include <random>
#include <set>

namespace twtlkit::fleet::dds {

namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

void say(const LogSink& log, const std::string& line) {
  if (log) log(line);
}

std::string names(const std::vector<std::string>& ids) {
  std::string out;
  for (const std::string& id : ids) out += (out.empty() ? "" : ", ") + id;
  return out;
}

}  // namespace

const char* robot_exit_name(RobotExit exit) {
  switch (exit) {
    case RobotExit::Finished: return "finished";
    case RobotExit::Refused: return "refused";
    case RobotExit::Aborted: return "aborted";
    case RobotExit::TimedOut: return "timed out";
    case RobotExit::SeedMismatch: return "seed mismatch";
  }
  return "?";
}

// ================================================================ robot side

RobotReport run_robot(Participant& participant, RobotNode& node, const Expectations& expect,
                      const RobotOptions& options, const LogSink& log) {
  Endpoints bus(participant,
                {{std::begin(kRobotPublishes), std::end(kRobotPublishes)},
                 {std::begin(kRobotSubscribes), std::end(kRobotSubscribes)},
                 expect,
                 {},
                 node.id(),
                 {}});
  const std::string me = "robot " + node.id();
  RobotReport report;
  bool accepted = false;
  std::string run_id;
  RunParameters run;
  std::uint64_t next_episode = 0;       // the episode whose assignment is awaited
  std::vector<Message> last_sent;       // repeated when no answer comes
  auto last_send = Clock::now();
  auto last_heard = Clock::now();
  auto last_announce = Clock::now() - 1h;

  auto send = [&](std::vector<Message> batch) {
    for (const Message& m : batch) bus.publish(run_id, m);
    last_sent = std::move(batch);
    last_send = Clock::now();
  };
  bool started = false;  // the run's first stats went out
  auto start_if_ready = [&] {
    if (accepted && node.in_run() && !started && next_episode < run.episodes) {
      started = true;
      send({node.stats(next_episode)});
    }
  };
  auto leave = [&](RobotExit exit, std::string detail) {
    report.exit = exit;
    report.detail = std::move(detail);
    bus.publish({}, RobotPresence{PresenceKind::Leave, node.id(), node.index(), options.scenario_sha256});
    bus.flush(1000ms);
    report.rejected = bus.rejected();
    return report;
  };

  say(log, me + ": up (" + bus.sender() + "), " + participant.description());
  for (;;) {
    const auto now = Clock::now();
    if (now - last_heard > options.coordinator_timeout)
      return leave(RobotExit::TimedOut,
                   "no word from the coordinator for " +
                       std::to_string(options.coordinator_timeout.count() / 1000) + " s");
    if (!accepted && now - last_announce > 250ms) {
      bus.publish({}, RobotPresence{PresenceKind::Announce, node.id(), node.index(), options.scenario_sha256});
      last_announce = now;
    }
    if (accepted && !last_sent.empty() && now - last_send > options.retry) {
      ++report.retries;
      send(last_sent);
    }
    std::optional<Inbound> in = bus.receive(now + 50ms);
    if (!in) continue;
    if (auto* bad = std::get_if<Rejection>(&*in)) {
      say(log, me + ": rejected a message from " + bad->sender + " (" +
                   reject_reason_name(bad->reason) + "): " + bad->detail);
      continue;
    }
    Received& got = std::get<Received>(*in);
    last_heard = Clock::now();
    if (auto* status = std::get_if<CoordinatorStatus>(&got.message)) {
      for (const RobotRefusal& r : status->refused)
        if (r.instance == bus.sender())
          return leave(RobotExit::Refused, "refused by the coordinator (" +
                                               std::string(refusal_reason_name(r.reason)) + "): " + r.detail);
      const bool listed =
          std::any_of(status->accepted.begin(), status->accepted.end(),
                      [&](const RobotClaim& c) { return c.instance == bus.sender(); });
      if (accepted && !listed && status->phase == RunPhase::Running) {
        // Found failed (silent past the robot timeout: stalled, or cut off): announce again and
        // rejoin at the coordinator's next episode boundary with everything learned so far.
        accepted = false;
        ++report.readmissions;
        say(log,
            me + ": the coordinator counts this robot out of the run; announcing again to rejoin");
      } else if (!accepted && listed) {
        accepted = true;
        say(log, me + ": accepted by the coordinator " + got.envelope.sender);
        if (node.in_run() && started && next_episode < run.episodes)
          send({node.stats(next_episode)});
      }
      if (status->phase == RunPhase::Finished)
        return leave(RobotExit::Finished, "the coordinator finished");
      if (status->phase == RunPhase::Aborted)
        return leave(RobotExit::Aborted, "the coordinator aborted: " + status->message);
      start_if_ready();
    } else if (auto* params = std::get_if<RunParameters>(&got.message)) {
      if (got.envelope.run_id == run_id) continue;  // a repeat of the run in progress
      if (options.seed && params->seed != *options.seed)
        return leave(RobotExit::SeedMismatch,
                     "the coordinator runs seed " + std::to_string(params->seed) +
                         ", this robot was started with --seed " + std::to_string(*options.seed));
      run_id = got.envelope.run_id;
      run = *params;
      bus.expect_run(run_id);
      next_episode = 0;
      std::optional<RobotCheckpoint> saved = options.resume ? options.resume(run_id) : std::nullopt;
      if (saved) {
        node.resume_run(run, *saved);
        next_episode = saved->episodes_done;
        report.resumed = true;
        report.resumed_from = saved->episodes_done;
        std::uint64_t n = 0, ns = 0;
        for (std::size_t k = 0; k < saved->learned.n.size(); ++k)
          for (std::size_t c = 0; c < saved->learned.n[k].size(); ++c) {
            n += saved->learned.n[k][c];
            ns += saved->learned.n_success[k][c];
          }
        say(log, me + ": resumed run " + run_id + " from its checkpoint after " +
                     std::to_string(saved->episodes_done) + " episodes (sum n = " +
                     std::to_string(n) + ", sum n_S = " + std::to_string(ns) + ", cell " +
                     std::to_string(saved->learned.state.value()) + ")");
      } else {
        node.begin_run(run);
      }
      ++report.runs;
      started = false;
      last_sent.clear();
      say(log, me + ": run " + run_id + " (" + fleet::bound_kind_name(run.bounds) + " bounds, iteration " +
                   std::to_string(run.iteration) + ", " + std::to_string(run.episodes) + " episodes)");
      start_if_ready();
    } else if (auto* a = std::get_if<AssignmentMessage>(&got.message)) {
      if (a->robot_id != node.id()) continue;  // another robot's (the topic carries all of them)
      // A later episode than the one awaited: this robot was out of the run (restarted) and the
      // coordinator took it back at its next episode boundary.
      if (!node.in_run() || a->episode < next_episode || last_sent.empty()) {
        ++report.duplicates;
        continue;
      }
      next_episode = a->episode;
      OutcomeMessage outcome = node.execute(*a);
      ++report.episodes;
      ++next_episode;
      if (options.checkpoint)
        options.checkpoint(node.checkpoint(run_id, next_episode, options.scenario_sha256));
      if (next_episode < run.episodes) send({std::move(outcome), node.stats(next_episode)});
      else send({std::move(outcome)});
    }
  }
}

// ================================================================ coordinator side

struct RobotLink::Impl {
  Expectations expect;
  LinkOptions options;
  LogSink log;
  Endpoints bus;
  std::string session;
  std::string run_id;
  std::uint32_t run_index = 0;
  CoordinatorStatus status;
  std::vector<std::string> claim;  ///< per robot: the accepted instance, empty if none
  std::uint64_t assigned_episode = 0;
  bool assignments_out = false;
  std::vector<std::optional<AssignmentMessage>> last_assignments;  ///< per robot, this episode's
  std::map<std::uint64_t, std::vector<std::optional<fleet::RobotStats>>> stats;
  std::map<std::uint64_t, std::vector<std::optional<fleet::EpisodeOutcome>>> outcomes;
  std::uint64_t current_episode = 0;  ///< nothing older is waited for
  LinkCounters counters;
  // Robot failures and restarts (issue 11).
  bool running = false;                       ///< a run is in progress
  std::vector<bool> failed;                   ///< out of the run (died, left)
  std::vector<Clock::time_point> last_heard;  ///< last message of the claimed instance
  Clock::time_point episode_started{};         ///< for LinkOptions::episode_period
  std::vector<bool> rejoining;                ///< re-admitted, not yet back in an episode
  std::vector<std::optional<StatsMessage>> rejoin_stats;  ///< its latest stats while rejoining
  std::vector<std::optional<std::uint64_t>>
      rejoin_label;  ///< its stats' episode, until it answered
  TransportEvents events;

  Impl(Participant& p, Expectations e, LinkOptions o, LogSink l)
      : expect(e), options(std::move(o)), log(std::move(l)),
        bus(p, {{std::begin(kRobotSubscribes), std::end(kRobotSubscribes)},
                {std::begin(kRobotPublishes), std::end(kRobotPublishes)},
                std::move(e),
                {},
                {},
                options.robot_identities}) {
    const std::size_t n = expect.robot_ids.size();
    claim.assign(n, {});
    last_assignments.assign(n, std::nullopt);
    failed.assign(n, false);
    last_heard.assign(n, Clock::now());
    rejoining.assign(n, false);
    rejoin_stats.assign(n, std::nullopt);
    rejoin_label.assign(n, std::nullopt);
    std::random_device rd;
    char tag[24];
    std::snprintf(tag, sizeof tag, "%08x%08x", rd(), rd());
    session = tag;
  }

  void publish_status() { bus.publish(run_id, status); }

  std::optional<std::size_t> robot_of(const std::string& sender) const {
    for (std::size_t i = 0; i < claim.size(); ++i)
      if (claim[i] == sender) return i;
    return std::nullopt;
  }

  /// Robot i is out of the run from the episode it owes a message for (the loop dates it).
  void fail(std::size_t i, std::string cause) {
    if (failed[i]) return;
    failed[i] = true;
    rejoining[i] = false;
    rejoin_stats[i].reset();
    rejoin_label[i].reset();
    const std::string instance = claim[i];
    claim[i].clear();  // whatever that instance still sends is foreign from now on
    std::erase_if(status.accepted, [&](const RobotClaim& c) { return c.instance == instance; });
    say(log, "coordinator: robot " + expect.robot_ids[i] + " FAILED: " + cause);
    events.failed.push_back(
        {RobotId(static_cast<std::uint32_t>(i)), current_episode, std::move(cause)});
    publish_status();
  }

  void refuse(const std::string& id, const std::string& instance, RefusalReason reason,
              std::string detail) {
    for (const RobotRefusal& r : status.refused)
      if (r.instance == instance && r.robot_id == id) return;  // said already
    ++counters.refusals;
    say(log, "coordinator: refused robot '" + id + "' of " + instance + " (" +
                 refusal_reason_name(reason) + "): " + detail);
    status.refused.push_back({id, instance, reason, std::move(detail)});
    publish_status();
  }

  void on_presence(const Envelope& env, const RobotPresence& p) {
    std::size_t index = expect.robot_ids.size();
    for (std::size_t i = 0; i < expect.robot_ids.size(); ++i)
      if (expect.robot_ids[i] == p.robot_id) index = i;
    if (p.kind == PresenceKind::Leave) {
      if (index < claim.size() && claim[index] == env.sender) {
        if (running) return fail(index, "left during the run");
        claim[index].clear();
        std::erase_if(status.accepted, [&](const RobotClaim& c) { return c.instance == env.sender; });
        say(log, "coordinator: robot " + p.robot_id + " left");
      }
      return;
    }
    if (index == expect.robot_ids.size())
      return refuse(p.robot_id, env.sender, RefusalReason::UnknownRobot,
                    "'" + p.robot_id + "' is not a robot of the scenario (robots: " +
                        names(expect.robot_ids) + ")");
    if (p.scenario_sha256 != options.scenario_sha256)
      return refuse(p.robot_id, env.sender, RefusalReason::ScenarioMismatch,
                    "the robot's scenario has SHA-256 " + p.scenario_sha256 + ", the coordinator's " +
                        options.scenario_sha256);
    if (claim[index] == env.sender) return;  // a repeated announce
    if (!claim[index].empty())
      return refuse(p.robot_id, env.sender, RefusalReason::DuplicateId,
                    "robot " + p.robot_id + " is already run by " + claim[index]);
    claim[index] = env.sender;
    last_heard[index] = Clock::now();
    status.accepted.push_back({p.robot_id, env.sender});
    if (running && failed[index]) {
      // A restarted robot process: back in the run at the next episode boundary, once its stats
      // (from its checkpoint, or fresh) have arrived.
      rejoining[index] = true;
      say(log, "coordinator: robot " + p.robot_id + " is back (" + env.sender +
                   "); it rejoins at the next episode");
    } else {
      say(log, "coordinator: accepted robot " + p.robot_id + " (" + env.sender + ")");
    }
    publish_status();
  }

  /// The slot of a loop message: its robot's entry for `episode`, after the duplicate, stale and
  /// foreign checks; nullptr when the message is to be ignored.
  template <typename T>
  std::optional<T>* slot(std::map<std::uint64_t, std::vector<std::optional<T>>>& table,
                         const Envelope& env, RobotId robot_id, std::uint64_t episode) {
    const std::size_t robot = robot_id.index();
    if (robot >= claim.size() || claim[robot] != env.sender) {
      ++counters.foreign;
      return nullptr;
    }
    if (episode < current_episode) {
      ++counters.stale;
      return nullptr;
    }
    auto& row = table[episode];
    if (row.empty()) row.resize(claim.size());
    if (row[robot]) {
      ++counters.duplicates;
      return nullptr;
    }
    return &row[robot];
  }

  /// Handles what arrives until `deadline`; returns whether something arrived.
  bool pump(Clock::time_point deadline) {
    std::optional<Inbound> in = bus.receive(deadline);
    if (!in) return false;
    if (auto* bad = std::get_if<Rejection>(&*in)) {
      say(log, "coordinator: rejected a message from " + bad->sender + " (" +
                   reject_reason_name(bad->reason) + "): " + bad->detail);
      return true;
    }
    Received& got = std::get<Received>(*in);
    if (std::optional<std::size_t> i = robot_of(got.envelope.sender)) last_heard[*i] = Clock::now();
    if (auto* p = std::get_if<RobotPresence>(&got.message)) {
      on_presence(got.envelope, *p);
    } else if (auto* s = std::get_if<StatsMessage>(&got.message)) {
      const std::size_t robot = s->stats.robot.index();
      const bool claimed = robot < claim.size() && claim[robot] == got.envelope.sender;
      if (claimed && rejoining[robot]) {  // kept until the next episode boundary
        rejoin_stats[robot] = std::move(*s);
        return true;
      }
      // A repeated stats of the episode already assigned (or, for a robot that just rejoined, of
      // the episode its stats were labelled with): the robot missed its assignment.
      const bool repeat =
          claimed && (s->episode == assigned_episode || rejoin_label[robot] == s->episode);
      if (assignments_out && repeat && last_assignments[robot]) {
        ++counters.resent_assignments;
        bus.publish(run_id, *last_assignments[robot]);
        return true;
      }
      if (auto* cell = slot(stats, got.envelope, s->stats.robot, s->episode)) *cell = std::move(s->stats);
    } else if (auto* o = std::get_if<OutcomeMessage>(&got.message)) {
      if (auto* cell = slot(outcomes, got.envelope, o->outcome.robot, o->episode)) {
        *cell = o->outcome;
        if (o->outcome.robot.index() < claim.size()) rejoin_label[o->outcome.robot.index()].reset();
      }
    }
    return true;
  }

  /// Waits until `table[episode]` holds an entry of every robot in `waiting`; a robot that stays
  /// silent for the robot timeout (counted from the start of the wait or its last message,
  /// whichever is later) is declared failed and no longer waited for. Returns the entries, robot
  /// order.
  template <typename T>
  std::vector<T> gather(std::map<std::uint64_t, std::vector<std::optional<T>>>& table,
                        std::uint64_t episode, std::vector<bool> waiting, const char* what) {
    const auto start = Clock::now();
    for (;;) {
      auto& row = table[episode];
      if (row.empty()) row.resize(claim.size());
      bool missing = false;
      const auto now = Clock::now();
      for (std::size_t i = 0; i < row.size(); ++i) {
        if (!waiting[i] || row[i]) continue;
        if (failed[i]) {  // left meanwhile
          waiting[i] = false;
          continue;
        }
        const auto since = std::max(start, last_heard[i]);
        if (now - since > options.robot_timeout) {
          fail(i, fmt_silence(what, episode, now - last_heard[i]));
          waiting[i] = false;
          continue;
        }
        missing = true;
      }
      if (!missing) break;
      pump(now + 50ms);
    }
    std::vector<T> out;
    auto& row = table[episode];
    for (std::size_t i = 0; i < row.size(); ++i)
      if (waiting[i] && row[i]) out.push_back(std::move(*row[i]));
    table.erase(episode);
    return out;
  }

  std::string fmt_silence(const char* what, std::uint64_t episode, Clock::duration silent) const {
    char text[200];
    std::snprintf(
        text, sizeof text, "no %s for episode %llu; silent for %.2f s (robot timeout %.2f s)", what,
        static_cast<unsigned long long>(episode), std::chrono::duration<double>(silent).count(),
        static_cast<double>(options.robot_timeout.count()) / 1000.0);
    return text;
  }
};

RobotLink::RobotLink(Participant& participant, Expectations expect, LinkOptions options, LogSink log)
    : impl_(std::make_unique<Impl>(participant, std::move(expect), std::move(options), std::move(log))) {
  say(impl_->log, "coordinator: up (" + impl_->bus.sender() + "), " + participant.description());
}

RobotLink::~RobotLink() = default;

void RobotLink::admit_robots() {
  Impl& m = *impl_;
  m.status.phase = RunPhase::WaitingForRobots;
  m.publish_status();
  const auto t0 = Clock::now();
  auto last_beat = t0;
  for (;;) {
    std::vector<std::string> missing;
    for (std::size_t i = 0; i < m.claim.size(); ++i)
      if (m.claim[i].empty()) missing.push_back(m.expect.robot_ids[i]);
    if (missing.empty()) return;
    const auto now = Clock::now();
    if (now - t0 > m.options.startup_timeout) {
      const std::string what = "robot(s) " + names(missing) + " did not announce themselves within " +
                               std::to_string(m.options.startup_timeout.count() / 1000.0) + " s";
      m.status.phase = RunPhase::Aborted;
      m.status.message = what;
      m.publish_status();
      m.bus.flush(1000ms);
      throw FleetError(what);
    }
    if (now - last_beat > m.options.heartbeat) {
      m.publish_status();
      last_beat = now;
    }
    m.pump(now + 100ms);
  }
}

const std::string& RobotLink::run_id() const { return impl_->run_id; }

void RobotLink::begin_run(const RunParameters& run) {
  Impl& m = *impl_;
  RunParameters announced = run;
  announced.run_index = m.run_index;
  announced.scenario_sha256 = m.options.scenario_sha256;
  m.run_id = m.session + "-" + std::to_string(m.run_index++);
  m.bus.expect_run(m.run_id);
  m.stats.clear();
  m.outcomes.clear();
  m.current_episode = 0;
  m.assignments_out = false;
  m.running = true;
  m.events = {};
  // Robots that failed in an earlier run are out of this one from its start; those re-admitted
  // meanwhile start it as everyone does.
  for (std::size_t i = 0; i < m.failed.size(); ++i) {
    m.last_heard[i] = Clock::now();
    if (m.rejoining[i]) m.failed[i] = m.rejoining[i] = false;
    m.rejoin_stats[i].reset();
    m.rejoin_label[i].reset();
    if (m.failed[i])
      m.events.failed.push_back(
          {RobotId(static_cast<std::uint32_t>(i)), 0, "failed in an earlier run"});
  }
  m.bus.publish(m.run_id, announced);
  m.status.phase = RunPhase::Running;
  m.status.episode = 0;
  m.publish_status();
}

std::vector<fleet::RobotStats> RobotLink::stats(std::uint64_t episode, const std::vector<bool>& alive) {
  Impl& m = *impl_;
  // Pacing: messages are served meanwhile (robots restarting now rejoin here).
  const auto not_before = m.episode_started + m.options.episode_period;
  for (auto now = Clock::now(); now < not_before; now = Clock::now())
    m.pump(std::min(not_before, now + 50ms));
  m.episode_started = Clock::now();
  m.current_episode = episode;
  // Rejoining robots whose stats have arrived are back from this episode on.
  for (std::size_t i = 0; i < m.claim.size(); ++i) {
    if (!m.rejoining[i] || !m.rejoin_stats[i]) continue;
    StatsMessage s = std::move(*m.rejoin_stats[i]);
    m.rejoin_stats[i].reset();
    m.rejoining[i] = false;
    m.failed[i] = false;
    m.rejoin_label[i] = s.episode;
    auto& row = m.stats[episode];
    if (row.empty()) row.resize(m.claim.size());
    row[i] = std::move(s.stats);
    const std::string detail = s.episode == 0
                                   ? "back without learned state (restarted without a checkpoint)"
                                   : "back with what it learned in its first " +
                                         std::to_string(s.episode) + " episode(s) of the run";
    say(m.log, "coordinator: robot " + m.expect.robot_ids[i] + " rejoins at episode " +
                   std::to_string(episode) + " (" + detail + ")");
    m.events.rejoined.push_back({RobotId(static_cast<std::uint32_t>(i)), episode, detail});
  }
  std::vector<bool> waiting(m.claim.size());
  for (std::size_t i = 0; i < waiting.size(); ++i) {
    const bool back =
        !m.events.rejoined.empty() &&
        std::any_of(m.events.rejoined.begin(), m.events.rejoined.end(),
                    [&](const fleet::RestartRecord& r) { return r.robot.index() == i; });
    waiting[i] = !m.failed[i] && (alive.at(i) || back);
  }
  return m.gather(m.stats, episode, std::move(waiting), "stats");
}

std::vector<fleet::EpisodeOutcome> RobotLink::execute(std::uint64_t episode,
                                                      const std::vector<AssignmentMessage>& assignments) {
  Impl& m = *impl_;
  std::vector<bool> waiting(m.claim.size(), false);
  for (auto& a : m.last_assignments) a.reset();
  for (const AssignmentMessage& a : assignments) {
    if (a.robot_index >= m.claim.size())
      throw std::invalid_argument("RobotLink::execute: assignment for robot index " +
                                  std::to_string(a.robot_index));
    waiting[a.robot_index] = true;
    m.last_assignments[a.robot_index] = a;
  }
  m.assigned_episode = episode;
  m.assignments_out = true;
  for (const AssignmentMessage& a : assignments) m.bus.publish(m.run_id, a);
  std::vector<fleet::EpisodeOutcome> out =
      m.gather(m.outcomes, episode, std::move(waiting), "outcome");
  m.assignments_out = false;
  return out;
}

TransportEvents RobotLink::take_events() {
  TransportEvents out = std::move(impl_->events);
  impl_->events = {};
  return out;
}

void RobotLink::finish(bool ok, const std::string& message) {
  Impl& m = *impl_;
  m.running = false;
  m.status.phase = ok ? RunPhase::Finished : RunPhase::Aborted;
  m.status.message = message;
  m.publish_status();
  const auto deadline = Clock::now() + m.options.linger;
  while (Clock::now() < deadline &&
         std::any_of(m.claim.begin(), m.claim.end(), [](const std::string& c) { return !c.empty(); }))
    m.pump(Clock::now() + 50ms);
  m.bus.flush(500ms);
}

LinkCounters RobotLink::counters() const {
  LinkCounters c = impl_->counters;
  c.rejected = impl_->bus.rejected();
  return c;
}

}  // namespace twtlkit::fleet::dds
