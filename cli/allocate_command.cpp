// twtlkit allocate INSTANCE.json [--mode stochastic|deterministic|global] [--solver interior-point|ipopt]
//                  [--gap G] [--time-limit S] [--cert FILE] [--force] [--format table|json]
// Solves the allocation problem (3)/(4) of the paper (§4.1) for an instance file (alloc/instance_io.hpp)
// and prints the allocation; every reported allocation was checked exactly (rationals).
// JSON output: {"status": "optimal"|"feasible"|"infeasible"|"unknown", "mode", "objective",
//   "upper_bound": num|null, "gap": num|null, "allocation": [[…]], "task_probability": […],
//   "task_margin_lower": […], "solve_seconds", "nodes", "start": which start won (stochastic/global:
//   uniform, uniform-central, warm, greedy, relaxation, zero-one, branch-and-bound) | null,
//   "zero_one_objective": the 0–1 start's objective | null, "zero_one_proven": bool,
//   "starts": [{"start", "objective" (best certified point of that start) | null, "seconds"}], "message",
//   "infeasibility": {…} (when infeasible)}. In stochastic mode "upper_bound" is the global mode's
//   root relaxation bound (an LP bound, Clp tolerance ~1e-9), so "gap" shows how far the answer can be.
// "unknown" = no feasible point found within the limits and infeasibility not proven.
// Exit: 0 allocation found, 1 infeasible / unknown / an invalid instance (including well-formed
// JSON that is not an object or misses a field), 2 bad usage or not JSON / unreadable file.
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include <fmt/format.h>

#include "commands.hpp"
#include "io.hpp"
#include "progress.hpp"
#include "twtlkit/alloc/certificate.hpp"
#include "twtlkit/alloc/instance_io.hpp"
#include "twtlkit/alloc/solve.hpp"
#include "twtlkit/verify/probability_text.hpp"
#include "twtlkit/verify/sha256.hpp"

