// The fleet as processes on DDS (issue 10), as ROS 2 would run it — every robot a node, the
// coordinator another:
//   twtlkit coordinator SCENARIO …   Alg. 3 over DDS: admits the scenario's robots, runs Case 1 as
//                                    simulate does, writes the same files, prints the same summary;
//   twtlkit robot SCENARIO --id ID…  Alg. 2 over DDS for one or more robots of the scenario;
//   twtlkit fleet SCENARIO …         starts a coordinator and robot processes on this machine (a
//                                    launch file), supervises them with a watchdog, collects exit
//                                    codes; robot logs go to OUT/logs/.
// DDS traffic stays on 127.0.0.1 unless --peers or --dds-profile says otherwise (fleet/dds bus.hpp).
// --security DIR (files of `twtlkit fleet-keys`) turns on DDS Security; without it the fleet is open
// and says so once. Secured, every robot is its own participant with its own certificate (a
// process hosting several runs several), and the coordinator accepts a robot's messages only from
// the participant authenticated as it.
// Exit: 0 ok; 1 bad scenario, infeasible allocation, robots missing or refused, a child failed;
// 2 bad usage, unusable --security files.
#include <fmt/format.h>
#include <unistd.h>

#include <ctime>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <sstream>
#include <thread>

#include "commands.hpp"
#include "io.hpp"
#include "launch.hpp"
#include "plot_svg.hpp"
#include "twtlkit/fleet/checkpoint.hpp"
#include "twtlkit/fleet/dds/hosts.hpp"
#include "twtlkit/fleet/dds/security.hpp"
#include "twtlkit/fleet/loop.hpp"
#include "twtlkit/mdp/scenario_yaml.hpp"
#include "twtlkit/verify/sha256.hpp"

