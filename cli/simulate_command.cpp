// twtlkit simulate SCENARIO — the bi-level loop (paper Alg. 2 + Alg. 3) as in §5 Case 1: E episodes
// × M iterations with static and/or adaptive lower bounds; prints per task the satisfaction rate
// (mean ± std over iterations) against P_k and the reward per episode; with --out writes CSV files,
// SVG figures (Fig. 4a/4b, Fig. 5a; Fig. 5b with Case 2) and a text summary. With --certificates
// every=K also OUT/certificates/: static-bounds.json, the bound certificate of every static bound
// the run can use (every robot × task × start cell, as `twtlkit bound --from all --policy pi-eps`),
// and the allocation certificate of every K-th episode, whose static lower bounds cite it, so
// `twtlkit audit` checks every lower bound of an episode (adaptive ones from their counts).
// Exit: 0 ok, 1 bad scenario / infeasible allocation, 2 bad usage or existing output files.
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <regex>
#include <iostream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>

#include "commands.hpp"
#include "io.hpp"
#include "plot_svg.hpp"
#include "progress.hpp"
#include "twtlkit/alloc/certificate.hpp"
#include "twtlkit/fleet/case_study.hpp"
#include "twtlkit/mdp/scenario_yaml.hpp"
#include "twtlkit/verify/probability_text.hpp"
#include "twtlkit/verify/sha256.hpp"

