// twtlkit bound SCENARIO [--robot ID…] [--task NAME…] [--from CELL|all]
//               [--policy pi-eps|robust-optimal] [--cert FILE] [--format table|json]
// Static lower bounds (paper §4.2 A): per robot × task, from the robot's start cell (or a given
// cell, or every cell with --from all), the sound lower bound on Pr(task satisfied within T)
// under π^ε and the robust-optimal value (max over policies of the min over the Assumption-1
// intervals), their difference, the model sizes and the time taken. Without --policy both are
// reported (and certified); --policy restricts to one. Displayed decimals are rounded down.
// Exit: 0 ok, 1 bad scenario, 2 bad usage / unreadable file.
#include <chrono>
#include <cstdint>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "io.hpp"
#include "progress.hpp"
#include "twtlkit/mdp/scenario_yaml.hpp"
#include "twtlkit/verify/certificate.hpp"
#include "twtlkit/verify/probability_text.hpp"
#include "twtlkit/verify/scenario_bounds.hpp"
#include "twtlkit/verify/sha256.hpp"

namespace twtlkit::cli {

namespace {

struct BoundArgs {
  std::string scenario;
  std::vector<std::string> robots;
  std::vector<std::string> tasks;
  std::string from;
  std::string policy;
  std::string pi_eps_on = "normal";  ///< the product π^ε is computed on: normal or relaxed DFA
  std::string cert;
  std::string format = "table";
  bool force = false;
};

struct Row {
  std::size_t robot = 0, task = 0;
  std::vector<mdp::Cell> cells;
  std::shared_ptr<const verify::ScenarioBound> computed;  ///< shared with the rows that reuse it
  std::size_t product_states = 0, product_transitions = 0, dfa_states = 0;
  double ms = 0;
  std::string same_as;  ///< robot whose identical computation this row reuses

