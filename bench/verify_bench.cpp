// Benchmarks of the verify module (issue 3 "Performance"):
//  - Issue8x8/*:     the 8×8 pick-up/delivery problem of the issue (T = 62, ε = ε_i = 0.1), the
//                    whole pipeline (grid model, DFA, product, π^ε, interval model, bound) for
//                    π^ε and for the robust-optimal policy;
//  - PaperScenario:  specs/paper-case1.yaml, 8 robots × 4 tasks, every start cell, both policies;
//  - OpenGrid/n/p:   n×n open grids (P (n/2,0), D (n/2,n/2), B = start (0,0)), the three-stage
//                    pick-up/delivery event "P held 2 steps, then D held 2 steps, then B held 2
//                    steps, all within 2n steps" (PRISM's comparison uses T = 2n): the product with
//                    the RELAXED DFA of [H^1 P]^[0,2n] * [H^1 D]^[0,2n] * [H^1 B]^[0,2n] (windows
//                    read as [0, ∞): a handful of states), horizon 2n; p = 0 π^ε, 1 robust-optimal;
//  - Audit8x8:       exact audit (rational path) of the 8×8 π^ε bound vs the bound itself.
// Run: /work/build-verify/bench/verify_bench [--benchmark_filter=…]
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <fstream>
#include <set>
#include <tuple>
#include <sstream>
#include <string>

#include "twtlkit/automata/construct.hpp"
#include "twtlkit/mdp/grid_model.hpp"
#include "twtlkit/mdp/pi_eps.hpp"
#include "twtlkit/mdp/product.hpp"
#include "twtlkit/mdp/scenario_yaml.hpp"
#include "twtlkit/verify/exact_reachability.hpp"
#include "twtlkit/verify/static_bound.hpp"

using namespace twtlkit;

namespace {

double peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;
}

mdp::Scenario must_read(const std::string& yaml, const std::string& name) {
  auto r = mdp::read_scenario(yaml, name);
  if (!r.scenario) throw std::runtime_error(name + ": " + logic::render(r.diagnostics));
  return std::move(*r.scenario);
}

std::string issue_8x8_yaml() {
  // Obstacles rows 4–5 × cols 0–1 and rows 2–4 × cols 3–5; pickup (5,6), delivery1 (7,1),
  // delivery2 (3,0), base = start (0,7).
  std::ostringstream y;
  y << "name: issue-8x8\ngrid:\n";
  for (int r = 0; r < 8; ++r) {
    y << "  - \"";
    for (int c = 0; c < 8; ++c) {
      const char* code = ".";
      if ((r >= 4 && r <= 5 && c <= 1) || (r >= 2 && r <= 4 && c >= 3 && c <= 5)) code = "#";
      if (r == 5 && c == 6) code = "P";
      if (r == 7 && c == 1) code = "D1";
      if (r == 3 && c == 0) code = "D2";
      if (r == 0 && c == 7) code = "B";
      y << code << (c < 7 ? " " : "");
    }
    y << "\"\n";
  }
  y << "regions:\n  pickup: {code: P}\n  delivery1: {code: D1}\n  delivery2: {code: D2}\n"
       "  base: {code: B}\n"
       "robot_types:\n  bot: {mobility: ground, epsilon: 0.1, epsilon_estimate: 0.1}\n"
       "robots:\n  - {id: r1, type: bot, start: base}\n"
       "tasks:\n  - {name: pd, formula: \"[H^1 pickup]^[0,20] * ([H^1 delivery1]^[0,20] | "
       "[H^1 delivery2]^[0,20]) * [H^1 base]^[0,20]\", threshold: 0.5}\n";
  return y.str();
}

std::string open_grid_yaml(int n) {
  std::ostringstream y;
  y << "name: open-" << n << "\ngrid:\n";
  for (int r = 0; r < n; ++r) {
    y << "  - \"";
    for (int c = 0; c < n; ++c) {
      const char* code = ".";
      if (r == n / 2 && c == 0) code = "P";
      if (r == n / 2 && c == n / 2) code = "D";
      if (r == 0 && c == 0) code = "B";
      y << code << (c + 1 < n ? " " : "");
    }
    y << "\"\n";
  }
  y << "regions:\n  P: {code: P}\n  D: {code: D}\n  B: {code: B}\n"
       "robot_types:\n  bot: {mobility: ground, epsilon: 0.1, epsilon_estimate: 0.2}\n"
       "robots:\n  - {id: r1, type: bot, start: B}\n"
       "tasks:\n  - {name: pdb, formula: \"[H^1 P]^[0," << 2 * n << "] * [H^1 D]^[0," << 2 * n
    << "] * [H^1 B]^[0," << 2 * n << "]\", threshold: 0.5}\nepisode_length: " << 2 * n << "\n";
  return y.str();
}