namespace twtlkit::cli {

namespace {

/// The run's bound certificate of the static bounds, beside the episode certificates (which cite it
/// by this path, relative to themselves).
constexpr const char* kStaticBoundsFile = "static-bounds.json";

std::vector<std::string> output_files(const SimulateRequest& r) {
  std::vector<std::string> files{"rates.csv",        "rewards.csv",       "shares.csv",
                                 "summary.txt",      "fig4a_rates.svg",   "fig5a_rewards.svg"};
  if (std::find(r.bounds.begin(), r.bounds.end(), fleet::BoundKind::Adaptive) != r.bounds.end())
    files.push_back("fig4b_adaptive_first_vs_all.svg");
  if (r.case_two) {
    files.push_back("case2_allocation_time.csv");
    files.push_back("fig5b_allocation_time.svg");
  }
  return files;
}

std::string join(const std::filesystem::path& dir, const std::string& name) {
  return (dir / name).string();
}

const fleet::RunSummary* find_run(const fleet::CaseOneResult& r, fleet::BoundKind kind) {
  for (const auto& run : r.runs)
    if (run.bounds == kind) return &run;
  return nullptr;
}

std::string fig4a(const fleet::CaseOneResult& r) {
  BarChart c;
  c.title = fmt::format("Task satisfaction rates ({} episodes, {} iterations)", r.episodes,
                        r.iterations);
  c.y_label = "satisfaction rate";
  c.categories = r.task_names;
  for (const auto& run : r.runs) {
    BarSeries s;
    s.name = run.bounds == fleet::BoundKind::Adaptive ? "Adaptive lower bound" : "Static lower bound";
    for (const auto& t : run.tasks) {
      s.values.push_back(t.rate_mean);
      s.errors.push_back(t.rate_std);
    }
    c.series.push_back(std::move(s));
  }
  if (!r.runs.empty())
    for (const auto& t : r.runs.front().tasks) c.thresholds.emplace_back(t.threshold);
  c.y_max = 1.0;
  return render_bar_chart(c);
}

std::string fig4b(const fleet::RunSummary& run, const fleet::CaseOneResult& r) {
  BarChart c;
  c.title = "Task satisfaction rates (adaptive)";
  c.y_label = "satisfaction rate";
  c.categories = r.task_names;
  BarSeries first{fmt::format("First {} episodes", r.early_episodes), {}, {}};
  BarSeries all{fmt::format("{} episodes", r.episodes), {}, {}};
  for (const auto& t : run.tasks) {
    first.values.push_back(t.early_mean);
    first.errors.push_back(t.early_std);
    all.values.push_back(t.rate_mean);
    all.errors.push_back(t.rate_std);
    c.thresholds.emplace_back(t.threshold);
  }
  c.series = {first, all};
  c.y_max = 1.0;
  return render_bar_chart(c);
}

std::string fig5a(const fleet::CaseOneResult& r) {
  LineChart c;
  c.title = "Total reward of all robots per episode (mean over iterations)";
  c.x_label = "episode";
  c.y_label = "reward";
  // A moving average over 20 episodes keeps the curves readable, as in Fig. 5a.
  const std::size_t window = std::min<std::size_t>(20, std::max<std::size_t>(1, r.episodes / 10));
  for (const auto& run : r.runs) {
    LineSeries s;
    s.name = std::string(fleet::bound_kind_name(run.bounds)) + " bounds";
    double acc = 0;
    for (std::size_t e = 0; e < run.reward_curve.size(); ++e) {
      acc += run.reward_curve[e];
      if (e >= window) acc -= run.reward_curve[e - window];
      const std::size_t n = std::min(e + 1, window);
      s.x.push_back(static_cast<double>(e));
      s.y.push_back(acc / static_cast<double>(n));
    }
    c.series.push_back(std::move(s));
  }
  return render_line_chart(c);
}

std::string fig5b(const std::vector<fleet::CaseTwoPoint>& points) {
  LineChart c;
  c.title = "Allocation time per episode (adaptive bounds)";
  c.x_label = "number of robots";
  c.y_label = "seconds (mean over episodes)";
  LineSeries s{"wall", {}, {}, true};
  LineSeries cpu{"CPU", {}, {}, true};
  for (const auto& p : points) {
    s.x.push_back(static_cast<double>(p.robots));
    s.y.push_back(p.allocation_seconds_mean);
    cpu.x.push_back(static_cast<double>(p.robots));
    cpu.y.push_back(p.allocation_cpu_seconds_mean);
  }
  c.series.push_back(std::move(s));
  c.series.push_back(std::move(cpu));
  c.y_min = 0.0;
  return render_line_chart(c);
}

nlohmann::json summary_json(const fleet::CaseOneResult& r) {
  nlohmann::json j;
  j["runs"] = nlohmann::json::array();
  for (const auto& run : r.runs) {
    nlohmann::json jr;
    jr["bounds"] = fleet::bound_kind_name(run.bounds);
    jr["tasks"] = nlohmann::json::array();
    for (const auto& t : run.tasks)
      jr["tasks"].push_back({{"name", t.name},
                             {"threshold", t.threshold},
                             {"rate_mean", t.rate_mean},
                             {"rate_std", t.rate_std}});
    jr["reward_per_episode_mean"] = run.reward_per_episode_mean;
    j["runs"].push_back(std::move(jr));
  }
  j["allocation_seconds_mean"] = r.allocation_seconds_mean;
  j["wall_seconds"] = r.wall_seconds;
  // What happened to the robots and the messages (issue 11): failures, restarts, re-plans with
  // their residual thresholds, messages ignored or rejected by reason, the stop.
  auto robot = [&](fleet::RobotId i) { return r.robot_names.at(i.index()); };
  nlohmann::json failures = nlohmann::json::array(), restarts = nlohmann::json::array(),
                 replans = nlohmann::json::array();
  for (const auto& run : r.runs)
    for (const fleet::IterationEvents& ev : run.events) {
      const char* bounds = fleet::bound_kind_name(run.bounds);
      for (const fleet::FailureRecord& f : ev.failures)
        failures.push_back({{"bounds", bounds},
                            {"iteration", ev.iteration},
                            {"robot", robot(f.robot)},
                            {"episode", f.episode},
                            {"cause", f.cause}});
      for (const fleet::RestartRecord& x : ev.restarts)
        restarts.push_back({{"bounds", bounds},
                            {"iteration", ev.iteration},
                            {"robot", robot(x.robot)},
                            {"episode", x.episode},
                            {"detail", x.detail}});
      for (const fleet::ReplanRecord& p : ev.replans) {
        nlohmann::json failed = nlohmann::json::array(), affected = nlohmann::json::array(),
                       residual = nlohmann::json::object();
        for (fleet::RobotId i : p.failed) failed.push_back(robot(i));
        for (fleet::TaskId k : p.affected) affected.push_back(r.task_names.at(k.index()));
        for (std::size_t k = 0; k < p.residual_thresholds.size(); ++k)
          residual[r.task_names.at(k)] = p.residual_thresholds[k];
        replans.push_back({{"bounds", bounds},
                           {"iteration", ev.iteration},
                           {"episode", p.episode},
                           {"failed", failed},
                           {"affected_tasks", affected},
                           {"residual_thresholds", residual},
                           {"feasible", p.feasible},
                           {"executed", p.executed},
                           {"message", p.message}});
      }
    }
  j["failures"] = failures;
  j["restarts"] = restarts;
  j["replans"] = replans;
  nlohmann::json ignored = nlohmann::json::object();
  for (const auto& [reason, count] : r.ignored_messages) ignored[reason] = count;
  j["messages_ignored"] = ignored;
  if (!r.stopped.empty()) j["stopped"] = r.stopped;
  return j;
}

std::string table_text(const fleet::CaseOneResult& r) {
  const fleet::RunSummary* st = find_run(r, fleet::BoundKind::Static);
  const fleet::RunSummary* ad = find_run(r, fleet::BoundKind::Adaptive);
  // Rates with 15 significant digits rounded down (issue 13 §5: 1 − 10⁻¹⁰ is not shown as 1),
  // thresholds as the scenario gives them (the shortest decimal of the double read from it).
  std::string out = fmt::format("{:<10} {:>9}  {:>28}  {:>28}\n", "task", "threshold",
                                "static rate", "adaptive rate");
  for (std::size_t k = 0; k < r.task_names.size(); ++k) {
    auto cell = [&](const fleet::RunSummary* run) {
      if (!run) return fmt::format("{:>28}", "-");
      const auto& t = run->tasks[k];
      return fmt::format("{:>17} ± {:<8.4f}", verify::probability_text(t.rate_mean, verify::Rounding::Down, 15),
                         t.rate_std);
    };
    out += fmt::format("{:<10} {:>9}  {}  {}\n", r.task_names[k],
                       (st ? st : ad)->tasks[k].threshold, cell(st), cell(ad));
  }
  out += fmt::format("{:<10} {:>9}  {:>28}  {:>28}\n", "reward/ep", "",
                     st ? fmt::format("{:.3f}", st->reward_per_episode_mean) : "-",
                     ad ? fmt::format("{:.3f}", ad->reward_per_episode_mean) : "-");
  return out;
}

}  // namespace

int run_simulate(const SimulateRequest& req, std::ostream& out, std::ostream& err) {
  if (req.bounds.empty()) {
    err << "error: --bounds must be adaptive, static or both\n";
    return 2;
  }
  if (req.episodes == 0 || req.iterations == 0) {
    err << "error: --episodes and --iterations must be at least 1\n";
    return 2;
  }
  if (req.certificates_every > 0 && req.out_dir.empty()) {
    err << "error: --certificates needs --out DIR\n";
    return 2;
  }
  // Refuse before a long run, not after it.
  const std::filesystem::path dir(req.out_dir);
  if (!req.out_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) {
      err << "error: " << req.out_dir << ": cannot create directory: " << ec.message() << "\n";
      return 2;
    }
    if (!req.force) {
      for (const std::string& f : output_files(req))
        if (std::filesystem::exists(dir / f)) {
          err << "error: " << join(dir, f) << " exists; pass --force to replace it\n";
          return 2;
        }
      if (req.certificates_every > 0 && std::filesystem::exists(dir / "certificates")) {
        err << "error: " << join(dir, "certificates") << " exists; pass --force to replace it\n";
        return 2;
      }
    } else if (req.certificates_every > 0 && std::filesystem::is_directory(dir / "certificates")) {
      // --force replaces an earlier run's certificates: remove the files this command writes (a
      // longer earlier run would otherwise leave episode certificates citing a stale
      // static-bounds.json); anything else in the folder is left alone.
      static const std::regex ours(R"((static|adaptive)-it\d+-ep\d+\.json|static-bounds\.json)");
      std::error_code ec;
      for (const auto& entry : std::filesystem::directory_iterator(dir / "certificates", ec))
        if (entry.is_regular_file() && std::regex_match(entry.path().filename().string(), ours))
          std::filesystem::remove(entry.path(), ec);
    }
  }