  [[nodiscard]] const verify::StaticBound& bound() const { return computed->bound; }
};

int run_bound(const BoundArgs& a) {
  if (a.format != "json" && a.format != "table") {
    std::cerr << "twtlkit bound: --format must be table or json\n";
    return 2;
  }
  std::optional<verify::BoundPolicy> policy;  // nullopt: both
  if (!a.policy.empty()) {
    policy = verify::parse_bound_policy(a.policy);
    if (!policy) {
      std::cerr << "twtlkit bound: --policy must be pi-eps or robust-optimal\n";
      return 2;
    }
  }
  const bool want_pi = !policy || *policy == verify::BoundPolicy::PiEps;
  const bool want_ro = !policy || *policy == verify::BoundPolicy::RobustOptimal;
  const std::optional<verify::PiEpsOn> pi_eps_on = verify::parse_pi_eps_on(a.pi_eps_on);
  if (!pi_eps_on) {
    std::cerr << "twtlkit bound: --pi-eps-on must be normal or relaxed\n";
    return 2;
  }
  std::string error;
  const auto text = read_text(a.scenario, error);
  if (!text) {
    std::cerr << "twtlkit bound: " << error << "\n";
    return 2;
  }
  auto read = mdp::read_scenario(*text, a.scenario);
  if (!read.scenario) {
    std::cerr << logic::render(read.diagnostics);
    return 1;
  }
  const mdp::Scenario& sc = *read.scenario;
  std::vector<std::size_t> robots, tasks;
  for (const auto& id : a.robots) {
    const auto r = mdp::find_robot(sc, id);
    if (!r) {
      std::cerr << "twtlkit bound: no robot '" << id << "' in " << a.scenario << "\n";
      return 2;
    }
    robots.push_back(*r);
  }
  if (robots.empty())
    for (std::size_t r = 0; r < sc.robots.size(); ++r) robots.push_back(r);
  for (const auto& name : a.tasks) {
    const auto t = mdp::find_task(sc, name);
    if (!t) {
      std::cerr << "twtlkit bound: no task '" << name << "' in " << a.scenario << "\n";
      return 2;
    }
    tasks.push_back(*t);
  }
  if (tasks.empty())
    for (std::size_t t = 0; t < sc.tasks.size(); ++t) tasks.push_back(t);
  const bool all_cells = a.from == "all";
  std::optional<mdp::Cell> from_cell;
  if (!a.from.empty() && !all_cells) {
    from_cell = parse_cell(a.from);
    if (!from_cell) {
      std::cerr << "twtlkit bound: --from must be a cell 'row,col' or 'all'\n";
      return 2;
    }
  }
  const auto horizon = static_cast<std::uint32_t>(sc.episode_length);
  // Refuse an output that could not be written before computing, not after (written at the end).
  if (a.cert == "-") {  // the report itself goes to standard output
    std::cerr << "twtlkit bound: --cert - would mix the certificate into the report on standard output; give a file name\n";
    return 2;
  }
  if (!a.cert.empty() && !check_writable(a.cert, a.force, error)) {
    std::cerr << "twtlkit bound: " << error << "\n";
    return 2;
  }

  const auto t_start = std::chrono::steady_clock::now();
  verify::ScenarioModels models(sc);
  std::vector<Row> rows;
  try {
    // Robots whose types share a model (ScenarioModels::model_class), with the same task and
    // start, get the same bound: compute it once and reuse it.
    std::map<std::tuple<std::size_t, std::size_t, std::int32_t, std::int32_t>, std::size_t> computed;
    Progress progress("bound", "robot x task pairs");
    const std::uint64_t pairs = robots.size() * tasks.size();
    progress.update(0, pairs);
    for (std::size_t r : robots) {
      const std::size_t model_class = models.model_class(sc.robots[r].type);
      const auto grid = models.grid(sc.robots[r].type);
      for (std::size_t t : tasks) {
        const mdp::Cell key_cell = all_cells ? mdp::Cell{-1, -1} : (from_cell ? *from_cell : sc.robots[r].start);
        const auto key = std::make_tuple(model_class, t, key_cell.row, key_cell.col);
        if (const auto it = computed.find(key); it != computed.end()) {
          Row copy = rows[it->second];
          copy.same_as = sc.robots[copy.robot].id;
          copy.robot = r;
          copy.ms = 0;
          rows.push_back(std::move(copy));
          progress.update(rows.size(), pairs);
          continue;
        }
        computed.emplace(key, rows.size());
        const auto t0 = std::chrono::steady_clock::now();
        verify::ScenarioBoundRequest request;
        request.robot = r;
        request.task = t;
        if (!all_cells) {
          const mdp::Cell c = from_cell ? *from_cell : sc.robots[r].start;
          if (!grid->state_at(c).valid()) {
            std::cerr << "twtlkit bound: cell " << mdp::to_string(c) << " is not a cell robot '"
                      << sc.robots[r].id << "' may occupy\n";
            return 2;
          }
          request.from = {c};
        }
        request.policy = policy;
        // π^ε on the normal product, or on the small relaxed-DFA product and then run on
        // M × A_normal × A_relaxed, so the bound is always that of the exact (normal) semantics.
        request.pi_eps_on = *pi_eps_on;
        request.keep_models = !a.cert.empty();
        auto b = std::make_shared<verify::ScenarioBound>(verify::scenario_bound(models, request));
        Row row;
        row.robot = r;
        row.task = t;
        row.cells = b->cells;
        row.product_states = b->product.product.num_states();
        row.product_transitions = b->product.product.num_transitions();
        row.dfa_states = b->dfa_states;
        row.computed = std::move(b);
        row.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        rows.push_back(std::move(row));
        progress.update(rows.size(), pairs);
      }
    }
  } catch (const std::exception& e) {
    std::cerr << "twtlkit bound: " << e.what() << "\n";
    return 1;
  }
  const double total_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t_start).count();