namespace twtlkit::cli {

namespace {

using namespace std::chrono_literals;

/// Flags every fleet command has: where the fleet lives on DDS.
struct DdsFlags {
  std::string fleet = "twtlkit";
  std::uint32_t domain = 0;
  std::string peers;        ///< comma-separated IPv4 addresses: opt-in to leave the machine
  std::string profile;      ///< Fast DDS XML profiles file: opt-in, replaces the loopback profile
  std::string security;     ///< key directory of `twtlkit fleet-keys`: DDS Security on
};

void add_dds_options(CLI::App* cmd, DdsFlags& f, bool fleet_default_is_unique) {
  cmd->add_option("--fleet", f.fleet,
                  fleet_default_is_unique
                      ? "fleet name, the DDS topic namespace rt/twtlkit/<fleet>/… (default: fleet_<pid>)"
                      : "fleet name, the DDS topic namespace rt/twtlkit/<fleet>/…")
      ->capture_default_str();
  cmd->add_option("--domain", f.domain, "DDS domain id (0 to 232)")
      ->check(CLI::Range(0u, 232u))
      ->capture_default_str();
  cmd->add_option("--peers", f.peers,
                  "comma-separated IPv4 addresses of other machines: unicast discovery with them and "
                  "UDPv4 on every interface (default: 127.0.0.1 only)");
  cmd->add_option("--dds-profile", f.profile,
                  "Fast DDS XML profiles file; its participant profile 'twtlkit_participant' replaces "
                  "the built-in loopback-only profile");
  cmd->add_option("--security", f.security,
                  "DDS Security with the files of DIR (written by `twtlkit fleet-keys`): authenticated, "
                  "access-controlled, encrypted (default: an open fleet)");
}

/// Whether `member`'s files in --security DIR are usable now; prints the problem (naming the file)
/// or, without --security, that the fleet is open. False: exit 2.
bool check_security(const DdsFlags& f, const fleet::dds::FleetMember& member, const std::string& who) {
  if (f.security.empty()) return true;
  const std::string problem = fleet::dds::security_problem(fleet::dds::security_files(f.security, member), f.fleet,
                                                           f.domain, std::time(nullptr));
  if (problem.empty()) return true;
  std::cerr << "error: --security: " << who << ": " << problem << "\n";
  return false;
}

/// The once-at-start line of a fleet process about DDS Security.
void say_security(const DdsFlags& f, const std::string& prefix) {
  if (f.security.empty())
    std::cerr << prefix
              << "DDS Security is off: an open fleet (any participant on the domain may read and publish its "
                 "topics); --security DIR turns it on\n";
  else
    std::cerr << prefix << "DDS Security on with the files of " << f.security << "\n";
}

/// The participant options of the flags; an error message when they are wrong.
std::optional<fleet::dds::ParticipantOptions> participant_options(const DdsFlags& f, const std::string& name,
                                                                  std::size_t participants, std::string& error,
                                                                  const fleet::dds::FleetMember& member = {}) {
  if (std::string problem = fleet::dds::fleet_name_problem(f.fleet); !problem.empty()) {
    error = "--fleet: " + problem;
    return std::nullopt;
  }
  fleet::dds::ParticipantOptions o;
  o.domain = f.domain;
  o.name = name;
  o.profile_file = f.profile;
  o.max_participants_per_host = static_cast<std::uint32_t>(std::max<std::size_t>(32, participants + 8));
  std::stringstream list(f.peers);
  for (std::string peer; std::getline(list, peer, ',');)
    if (!peer.empty()) o.peers.push_back(peer);
  if (!f.security.empty())
    o.security = fleet::dds::ParticipantOptions::Security{fleet::dds::security_files(f.security, member), f.fleet};
  return o;
}

std::string joined(const std::vector<std::string>& v, const char* sep = ", ") {
  std::string out;
  for (const std::string& s : v) out += (out.empty() ? "" : sep) + s;
  return out;
}

/// Log lines of a fleet process on stderr, one at a time.
fleet::dds::LogSink stderr_log(std::string prefix) {
  auto mutex = std::make_shared<std::mutex>();
  return [mutex, prefix = std::move(prefix)](const std::string& line) {
    std::lock_guard lock(*mutex);
    std::cerr << prefix << line << "\n";
  };
}

// ================================================================ coordinator

struct CoordinatorFlags {
  DdsFlags dds;
  double robot_timeout = 30;
  double startup_timeout = 60;
  double episode_period = 0;
};

std::chrono::milliseconds millis(double seconds) {
  return std::chrono::milliseconds(static_cast<std::int64_t>(seconds * 1000.0));
}

void register_coordinator(CLI::App& app, Context& context) {
  auto* cmd = app.add_subcommand(
      "coordinator",
      "Run the coordinator of the bi-level loop (paper Alg. 3) over DDS: admit the scenario's robot "
      "processes (twtlkit robot), run Case 1 with them, write what simulate writes");
  auto req = std::make_shared<SimulateRequest>();
  auto flags = std::make_shared<RunFlags>();
  auto cf = std::make_shared<CoordinatorFlags>();
  add_run_options(cmd, *req, *flags);
  add_dds_options(cmd, cf->dds, false);
  cmd->add_option(
         "--robot-timeout", cf->robot_timeout,
         "seconds a robot that owes a message may stay silent before it is out of the run (failed; "
         "the run goes on with the others, re-planned)")
      ->check(CLI::Range(0.1, 86400.0))
      ->capture_default_str();
  cmd->add_option("--startup-timeout", cf->startup_timeout,
                  "seconds to wait for every robot of the scenario to announce itself")
      ->check(CLI::Range(0.1, 86400.0))
      ->capture_default_str();
  cmd->add_option("--episode-period", cf->episode_period,
                  "least seconds from one episode's start to the next (0: as fast as the robots "
                  "answer; a real fleet's episodes take physical time)")
      ->check(CLI::Range(0.0, 3600.0))
      ->capture_default_str();
  cmd->callback([&context, req, flags, cf] {
    context.exit_code = complete_request(*req, *flags);
    if (context.exit_code != 0) return;
    std::string error;
    const fleet::dds::FleetMember member{true, {}};
    const auto po = participant_options(cf->dds, "twtlkit coordinator", 64, error, member);
    if (!po) {
      std::cerr << "error: " << error << "\n";
      context.exit_code = 2;
      return;
    }
    if (!check_security(cf->dds, member, "the coordinator")) {
      context.exit_code = 2;
      return;
    }
    say_security(cf->dds, "twtlkit coordinator: ");
    // Secured: every robot's certificate (public; in DIR/robot_<id>/) names the one participant
    // whose messages speak for that robot.
    std::vector<fleet::dds::SubjectHash> identities;
    if (!cf->dds.security.empty()) {
      std::string problem;
      const mdp::ScenarioReadResult read = mdp::read_scenario(req->scenario_text, req->scenario_file);
      for (const mdp::Robot& r : read.scenario ? read.scenario->robots : std::vector<mdp::Robot>{}) {
        const std::string cert = fleet::dds::security_files(cf->dds.security, {false, r.id}).certificate;
        if (auto h = fleet::dds::subject_hash(cert, problem)) {
          identities.push_back(*h);
        } else {
          std::cerr << "error: --security: robot " << r.id << ": " << problem << "\n";
          context.exit_code = 2;
          return;
        }
      }
    }
    const std::string sha = verify::sha256_hex(req->scenario_text);
    req->threads = 1;  // one run at a time: the robots are processes
    req->progress_label = "coordinator";
    const fleet::dds::LogSink log = stderr_log("twtlkit coordinator: ");
    alloc::SolveOptions replan_options;
    replan_options.local_solver = req->solver;
    req->run_case_one = [po = *po, cf, sha, log, replan_options, identities](
                            const fleet::SimulationSetup& setup,
                            const fleet::CaseOneOptions& options,
                            const fleet::AllocationSolver& solver) {
      if (!setup.failures.empty())
        throw std::invalid_argument(
            "the scenario scripts robot failures; over DDS robots fail for real, so run it with "
            "`twtlkit simulate`");
      fleet::dds::Participant participant(po);
      fleet::dds::LinkOptions lo;
      lo.scenario_sha256 = sha;
      lo.robot_timeout = millis(cf->robot_timeout);
      lo.startup_timeout = millis(cf->startup_timeout);
      lo.episode_period = millis(cf->episode_period);
      lo.robot_identities = identities;
      fleet::dds::RobotLink link(participant,
                                 fleet::Expectations{cf->dds.fleet, setup.robot_names, setup.task_names, {}},
                                 lo, [&log](const std::string& line) { log(line.substr(line.find(':') + 2)); });
      try {
        link.admit_robots();
        log("all " + std::to_string(setup.robot_names.size()) + " robots accepted; running");
        fleet::CaseOneResult result = fleet::run_case_one(
            setup, options,
            [&](const fleet::SimulationOptions& so, const fleet::EpisodeCallback& cb,
                const fleet::CertificateSink& sink) {
              // Robot processes that die are re-planned around (Remark 3, alloc::replan).
              return fleet::run_loop(setup, so, solver, link,
                                     fleet::stochastic_replanner(replan_options), cb, sink);
            });
        link.finish(result.stopped.empty(), result.stopped);
        const fleet::dds::LinkCounters c = link.counters();
        result.ignored_messages = {{"duplicate", c.duplicates},
                                   {"stale episode", c.stale},
                                   {"from an unaccepted sender", c.foreign}};
        for (std::size_t r = 0; r < fleet::kRejectReasons; ++r)
          result.ignored_messages.emplace_back(
              std::string("rejected: ") +
                  fleet::reject_reason_name(static_cast<fleet::RejectReason>(r)),
              c.rejected.by_reason[r]);
        log(fmt::format("finished; messages ignored: {} duplicate, {} stale, {} from unaccepted "
                        "senders; {} assignments resent; {} rejected; {} claims refused",
                        c.duplicates, c.stale, c.foreign, c.resent_assignments, c.rejected.total(), c.refusals));
        return result;
      } catch (const std::exception& e) {
        link.finish(false, e.what());
        throw;
      }
    };
    context.exit_code = run_simulate(*req, std::cout, std::cerr);
  });
}

// ================================================================ robot

struct RobotFlags {
  DdsFlags dds;
  std::string scenario;
  std::vector<std::string> ids;
  std::optional<std::uint64_t> seed;
  double coordinator_timeout = 120;
  std::string state_dir;  ///< checkpoints DIR/<robot id>.state (issue 11)
};

/// The checkpoint file of robot `id` in `dir`.
std::filesystem::path state_file(const std::string& dir, const std::string& id) {
  return std::filesystem::path(dir) / (id + ".state");
}

int run_robots(const RobotFlags& f) {
  std::string error;
  const std::optional<std::string> text = read_text(f.scenario, error);
  if (!text) {
    std::cerr << "error: " << error << "\n";
    return 2;
  }
  const std::string file = f.scenario == "-" ? "<stdin>" : f.scenario;
  mdp::ScenarioReadResult read = mdp::read_scenario(*text, file);
  if (!read.scenario) {
    std::cerr << logic::render(read.diagnostics);
    return 1;
  }
  const mdp::Scenario& scenario = *read.scenario;
  std::vector<std::string> all;
  for (const mdp::Robot& r : scenario.robots) all.push_back(r.id);
  // The hosted robots, in scenario order; an id the scenario does not have is refused here
  // (the coordinator would refuse it too).
  std::vector<std::size_t> hosted;
  for (const std::string& id : f.ids) {
    const auto it = std::find(all.begin(), all.end(), id);
    if (it == all.end()) {
      std::cerr << "twtlkit robot: refused: robot '" << id << "' is not a robot of scenario '"
                << scenario.name << "' (" << file << "; robots: " << joined(all) << ")\n";
      return 1;
    }
    const std::size_t index = static_cast<std::size_t>(it - all.begin());
    if (std::find(hosted.begin(), hosted.end(), index) != hosted.end()) {
      std::cerr << "error: --id " << id << " is given twice\n";
      return 2;
    }
    hosted.push_back(index);
  }
  std::sort(hosted.begin(), hosted.end());
  const fleet::dds::FleetMember member{false, all[hosted.front()]};
  const auto po = participant_options(f.dds, "twtlkit robot " + joined(f.ids, " "), 64, error, member);
  if (!po) {
    std::cerr << "error: " << error << "\n";
    return 2;
  }
  for (std::size_t i : hosted)
    if (!check_security(f.dds, {false, all[i]}, "robot " + all[i])) return 2;
  say_security(f.dds, "twtlkit robot " + joined(f.ids, " ") + ": ");
  // Models of the hosted robots only (their types' products, policies and static bounds).
  mdp::Scenario mine = scenario;
  mine.robots.clear();
  mine.failures.clear();
  for (std::size_t i : hosted) mine.robots.push_back(scenario.robots[i]);
  fleet::SimulationSetup setup;
  try {
    setup = fleet::build_setup(mine);
  } catch (const std::exception& e) {
    std::cerr << "error: " << file << ": " << e.what() << "\n";
    return 1;
  }
  std::vector<std::string> tasks;
  for (const mdp::Task& t : scenario.tasks) tasks.push_back(t.name);
  const fleet::Expectations expect{f.dds.fleet, all, tasks, {}};
  std::vector<fleet::RobotNode> nodes;
  for (std::size_t j = 0; j < hosted.size(); ++j)
    nodes.emplace_back(static_cast<std::uint32_t>(hosted[j]), all[hosted[j]], setup.models[j], setup.starts[j]);
  fleet::dds::RobotOptions ro;
  ro.scenario_sha256 = verify::sha256_hex(*text);
  ro.seed = f.seed;
  ro.coordinator_timeout = millis(f.coordinator_timeout);
  std::vector<fleet::dds::RobotReport> reports(nodes.size());
  const fleet::dds::LogSink log = stderr_log("twtlkit ");
  // Checkpoints: every hosted robot's file is read (and refused when corrupted or foreign) before
  // anything goes on the network; a checkpoint of the run the coordinator announces is resumed.
  std::vector<std::optional<fleet::RobotCheckpoint>> saved(nodes.size());
  std::vector<fleet::dds::RobotOptions> robot_options(nodes.size(), ro);
  if (!f.state_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(f.state_dir, ec);
    if (ec) {
      std::cerr << "error: " << f.state_dir << ": cannot create directory: " << ec.message()
                << "\n";
      return 2;
    }
    for (std::size_t j = 0; j < nodes.size(); ++j) {
      const std::string path = state_file(f.state_dir, nodes[j].id()).string();
      if (!std::filesystem::exists(path)) continue;
      const std::optional<std::string> bytes = read_text(path, error);
      if (!bytes) {
        std::cerr << "error: " << error << "\n";
        return 1;
      }
      fleet::CheckpointRead r = fleet::decode_checkpoint(*bytes, nodes[j].id(), ro.scenario_sha256);
      if (!r.checkpoint) {
        std::cerr << "error: " << path << ": checkpoint refused: " << r.error << "\n";
        return 1;
      }
      saved[j] = std::move(r.checkpoint);
    }
    for (std::size_t j = 0; j < nodes.size(); ++j) {
      robot_options[j].resume =
          [&saved, &log, j,
           id = nodes[j].id()](const std::string& run_id) -> std::optional<fleet::RobotCheckpoint> {
        std::optional<fleet::RobotCheckpoint> c = std::move(saved[j]);
        saved[j].reset();  // used once: a later run starts fresh
        if (c && c->run_id != run_id) {
          log("robot " + id + ": its checkpoint is of run " + c->run_id +
              ", the coordinator runs " + run_id + ": starting this run fresh");
          return std::nullopt;
        }
        return c;
      };
      robot_options[j].checkpoint = [path = state_file(f.state_dir, nodes[j].id()).string()](
                                        const fleet::RobotCheckpoint& c) {
        std::string why;
        if (!write_durable(path, fleet::encode_checkpoint(c), why)) throw std::runtime_error(why);
      };
    }
  }
  try {
    // One participant for all hosted robots; secured, one per robot, each with its own identity
    // (the coordinator accepts a robot's messages only from the participant authenticated as it).
    std::vector<std::unique_ptr<fleet::dds::Participant>> participants;
    participants.push_back(std::make_unique<fleet::dds::Participant>(*po));
    if (!f.dds.security.empty())
      for (std::size_t j = 1; j < nodes.size(); ++j) {
        std::string unused;
        participants.push_back(std::make_unique<fleet::dds::Participant>(*participant_options(
            f.dds, "twtlkit robot " + nodes[j].id(), 64, unused, {false, nodes[j].id()})));
      }
    std::vector<std::thread> threads;
    for (std::size_t j = 0; j < nodes.size(); ++j)
      threads.emplace_back([&, j] {
        try {
          fleet::dds::Participant& participant = *participants[std::min(j, participants.size() - 1)];
          reports[j] = fleet::dds::run_robot(participant, nodes[j], expect, robot_options[j], log);
        } catch (const std::exception& e) {
          reports[j].exit = fleet::dds::RobotExit::Aborted;
          reports[j].detail = e.what();
        }
      });
    for (auto& t : threads) t.join();
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  int rc = 0;
  for (std::size_t j = 0; j < nodes.size(); ++j) {
    const fleet::dds::RobotReport& r = reports[j];
    log(fmt::format(
        "robot {}: {} ({}); {} runs, {} episodes{}, {} retries, {} stale assignments, {} rejected",
        nodes[j].id(), fleet::dds::robot_exit_name(r.exit), r.detail, r.runs, r.episodes,
        r.resumed ? fmt::format(" (resumed after episode {})", r.resumed_from) : std::string(),
        r.retries, r.duplicates, r.rejected.total()));
    if (r.exit != fleet::dds::RobotExit::Finished) rc = 1;
  }
  return rc;
}

void register_robot(CLI::App& app, Context& context) {
  auto* cmd = app.add_subcommand(
      "robot",
      "Run robots of a scenario (paper Alg. 2) over DDS for a `twtlkit coordinator`; one process "
      "may host several");
  auto f = std::make_shared<RobotFlags>();
  cmd->add_option("SCENARIO", f->scenario, "scenario YAML file ('-' = stdin)")->required();
  cmd->add_option("--id", f->ids, "robot id(s) of the scenario to run (--id r1 r2 or --id r1 --id r2)")
      ->required()
      ->expected(1, 1 << 20);
  add_dds_options(cmd, f->dds, false);
  cmd->add_option("--seed", f->seed,
                  "refuse a run whose seed differs (the coordinator's run parameters carry the seed)");
  cmd->add_option("--coordinator-timeout", f->coordinator_timeout,
                  "seconds without a word from the coordinator before giving up")
      ->check(CLI::Range(0.1, 86400.0))
      ->capture_default_str();
  cmd->add_option(
      "--state-dir", f->state_dir,
      "directory of the robots' checkpoints (<id>.state, written atomically after every "
      "episode); a robot started again with it resumes its run where it left off");
  cmd->callback([&context, f] { context.exit_code = run_robots(*f); });
}

// ================================================================ fleet

struct FleetFlags {
  DdsFlags dds;
  std::size_t robots_per_process = 1;
  double robot_timeout = 30;
  double startup_timeout = 60;
  double watchdog = 3600;
  std::string state_dir;
};

int run_fleet(const SimulateRequest& req, const RunFlags& run, FleetFlags f) {
  mdp::ScenarioReadResult read = mdp::read_scenario(req.scenario_text, req.scenario_file);
  if (!read.scenario) {
    std::cerr << logic::render(read.diagnostics);
    return 1;
  }
  if (f.dds.fleet.empty()) f.dds.fleet = "fleet_" + std::to_string(getpid());
  std::string error;
  if (!participant_options(f.dds, "", 0, error)) {
    std::cerr << "error: " << error << "\n";
    return 2;
  }
  const std::vector<mdp::Robot>& robots = read.scenario->robots;
  const std::size_t k = std::max<std::size_t>(1, f.robots_per_process);
  // Every process's files are checked before any starts: one clear error instead of a child's.
  if (!check_security(f.dds, {true, {}}, "the coordinator")) return 2;
  for (const mdp::Robot& r : robots)
    if (!check_security(f.dds, {false, r.id}, "robot " + r.id)) return 2;
  say_security(f.dds, "twtlkit fleet: ");
  // Logs: OUT/logs/ (a scratch directory without --out).
  std::filesystem::path logs = req.out_dir.empty()
                                   ? std::filesystem::temp_directory_path() / ("twtlkit-" + f.dds.fleet)
                                   : std::filesystem::path(req.out_dir) / "logs";
  std::error_code ec;
  std::filesystem::create_directories(logs, ec);
  if (ec) {
    std::cerr << "error: " << logs.string() << ": cannot create directory: " << ec.message() << "\n";
    return 2;
  }
  // Children read the scenario from a file: stdin is copied once.
  std::string scenario = run.scenario;
  if (scenario == "-") {
    scenario = (logs / "scenario.yaml").string();
    if (!write_text(scenario, req.scenario_text, true, error)) {
      std::cerr << "error: " << error << "\n";
      return 2;
    }
  }
  const std::string self = self_executable();
  std::vector<std::string> dds{"--fleet", f.dds.fleet, "--domain", std::to_string(f.dds.domain)};
  if (!f.dds.peers.empty()) dds.insert(dds.end(), {"--peers", f.dds.peers});
  if (!f.dds.profile.empty()) dds.insert(dds.end(), {"--dds-profile", f.dds.profile});
  if (!f.dds.security.empty()) dds.insert(dds.end(), {"--security", f.dds.security});

  std::vector<std::string> coordinator{self, "coordinator", scenario,
                                       "--episodes", std::to_string(req.episodes),
                                       "--iterations", std::to_string(req.iterations),
                                       "--bounds", run.bounds, "--confidence", run.confidence,
                                       "--adaptive-rule", run.adaptive_rule,
                                       "--solver", run.solver, "--seed", std::to_string(req.seed),
                                       "--format", req.format,
                                       "--robot-timeout", fmt::format("{}", f.robot_timeout),
                                       "--startup-timeout", fmt::format("{}", f.startup_timeout)};
  coordinator.insert(coordinator.end(), dds.begin(), dds.end());
  if (!req.out_dir.empty()) coordinator.insert(coordinator.end(), {"--out", req.out_dir});
  if (!run.certificates.empty()) coordinator.insert(coordinator.end(), {"--certificates", run.certificates});
  if (req.force) coordinator.push_back("--force");

  std::vector<Child> children;
  Child boss;
  boss.name = "coordinator";
  boss.log = (logs / "coordinator.log").string();
  boss.log_stderr_only = true;  // its results are ours: stdout passes through
  children.push_back(boss);
  if (!spawn(children.back(), coordinator, error)) {
    std::cerr << "error: " << error << "\n";
    return 1;
  }
  for (std::size_t first = 0; first < robots.size(); first += k) {
    std::vector<std::string> argv{self, "robot", scenario, "--seed", std::to_string(req.seed),
                                  "--coordinator-timeout",
                                  fmt::format("{}", f.startup_timeout + f.robot_timeout + 30)};
    argv.insert(argv.end(), dds.begin(), dds.end());
    if (!f.state_dir.empty()) argv.insert(argv.end(), {"--state-dir", f.state_dir});
    argv.push_back("--id");
    std::vector<std::string> ids;
    for (std::size_t i = first; i < std::min(robots.size(), first + k); ++i) ids.push_back(robots[i].id);
    argv.insert(argv.end(), ids.begin(), ids.end());
    const std::string name = "robots " + joined(ids, " ");
    Child child;
    child.name = name;
    child.log = (logs / fmt::format("robots-{:02}.log", first / k)).string();
    children.push_back(child);
    if (!spawn(children.back(), argv, error)) {
      std::cerr << "error: " << error << "\n";
      children.pop_back();
      break;  // the coordinator reports the missing robots after its start-up timeout
    }
  }
  std::cerr << "twtlkit fleet: " << f.dds.fleet << " on DDS domain " << f.dds.domain << ": coordinator and "
            << children.size() - 1 << " robot process(es) started, logs in " << logs.string() << "\n";
  supervise(children, std::chrono::steady_clock::now() + millis(f.watchdog), 3s, 0, 15s);

  int rc = 0;
  for (const Child& c : children) {
    if (c.killed)
      std::cerr << "twtlkit fleet: watchdog: " << c.name << " (pid " << c.pid << ") was still running and was stopped\n";
    if (c.exit_code != 0) {
      std::cerr << "twtlkit fleet: " << c.name << " exited with " << c.exit_code.value_or(-1) << " (log: " << c.log << ")\n";
      rc = 1;
    }
  }
  const int coordinator_rc = children[0].exit_code.value_or(1);
  return coordinator_rc != 0 && !children[0].killed ? coordinator_rc : rc;
}

void register_fleet(CLI::App& app, Context& context) {
  auto* cmd = app.add_subcommand(
      "fleet",
      "Start a coordinator and robot processes on this machine (as a ROS 2 launch file would) and "
      "run Case 1 over DDS: the same results as simulate");
  auto req = std::make_shared<SimulateRequest>();
  auto flags = std::make_shared<RunFlags>();
  auto f = std::make_shared<FleetFlags>();
  f->dds.fleet.clear();
  add_run_options(cmd, *req, *flags);
  add_dds_options(cmd, f->dds, true);
  cmd->add_option("--robots-per-process", f->robots_per_process, "robots hosted by each robot process")
      ->check(CLI::Range(std::size_t{1}, std::size_t{1024}))
      ->capture_default_str();
  cmd->add_option("--robot-timeout", f->robot_timeout, "passed to the coordinator")
      ->check(CLI::Range(0.1, 86400.0))
      ->capture_default_str();
  cmd->add_option("--startup-timeout", f->startup_timeout, "passed to the coordinator")
      ->check(CLI::Range(0.1, 86400.0))
      ->capture_default_str();
  cmd->add_option("--state-dir", f->state_dir, "passed to the robot processes (their checkpoints)");
  cmd->add_option("--watchdog", f->watchdog,
                  "seconds after which every process still running is stopped (SIGTERM, then SIGKILL)")
      ->check(CLI::Range(1.0, 7.0 * 86400.0))
      ->capture_default_str();
  cmd->callback([&context, req, flags, f] {
    context.exit_code = complete_request(*req, *flags);
    if (context.exit_code == 0) context.exit_code = run_fleet(*req, *flags, *f);
  });
}

}  // namespace

void register_fleet_commands(CLI::App& app, Context& context) {
  register_coordinator(app, context);
  register_robot(app, context);
  register_fleet(app, context);
}

}  // namespace twtlkit::cli