  mdp::ScenarioReadResult read = mdp::read_scenario(req.scenario_text, req.scenario_file);
  if (!read.scenario) {
    err << logic::render(read.diagnostics);
    return 1;
  }
  const mdp::Scenario& scenario = *read.scenario;

  fleet::CaseOneOptions o;
  o.episodes = req.episodes;
  o.iterations = req.iterations;
  o.bounds = req.bounds;
  o.seed = req.seed;
  o.threads = std::max(1u, req.threads);
  alloc::SolveOptions solve_options;
  solve_options.local_solver = req.solver;
  o.agent.confidence.method = req.confidence;
  o.agent.confidence.rule = req.adaptive_rule;
  o.certificate_every = req.certificates_every;
  std::uint64_t certificates_written = 0;
  std::string certificate_error;
  fleet::SetupOptions setup_options;
  if (req.certificates_every > 0) {
    // One bound certificate of the static bounds for the whole run (fleet::build_setup writes it
    // from the very numbers the loop uses); every episode certificate cites it.
    setup_options.bound_certificate_source = verify::CertificateSource{
        "scenario", req.scenario_file, verify::sha256_hex(req.scenario_text)};
    std::error_code ec;
    std::filesystem::create_directories(dir / "certificates", ec);
    if (ec) {
      err << "error: " << join(dir, "certificates") << ": cannot create directory: " << ec.message()
          << "\n";
      return 2;
    }
    const alloc::CertificateContext scenario_source{req.scenario_file, verify::sha256_hex(req.scenario_text),
                                                    alloc::CertificateSourceKind::Scenario};
    o.on_certificate = [&, scenario_source](fleet::BoundKind kind, std::uint64_t it, std::uint64_t e,
                                            const fleet::AllocationDecision& d) {
      const std::string path =
          join(dir / "certificates",
               fmt::format("{}-it{:02}-ep{:05}.json", fleet::bound_kind_name(kind), it, e));
      std::string error;
      if (write_text(path, fleet::decision_certificate(d, scenario_source), req.force, error))
        ++certificates_written;
      else if (certificate_error.empty()) certificate_error = error;
    };
  }
  Progress progress(req.progress_label, "episodes");
  o.progress = [&](std::uint64_t done, std::uint64_t total) { progress.update(done, total); };