// The whole pipeline for one robot × task from the given starts; returns the first bound.
double pipeline(const mdp::Scenario& sc, const mdp::GridModel& grid, const automata::Dfa& dfa,
                std::span<const mdp::MdpState> starts, std::uint32_t horizon, bool pi, bool ro,
                std::size_t* product_states = nullptr) {
  mdp::ProductOptions po;
  po.initial_states.assign(starts.begin(), starts.end());
  const mdp::ProductMdp product = mdp::build_product(grid.mdp, dfa, po);
  const mdp::Policy policy = pi ? mdp::pi_eps_policy(product) : mdp::Policy{};
  verify::StaticBoundOptions o;
  o.pi_eps = pi;
  o.robust_optimal = ro;
  const auto eps = verify::exact_epsilon(sc.robot_types[0].epsilon_estimate);
  const auto b = verify::static_lower_bound(product, grid.mdp, pi ? policy : mdp::pi_eps_policy(product),
                                            eps, horizon, starts, o);
  if (product_states) *product_states = product.num_states();
  return pi ? b.starts[0].pi_eps : b.starts[0].robust_optimal;
}

void Issue8x8(benchmark::State& state, bool robust_optimal) {
  const mdp::Scenario sc = must_read(issue_8x8_yaml(), "issue-8x8");
  const mdp::GridModel grid = mdp::build_grid_model(sc, 0);
  const automata::Dfa dfa = automata::to_dfa(*sc.tasks[0].formula);
  const mdp::MdpState start = grid.state_at(sc.robots[0].start);
  const mdp::MdpState starts[1] = {start};
  double value = 0;
  std::size_t states = 0;
  for (auto _ : state) {
    value = pipeline(sc, grid, dfa, starts, static_cast<std::uint32_t>(sc.episode_length),
                     !robust_optimal, robust_optimal, &states);
    benchmark::DoNotOptimize(value);
  }
  state.counters["bound"] = value;
  state.counters["product_states"] = static_cast<double>(states);
  state.counters["T"] = static_cast<double>(sc.episode_length);
  state.counters["dfa_states"] = dfa.num_states();
}
void Issue8x8PiEps(benchmark::State& s) { Issue8x8(s, false); }
void Issue8x8RobustOptimal(benchmark::State& s) { Issue8x8(s, true); }
BENCHMARK(Issue8x8PiEps)->Unit(benchmark::kMillisecond);
BENCHMARK(Issue8x8RobustOptimal)->Unit(benchmark::kMillisecond);

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void PaperScenario(benchmark::State& state) {
  const std::string path = std::string(TWTLKIT_SOURCE_DIR) + "/specs/paper-case1.yaml";
  const mdp::Scenario sc = must_read(read_file(path), path);
  // Setup outside the timing: grid models per type and DFAs per task (both reused by every robot).
  std::vector<mdp::GridModel> grids;
  for (std::size_t t = 0; t < sc.robot_types.size(); ++t) grids.push_back(mdp::build_grid_model(sc, t));
  std::vector<automata::Dfa> dfas;
  for (const auto& task : sc.tasks) dfas.push_back(automata::to_dfa(*task.formula));
  // Robots whose knowledge (mobility, ε_i; the grid model's intended sets also depend on ε) and
  // task coincide get the same bound from every start cell: it is computed once per class
  // (the paper's 8 robots fall into 2 classes; rewards do not enter the bound).
  auto knowledge = [&](const mdp::Robot& r) {
    const auto& t = sc.robot_types[r.type];
    return std::make_tuple(t.mobility, t.epsilon, t.epsilon_estimate);
  };
  double sum = 0;
  std::size_t computed = 0;
  for (auto _ : state) {
    sum = 0;
    computed = 0;
    std::set<decltype(knowledge(sc.robots[0]))> done;
    for (const auto& robot : sc.robots) {
      if (!done.insert(knowledge(robot)).second) continue;
      const mdp::GridModel& grid = grids[robot.type];
      std::vector<mdp::MdpState> starts;
      for (std::uint32_t s = 0; s < grid.mdp.num_states(); ++s) starts.emplace_back(s);
      for (const auto& dfa : dfas) {
        mdp::ProductOptions po;
        po.initial_states = starts;
        const mdp::ProductMdp product = mdp::build_product(grid.mdp, dfa, po);
        const mdp::Policy pi = mdp::pi_eps_policy(product);
        const auto eps = verify::exact_epsilon(sc.robot_types[robot.type].epsilon_estimate);
        const auto b = verify::static_lower_bound(product, grid.mdp, pi, eps,
                                                  static_cast<std::uint32_t>(sc.episode_length), starts);
        sum += b.starts[0].pi_eps + b.starts[0].robust_optimal;
        ++computed;
      }
    }
    benchmark::DoNotOptimize(sum);
  }
  state.counters["robot_task_classes"] = static_cast<double>(computed);
  state.counters["robots"] = static_cast<double>(sc.robots.size());
  state.counters["tasks"] = static_cast<double>(sc.tasks.size());
}
BENCHMARK(PaperScenario)->Unit(benchmark::kMillisecond);