  if (a.format == "json") {
    // Hand-written so the decimals keep their downward rounding.
    std::ostringstream out;
    out << "{\"scenario\": " << nlohmann::json(a.scenario).dump() << ", \"sha256\": \""
        << verify::sha256_hex(*text) << "\", \"horizon\": " << horizon
        << ", \"time_ms\": " << total_ms << ", \"bounds\": [";
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const Row& row = rows[i];
      out << (i ? ",\n  " : "\n  ") << "{\"robot\": " << nlohmann::json(sc.robots[row.robot].id).dump()
          << ", \"task\": " << nlohmann::json(sc.tasks[row.task].name).dump()
          << ", \"epsilon_i\": \"" << row.bound().epsilon.text << "\", \"dfa_states\": " << row.dfa_states
          << ", \"product_states\": " << row.product_states
          << ", \"product_transitions\": " << row.product_transitions
          << ", \"dtmc_states\": " << row.bound().dtmc_states << ", \"imdp_states\": " << row.bound().imdp_states
          << ", \"time_ms\": " << row.ms;
      if (!row.same_as.empty()) out << ", \"same_as\": " << nlohmann::json(row.same_as).dump();
      out << ", \"cells\": [";
      for (std::size_t c = 0; c < row.cells.size(); ++c) {
        const auto& b = row.bound().starts[c];
        out << (c ? ", " : "") << "{\"cell\": [" << row.cells[c].row << ", " << row.cells[c].col << "]";
        if (want_pi) out << ", \"pi_eps\": " << verify::probability_text(b.pi_eps, verify::Rounding::Down);
        if (want_ro)
          out << ", \"robust_optimal\": " << verify::probability_text(b.robust_optimal, verify::Rounding::Down);
        out << "}";
      }
      out << "]}";
    }
    out << "\n]}\n";
    std::cout << out.str();
  } else {
    std::cout << "scenario " << a.scenario << " (sha256 " << verify::sha256_hex(*text).substr(0, 16)
              << "…), horizon T = " << horizon << "; sound lower bounds (rounded down)\n";
    if (!all_cells) {
      std::cout << std::left << std::setw(10) << "robot" << std::setw(10) << "task" << std::setw(10)
                << "start" << (want_pi ? "pi-eps                " : "") << (want_ro ? "robust-opt            " : "")
                << (want_pi && want_ro ? "gain                   " : "") << "product(states/trans)  ms\n";
      for (const Row& row : rows) {
        const auto& b = row.bound().starts[0];
        std::cout << std::left << std::setw(10) << sc.robots[row.robot].id << std::setw(10)
                  << sc.tasks[row.task].name << std::setw(10) << mdp::to_string(row.cells[0]);
        // 15 significant digits, rounded down: 1 − 10⁻¹⁰ is not shown as 1. The widest text,
        // "d.dddddddddddddde-NNN", is 21 characters.
        if (want_pi) std::cout << std::setw(22) << verify::probability_text(b.pi_eps, verify::Rounding::Down, 15);
        if (want_ro)
          std::cout << std::setw(22) << verify::probability_text(b.robust_optimal, verify::Rounding::Down, 15);
        if (want_pi && want_ro) {
          // The exact difference of the two bounds, 15 digits rounded down (a gain of 10⁻¹² is
          // not shown as 0): how much the robust-optimal policy certifies beyond π^ε.
          const verify::ExactNumber gain =
              verify::exact_sub(verify::exact_from_double(b.robust_optimal), verify::exact_from_double(b.pi_eps));
          const std::string text = verify::probability_text(gain, verify::Rounding::Down, 15);
          std::cout << std::setw(23) << (text.front() == '-' ? text : "+" + text);
        }
        std::cout << std::setw(23) << (std::to_string(row.product_states) + "/" + std::to_string(row.product_transitions))
                  << std::fixed << std::setprecision(2) << row.ms
                  << (row.same_as.empty() ? "" : " (= " + row.same_as + ")") << "\n";
        std::cout.unsetf(std::ios::fixed);
      }
    } else {
      for (const Row& row : rows) {
        const mdp::GridMap& map = sc.map;
        for (int which = 0; which < 2; ++which) {
          if ((which == 0 && !want_pi) || (which == 1 && !want_ro)) continue;
          std::cout << "robot " << sc.robots[row.robot].id << ", task " << sc.tasks[row.task].name
                    << ", " << (which == 0 ? "pi-eps" : "robust-optimal") << " (per start cell, '-' not allowed):\n";
          // 15 significant digits rounded down, as in the table (1 − 10⁻¹⁰ is not shown as 1);
          // columns as wide as the longest value.
          std::vector<std::string> grid(static_cast<std::size_t>(map.rows) * map.cols, "-");
          std::size_t width = 1;
          for (std::size_t c = 0; c < row.cells.size(); ++c) {
            const auto& b = row.bound().starts[c];
            std::string& cell = grid[map.index(row.cells[c])];
            cell = verify::probability_text(which == 0 ? b.pi_eps : b.robust_optimal, verify::Rounding::Down, 15);
            width = std::max(width, cell.size());
          }
          for (std::uint32_t rr = 0; rr < map.rows; ++rr) {
            std::cout << " ";
            for (std::uint32_t cc = 0; cc < map.cols; ++cc)
              std::cout << " " << std::setw(static_cast<int>(width)) << grid[rr * map.cols + cc];
            std::cout << "\n";
          }
        }
        std::cout << "  product " << row.product_states << " states / " << row.product_transitions
                  << " transitions, " << row.ms << " ms\n";
      }
    }
    std::cout << "total " << total_ms << " ms\n";
  }