  fleet::SimulationSetup setup;
  fleet::CaseOneResult result;
  std::vector<fleet::CaseTwoPoint> case_two;
  try {
    setup = fleet::build_setup(scenario, setup_options);
    if (req.certificates_every > 0) {
      std::string error;
      if (!write_text(join(dir / "certificates", kStaticBoundsFile), setup.bound_certificate,
                      req.force, error)) {
        err << "error: " << error << "\n";
        return 2;
      }
      o.static_certificate = {kStaticBoundsFile, verify::sha256_hex(setup.bound_certificate)};
    }
    const fleet::AllocationSolver solver = fleet::stochastic_solver(solve_options);
    result = req.run_case_one ? req.run_case_one(setup, o, solver)
                              : fleet::run_case_one(setup, o, solver,
                                                    fleet::stochastic_replanner(solve_options));
    if (req.case_two) {
      fleet::CaseTwoOptions c2;
      c2.episodes = req.case_two_episodes;
      c2.seed = req.seed;
      c2.agent = o.agent;
      Progress p2("case 2", "episodes");
      c2.progress = [&](std::uint64_t done, std::uint64_t total) { p2.update(done, total); };
      case_two = fleet::run_case_two(scenario, c2, fleet::stochastic_solver(solve_options));
    }
  } catch (const fleet::CoordinatorError& e) {
    err << "error: " << req.scenario_file << ": " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    err << "error: " << req.scenario_file << ": " << e.what() << "\n";
    return 1;
  }
  if (!certificate_error.empty()) {
    err << "error: " << certificate_error << "\n";
    return 2;
  }
  // A run that stopped (the robots left cannot meet the thresholds): its results so far are still
  // written and printed, and the exit code says it failed.
  const int exit_code = result.stopped.empty() ? 0 : 1;