void OpenGrid(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const bool ro = state.range(1) == 1;
  const mdp::Scenario sc = must_read(open_grid_yaml(n), "open");
  const mdp::GridModel grid = mdp::build_grid_model(sc, 0);
  const automata::Dfa dfa = automata::to_relaxed_dfa(*sc.tasks[0].formula);
  const mdp::MdpState starts[1] = {grid.state_at(sc.robots[0].start)};
  double value = 0;
  std::size_t states = 0;
  for (auto _ : state) {
    value = pipeline(sc, grid, dfa, starts, static_cast<std::uint32_t>(2 * n), !ro, ro, &states);
    benchmark::DoNotOptimize(value);
  }
  state.counters["bound"] = value;
  state.counters["product_states"] = static_cast<double>(states);
  state.counters["peak_rss_MB"] = peak_rss_mb();
}
BENCHMARK(OpenGrid)
    ->ArgsProduct({{8, 16, 32, 64, 128}, {0, 1}})
    ->ArgNames({"n", "robust_optimal"})
    ->Unit(benchmark::kMillisecond);

void Audit8x8(benchmark::State& state, bool exact) {
  const mdp::Scenario sc = must_read(issue_8x8_yaml(), "issue-8x8");
  const mdp::GridModel grid = mdp::build_grid_model(sc, 0);
  const automata::Dfa dfa = automata::to_dfa(*sc.tasks[0].formula);
  const mdp::MdpState start = grid.state_at(sc.robots[0].start);
  mdp::ProductOptions po;
  po.initial_states = {start};
  const mdp::ProductMdp product = mdp::build_product(grid.mdp, dfa, po);
  const mdp::Policy pi = mdp::pi_eps_policy(product);
  const mdp::ProductState init[1] = {product.initial_state(start)};
  const auto m = verify::assumption1_dtmc(product, grid.mdp, pi, verify::exact_epsilon(0.1), init);
  const std::uint32_t hs[1] = {static_cast<std::uint32_t>(sc.episode_length)};
  const verify::ModelState report[1] = {m.state(init[0])};
  for (auto _ : state) {
    if (exact) {
      auto r = verify::exact_robust_reachability(m.model, m.goal, hs, verify::Quantifier::Min, report);
      benchmark::DoNotOptimize(r);
    } else {
      auto r = verify::robust_reachability(m.model, m.goal, hs, {verify::Quantifier::Min, false});
      benchmark::DoNotOptimize(r);
    }
  }
  state.counters["dtmc_states"] = m.model.num_states();
  state.counters["dtmc_transitions"] = static_cast<double>(m.model.num_transitions());
}
void Audit8x8Exact(benchmark::State& s) { Audit8x8(s, true); }
void Audit8x8Fast(benchmark::State& s) { Audit8x8(s, false); }
BENCHMARK(Audit8x8Fast)->Unit(benchmark::kMillisecond);
BENCHMARK(Audit8x8Exact)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