  if (!a.cert.empty()) {
    verify::CertificateSource source{"scenario", a.scenario, verify::sha256_hex(*text)};
    std::vector<verify::BoundEntry> entries;
    for (const Row& row : rows)
      for (verify::BoundPolicy which : {verify::BoundPolicy::PiEps, verify::BoundPolicy::RobustOptimal})
        if (which == verify::BoundPolicy::PiEps ? want_pi : want_ro)
          entries.push_back(verify::bound_entry(models, *row.computed, which, row.robot));
    // Entries of the same model refer to the first one ("model_ref") instead of a copy.
    verify::share_models(models, entries);
    if (!write_text(a.cert, verify::write_bound_certificate(source, entries), a.force, error)) {
      std::cerr << "twtlkit bound: " << error << "\n";
      return 2;
    }
  }
  return 0;
}

}  // namespace

void register_bound(CLI::App& app, Context& context) {
  auto args = std::make_shared<BoundArgs>();
  CLI::App* cmd = app.add_subcommand(
      "bound",
      "Static lower bounds on task satisfaction (paper §4.2 A): robots × tasks, under pi-eps\n"
      "and the robust-optimal policy, certified sound; --cert writes an auditable certificate.");
  cmd->add_option("scenario", args->scenario, "scenario file (YAML)")->required();
  cmd->add_option("--robot", args->robots, "robot id(s) (default: all)");
  cmd->add_option("--task", args->tasks, "task name(s) (default: all)");
  cmd->add_option("--from", args->from, "start cell 'row,col' or 'all' (default: each robot's start)");
  cmd->add_option("--policy", args->policy, "pi-eps or robust-optimal (default: both)");
  cmd->add_option("--pi-eps-on", args->pi_eps_on,
                  "compute pi-eps on the normal-DFA product (default) or on the relaxed-DFA product "
                  "(smaller); the bound is always evaluated on the normal semantics");
  cmd->add_option("--cert", args->cert, "write a bound certificate");
  cmd->add_option("--format", args->format, "table (default) or json");
  cmd->add_flag("--force", args->force, "overwrite existing output files");
  cmd->callback([args, &context] { context.exit_code = run_bound(*args); });
}

}  // namespace twtlkit::cli