  std::string summary = fleet::case_one_summary(result);
  if (req.case_two) {
    summary += "\nCase 2 (adaptive bounds, allocation time per episode):\n";
    for (const auto& p : case_two)
      summary += fmt::format("  {:>3} robots: mean {:.3f} ms wall ({:.3f} ms CPU), median {:.3f} ms, max {:.3f} ms\n",
                             p.robots, p.allocation_seconds_mean * 1e3, p.allocation_cpu_seconds_mean * 1e3,
                             p.allocation_seconds_median * 1e3, p.allocation_seconds_max * 1e3);
  }
  if (!req.out_dir.empty()) {
    std::vector<std::pair<std::string, std::string>> files = {
        {"rates.csv", fleet::rates_csv(result)},
        {"rewards.csv", fleet::rewards_csv(result)},
        {"shares.csv", fleet::shares_csv(result)},
        {"summary.txt", summary},
        {"fig4a_rates.svg", fig4a(result)},
        {"fig5a_rewards.svg", fig5a(result)}};
    if (const fleet::RunSummary* ad = find_run(result, fleet::BoundKind::Adaptive))
      files.emplace_back("fig4b_adaptive_first_vs_all.svg", fig4b(*ad, result));
    if (req.case_two) {
      files.emplace_back("case2_allocation_time.csv", fleet::case_two_csv(case_two));
      files.emplace_back("fig5b_allocation_time.svg", fig5b(case_two));
    }
    for (const auto& [name, content] : files) {
      std::string error;
      if (!write_text(join(dir, name), content, req.force, error)) {
        err << "error: " << error << "\n";
        return 2;
      }
    }
  }

  if (req.format == "json") {
    nlohmann::json j = summary_json(result);
    out << j.dump(2) << "\n";
  } else if (req.demo_table) {
    out << table_text(result);
  } else {
    out << summary;
  }
  if (!req.out_dir.empty() && req.format != "json") {
    out << "\nwrote CSV, SVG figures and summary.txt to " << req.out_dir;
    if (certificates_written) out << " (" << certificates_written << " certificates)";
    out << "\n";
  }
  if (exit_code != 0)
    err << "error: " << req.scenario_file << ": the run stopped: " << result.stopped << "\n";
  return exit_code;
}

void add_run_options(CLI::App* cmd, SimulateRequest& req, RunFlags& flags) {
  cmd->add_option("SCENARIO", flags.scenario, "scenario YAML file ('-' = stdin)")->required();
  // Limits keep a typo (or a negative number, which wraps) from exhausting memory.
  cmd->add_option("--episodes", req.episodes, "episodes per iteration (1 to 10^7)")
      ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{10'000'000}))
      ->capture_default_str();
  cmd->add_option("--iterations", req.iterations, "independent iterations (random streams, 1 to 10^4)")
      ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{10'000}))
      ->capture_default_str();
  cmd->add_option("--bounds", flags.bounds, "adaptive | static | both")
      ->check(CLI::IsMember({"adaptive", "static", "both"}))
      ->capture_default_str();
  cmd->add_option("--confidence", flags.confidence,
                  "confidence bound of the adaptive bounds: wilson (eq. 9, approximate coverage) | "
                  "clopper-pearson (exact coverage at each n) | anytime (Clopper-Pearson with alpha "
                  "spent over n, alpha_n = alpha*6/(pi^2 n^2): holds for every n at once, beyond "
                  "the paper)")
      ->check(CLI::IsMember({"wilson", "clopper-pearson", "anytime"}))
      ->capture_default_str();
  cmd->add_option("--adaptive-rule", flags.adaptive_rule,
                  "adaptive bound once n >= N: paper (the confidence bound, Alg. 2 line 37) | max "
                  "(max of the static and the confidence bound: both valid, beyond the paper)")
      ->check(CLI::IsMember({"paper", "max"}))
      ->capture_default_str();
  cmd->add_option("--solver", flags.solver,
                  "local NLP solver of every allocation: interior-point (own, default) | ipopt (serialized: "
                  "MUMPS is not thread-safe; ~20x slower)")
      ->check(CLI::IsMember({"interior-point", "ipopt"}))
      ->capture_default_str();
  cmd->add_option("--seed", req.seed, "random seed")->capture_default_str();
  cmd->add_option("--out", req.out_dir, "directory for CSV, SVG figures and summary.txt");
  cmd->add_option("--certificates", flags.certificates,
                  "every=K: write the allocation certificate of every K-th episode and the bound "
                  "certificate of the static bounds (static-bounds.json) to OUT/certificates/");
  cmd->add_option("--format", req.format, "table | json")
      ->check(CLI::IsMember({"table", "json"}))
      ->capture_default_str();
  cmd->add_flag("--force", req.force, "replace existing output files");
}