namespace twtlkit::cli {

namespace {

struct AllocateArgs {
  std::string instance;
  std::string mode = "stochastic";
  std::string solver = "interior-point";
  double gap = 1e-6;
  double time_limit = 60.0;
  std::string cert;
  bool force = false;
  std::string format = "table";
};

/// Probabilities and margins are lower bounds (or float estimates of ones): printed with 17
/// significant digits (JSON) or 15 (table), rounded down (issue 13 §5).
nlohmann::ordered_json lower_numbers(const std::vector<double>& xs) {
  auto out = nlohmann::ordered_json::array();
  for (const double x : xs) out.push_back(json_number_text(verify::probability_text(x, verify::Rounding::Down)));
  return out;
}

std::string lower_text(double x) { return verify::probability_text(x, verify::Rounding::Down, 15); }

nlohmann::ordered_json result_json(const alloc::AllocationProblem& p, const alloc::AllocationResult& r) {
  nlohmann::ordered_json j;
  j["status"] = alloc::to_string(r.status);
  j["mode"] = alloc::to_string(r.mode);
  const bool has = !r.allocation.p.empty();
  j["objective"] = has ? nlohmann::ordered_json(r.objective) : nlohmann::ordered_json(nullptr);
  j["upper_bound"] = r.upper_bound ? nlohmann::ordered_json(*r.upper_bound) : nlohmann::ordered_json(nullptr);
  j["gap"] = r.gap ? nlohmann::ordered_json(*r.gap) : nlohmann::ordered_json(nullptr);
  auto& rows = j["allocation"] = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < r.allocation.robots && has; ++i) {
    auto row = nlohmann::ordered_json::array();
    for (std::size_t k = 0; k < r.allocation.columns; ++k) row.push_back(r.allocation.at(i, k));
    rows.push_back(row);
  }
  j["task_probability"] = lower_numbers(r.task_probability);
  j["task_margin_lower"] = lower_numbers(r.task_margin);
  j["solve_seconds"] = r.solve_seconds;
  j["nodes"] = r.nodes;
  j["start"] = r.start ? nlohmann::ordered_json(alloc::to_string(*r.start)) : nlohmann::ordered_json(nullptr);
  j["zero_one_objective"] =
      r.zero_one_objective ? nlohmann::ordered_json(*r.zero_one_objective) : nlohmann::ordered_json(nullptr);
  j["zero_one_proven"] = r.zero_one_proven;
  auto& starts = j["starts"] = nlohmann::ordered_json::array();
  for (const auto& st : r.starts)
    starts.push_back({{"start", alloc::to_string(st.kind)},
                      {"objective", st.objective ? nlohmann::ordered_json(*st.objective) : nlohmann::ordered_json(nullptr)},
                      {"seconds", st.seconds}});
  j["message"] = r.message;
  if (r.status == alloc::SolveStatus::Infeasible) {
    auto& inf = j["infeasibility"];
    inf["unreachable"] = nlohmann::ordered_json::array();
    for (auto t : r.infeasibility.unreachable) inf["unreachable"].push_back(p.tasks[t.index()].name);
    inf["max_probability"] = lower_numbers(r.infeasibility.max_probability);
    inf["jointly_infeasible"] = r.infeasibility.jointly_infeasible;
  }
  return j;
}

void print_table(const alloc::AllocationProblem& p, const alloc::AllocationResult& r) {
  std::cout << "instance " << p.name << ": " << p.num_robots() << " robots, " << p.num_tasks() << " tasks, mode "
            << alloc::to_string(r.mode) << "\n";
  std::cout << "status " << alloc::to_string(r.status) << "  (" << r.message << ")\n";
  if (r.status == alloc::SolveStatus::Infeasible) {
    for (std::size_t k = 0; k < p.num_tasks(); ++k) {
      const bool bad = std::find(r.infeasibility.unreachable.begin(), r.infeasibility.unreachable.end(),
                                 alloc::TaskId(static_cast<std::uint32_t>(k))) != r.infeasibility.unreachable.end();
      std::cout << "  task " << p.tasks[k].name << ": threshold " << p.tasks[k].threshold.text
                << ", highest reachable with every robot " << lower_text(r.infeasibility.max_probability[k])
                << (bad ? "  <- cannot be met" : "") << "\n";
    }
    if (r.infeasibility.jointly_infeasible) std::cout << "  the tasks are reachable one by one but not all together\n";
    return;
  }
  if (r.allocation.p.empty()) return;
  std::cout << std::setprecision(10) << "objective " << r.objective;
  if (r.upper_bound) std::cout << "  upper bound " << *r.upper_bound;
  if (r.gap) std::cout << "  gap " << *r.gap;
  if (r.start) std::cout << "  start " << alloc::to_string(*r.start);
  std::cout << "  (" << std::setprecision(3) << r.solve_seconds * 1e3 << " ms, exact check "
            << (r.exactly_verified ? "passed" : "FAILED") << ")\n";
  // 15 significant digits (rounded down): an entry 1 − 2⁻⁴⁰ is not shown as 1.
  std::cout << std::left << std::setw(16) << "robot";
  for (const auto& t : p.tasks) std::cout << std::setw(19) << t.name;
  std::cout << std::setw(19) << "(own)" << "\n";
  for (std::size_t i = 0; i < p.num_robots(); ++i) {
    std::cout << std::setw(16) << p.robots[i];
    for (std::size_t k = 0; k <= p.num_tasks(); ++k) std::cout << std::setw(19) << lower_text(r.allocation.at(i, k));
    std::cout << "\n";
  }
  for (std::size_t k = 0; k < p.num_tasks(); ++k)
    std::cout << "task " << p.tasks[k].name << ": probability " << lower_text(r.task_probability[k])
              << " >= threshold " << p.tasks[k].threshold.text << " (exact margin >= " << lower_text(r.task_margin[k])
              << ")\n";
}

int run_allocate(const AllocateArgs& a) {
  if (a.format != "json" && a.format != "table") {
    std::cerr << "twtlkit allocate: --format must be json or table\n";
    return 2;
  }
  alloc::SolveOptions options;
  if (a.solver == "ipopt") options.local_solver = alloc::LocalSolver::Ipopt;
  if (a.mode == "stochastic") options.mode = alloc::Mode::Stochastic;
  else if (a.mode == "deterministic") options.mode = alloc::Mode::Deterministic;
  else if (a.mode == "global") options.mode = alloc::Mode::Global;
  else {
    std::cerr << "twtlkit allocate: --mode must be stochastic, deterministic or global\n";
    return 2;
  }
  if (!(a.gap >= 0) || !(a.time_limit > 0)) {
    std::cerr << "twtlkit allocate: --gap must be >= 0 and --time-limit > 0\n";
    return 2;
  }
  options.gap = a.gap;
  options.time_limit = a.time_limit;
  options.starts = alloc::multistart();  // issue 12: never below the 0–1 optimum, gap visible
  std::string error;
  const auto text = read_text(a.instance, error);
  if (!text) {
    std::cerr << "twtlkit allocate: " << error << "\n";
    return 2;
  }
  const auto read = alloc::read_instance(*text, a.instance);
  if (!read.problem) {
    std::cerr << logic::render(read.diagnostics);
    const bool syntax = !read.diagnostics.empty() && read.diagnostics[0].message.rfind("malformed JSON", 0) == 0;
    return syntax ? 2 : 1;
  }
  const auto& p = *read.problem;
  Progress progress("allocate (global)", "nodes");
  if (options.mode == alloc::Mode::Global && progress.enabled())
    options.progress = [&](const alloc::SearchProgress& s) {
      progress.status(fmt::format("{} nodes, incumbent {}, upper bound {:.9g}, {:.1f}/{:.0f} s", s.nodes,
                                  s.incumbent ? fmt::format("{:.9g}", *s.incumbent) : std::string("none"),
                                  s.upper_bound, s.seconds, s.time_limit));
    };
  const alloc::AllocationResult r = alloc::solve_allocation(p, options);
  progress.finish();
  if (!a.cert.empty() && !r.allocation.p.empty()) {
    const std::string cert =
        alloc::write_allocation_certificate(p, r, {a.instance, verify::sha256_hex(*text)});
    if (!write_text(a.cert, cert, a.force, error)) {
      std::cerr << "twtlkit allocate: " << error << "\n";
      return 2;
    }
  } else if (!a.cert.empty()) {
    std::cerr << "twtlkit allocate: no allocation, no certificate written\n";
  }
  if (a.format == "json") std::cout << dump_json(result_json(p, r), 2) << "\n";
  else print_table(p, r);
  return r.allocation.p.empty() ? 1 : 0;
}

}  // namespace

void register_allocate(CLI::App& app, Context& context) {
  auto args = std::make_shared<AllocateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "allocate", "Allocate TWTL tasks to robots (problem (3) with lower bounds); answers are checked exactly.");
  cmd->add_option("instance", args->instance, "instance file (JSON; '-' = stdin)")->required();
  cmd->add_option("--mode", args->mode, "stochastic (default, interior point), deterministic (0-1, Cbc) or global (B&B)");
  cmd->add_option("--solver", args->solver,
                  "local NLP solver of the stochastic and global modes: interior-point (own, default; falls back "
                  "to Ipopt if it does not converge) or ipopt")
      ->check(CLI::IsMember({"interior-point", "ipopt"}));
  cmd->add_option("--gap", args->gap, "global mode: relative gap to stop at (default 1e-6)");
  cmd->add_option("--time-limit", args->time_limit, "seconds (default 60)");
  cmd->add_option("--cert", args->cert, "write an allocation certificate (JSON) to this file");
  cmd->add_flag("--force", args->force, "overwrite an existing --cert file");
  cmd->add_option("--format", args->format, "table (default) or json");
  cmd->callback([args, &context] { context.exit_code = run_allocate(*args); });
}

}  // namespace twtlkit::cli