int complete_request(SimulateRequest& req, const RunFlags& flags) {
  using fleet::BoundKind;
  req.bounds = flags.bounds == "both"     ? std::vector{BoundKind::Static, BoundKind::Adaptive}
               : flags.bounds == "static" ? std::vector{BoundKind::Static}
                                          : std::vector{BoundKind::Adaptive};
  req.confidence = flags.confidence == "clopper-pearson" ? alloc::ConfidenceMethod::ClopperPearson
                   : flags.confidence == "anytime"       ? alloc::ConfidenceMethod::AnytimeClopperPearson
                                                         : alloc::ConfidenceMethod::Wilson;
  req.adaptive_rule = flags.adaptive_rule == "max" ? fleet::AdaptiveRule::Max : fleet::AdaptiveRule::Paper;
  req.solver = flags.solver == "ipopt" ? alloc::LocalSolver::Ipopt : alloc::LocalSolver::InteriorPoint;
  if (!flags.certificates.empty()) {
    const std::string prefix = "every=";
    std::uint64_t k = 0;
    bool ok = flags.certificates.rfind(prefix, 0) == 0 && flags.certificates.size() > prefix.size();
    if (ok) {
      try {
        std::size_t used = 0;
        k = std::stoull(flags.certificates.substr(prefix.size()), &used);
        ok = used == flags.certificates.size() - prefix.size() && k > 0;
      } catch (const std::exception&) {
        ok = false;
      }
    }
    if (!ok) {
      std::cerr << "error: --certificates expects every=K with K >= 1, got '" << flags.certificates
                << "'\n";
      return 2;
    }
    req.certificates_every = k;
  }
  std::string error;
  const std::optional<std::string> text = read_text(flags.scenario, error);
  if (!text) {
    std::cerr << "error: " << error << "\n";
    return 2;
  }
  req.scenario_text = *text;
  req.scenario_file = flags.scenario;
  return 0;
}

void register_simulate(CLI::App& app, Context& context) {
  auto* cmd = app.add_subcommand(
      "simulate",
      "Run the bi-level loop (paper Alg. 2 + 3, §5 Case 1) on a scenario: satisfaction rates vs "
      "thresholds and rewards, static vs adaptive lower bounds");
  auto req = std::make_shared<SimulateRequest>();
  auto flags = std::make_shared<RunFlags>();
  add_run_options(cmd, *req, *flags);
  cmd->add_option("--threads", req->threads,
                  "worker threads for iterations (results do not depend on it)")
      ->check(CLI::Range(1u, 256u))
      ->capture_default_str();
  cmd->add_flag("--case2", req->case_two, "also run Case 2 (robots duplicated x1..x6)");
  cmd->add_option("--case2-episodes", req->case_two_episodes, "episodes per Case 2 point (1 to 10^6)")
      ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{1'000'000}))
      ->capture_default_str();
  cmd->callback([&context, req, flags] {
    context.exit_code = complete_request(*req, *flags);
    if (context.exit_code == 0) context.exit_code = run_simulate(*req, std::cout, std::cerr);
  });
}

}  // namespace twtlkit::cli
