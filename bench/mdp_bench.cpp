// mdp benchmarks: the paper scenario's product MDPs (robot type × Table 2 task, normal vs relaxed
// DFA, and the normal × relaxed pair), distance-to-F⊗ and π^ε; plus open n×n grids.
// Run: /work/build-mdp/bench/mdp_bench [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <stdexcept>

#include "twtlkit/automata/construct.hpp"
#include "twtlkit/logic/parse.hpp"
#include "twtlkit/mdp/grid_model.hpp"
#include "twtlkit/mdp/pi_eps.hpp"
#include "twtlkit/mdp/scenario_yaml.hpp"

namespace {
using namespace twtlkit;

const mdp::Scenario& paper() {
  static const mdp::Scenario sc = [] {
    auto r = mdp::read_scenario_file(std::string(TWTLKIT_SOURCE_DIR) + "/specs/paper-case1.yaml");
    if (!r.scenario) throw std::runtime_error(logic::render(r.diagnostics));
    return *r.scenario;
  }();
  return sc;
}

// Args: robot type index, task index, kind (0 normal, 1 relaxed, 2 normal × relaxed pair).
void BM_PaperProduct(benchmark::State& state) {
  const auto& sc = paper();
  const auto ti = static_cast<std::size_t>(state.range(0));
  const auto k = static_cast<std::size_t>(state.range(1));
  const int kind = static_cast<int>(state.range(2));
  const mdp::GridModel g = mdp::build_grid_model(sc, ti);
  const auto& f = *sc.tasks[k].formula;
  const automata::Dfa normal = automata::to_dfa(f);
  const automata::Dfa relaxed = automata::to_relaxed_dfa(f);
  std::size_t states = 0, transitions = 0;
  for (auto _ : state) {
    mdp::ProductMdp p = kind == 0   ? mdp::build_product(g.mdp, normal)
                        : kind == 1 ? mdp::build_product(g.mdp, relaxed)
                                    : mdp::build_product(g.mdp, normal, relaxed);
    const mdp::Policy pi = mdp::pi_eps_policy(p);
    benchmark::DoNotOptimize(pi.choice.data());
    states = p.num_states();
    transitions = p.num_transitions();
  }
  {
    // Size when only the type's start cell seeds the search (what a bound from the start needs).
    std::size_t robot = 0;
    while (sc.robots[robot].type != ti) ++robot;
    mdp::ProductOptions from_start;
    from_start.initial_states = {g.state_at(sc.robots[robot].start)};
    const mdp::ProductMdp ps = kind == 1 ? mdp::build_product(g.mdp, relaxed, from_start)
                                         : mdp::build_product(g.mdp, normal, from_start);
    state.counters["from_start_states"] = ps.num_states();
  }
  if (kind == 2) {
    // How often the relaxed π^ε, run on the pair product, picks the same action as the normal π^ε
    // at the corresponding (s, q1) state (non-absorbing pair states).
    const mdp::ProductMdp pn = mdp::build_product(g.mdp, normal);
    const mdp::ProductMdp pr = mdp::build_product(g.mdp, relaxed);
    const mdp::ProductMdp pair = mdp::build_product(g.mdp, normal, relaxed);
    const mdp::Policy pi_n = mdp::pi_eps_policy(pn);
    const mdp::Policy pi_t = mdp::policy_from_secondary(pair, pr, mdp::pi_eps_policy(pr));
    std::size_t live = 0, same = 0;
    for (std::uint32_t i = 0; i < pair.num_states(); ++i) {
      const mdp::ProductState x(i);
      if (pair.absorbing(x)) continue;
      ++live;
      const mdp::ProductState y = pn.find_state(pair.mdp_state(x), pair.dfa_state(x));
      same += pn.action(pi_n.at(y)) == pair.action(pi_t.at(x));
    }
    state.counters["same_action_frac"] = static_cast<double>(same) / static_cast<double>(live);
  }
  state.SetLabel(sc.robot_types[ti].name + " " + sc.tasks[k].name +
                 (kind == 0 ? " normal" : kind == 1 ? " relaxed" : " pair"));
  state.counters["mdp_states"] = g.mdp.num_states();
  state.counters["dfa_states"] = kind == 1 ? relaxed.num_states()
                                           : kind == 0 ? normal.num_states()
                                                       : normal.num_states() * relaxed.num_states();
  state.counters["product_states"] = static_cast<double>(states);
  state.counters["product_transitions"] = static_cast<double>(transitions);
}
BENCHMARK(BM_PaperProduct)
    ->ArgsProduct({{0, 2, 3}, {0, 1, 2}, {0, 1, 2}})
    ->ArgNames({"type", "task", "kind"})
    ->Unit(benchmark::kMicrosecond);

// Everything the robots need offline for the whole scenario: 8 robots × 4 tasks, products over
// both DFAs and π^ε (DFAs built once per task; one grid model per robot type).
void BM_PaperAllProductsAndPolicies(benchmark::State& state) {
  const auto& sc = paper();
  for (auto _ : state) {
    std::vector<automata::Dfa> normal, relaxed;
    for (const auto& t : sc.tasks) {
      normal.push_back(automata::to_dfa(*t.formula));
      relaxed.push_back(automata::to_relaxed_dfa(*t.formula));
    }
    std::size_t total = 0;
    for (std::size_t ti = 0; ti < sc.robot_types.size(); ++ti) {
      const mdp::GridModel g = mdp::build_grid_model(sc, ti);
      for (std::size_t k = 0; k < sc.tasks.size(); ++k)
        for (const auto* d : {&normal[k], &relaxed[k]}) {
          const mdp::ProductMdp p = mdp::build_product(g.mdp, *d);
          total += mdp::pi_eps_policy(p).choice.size();
        }
    }
    benchmark::DoNotOptimize(total);
  }
}
BENCHMARK(BM_PaperAllProductsAndPolicies)->Unit(benchmark::kMillisecond);

// Open n×n grid, aerial, three-stage pick-up/delivery task between three corners.
void BM_OpenGrid(benchmark::State& state) {
  const auto n = static_cast<std::int32_t>(state.range(0));
  mdp::Scenario sc;
  sc.map.rows = sc.map.cols = static_cast<std::uint32_t>(n);
  sc.map.kinds.assign(static_cast<std::size_t>(n) * static_cast<std::size_t>(n), mdp::CellKind::Free);
  sc.regions = {{"pickup", {{n - 1, 0}}, true, {}}, {"drop", {{n - 1, n - 1}}, true, {}}, {"base", {{0, n - 1}}, true, {}}};
  sc.robot_types.push_back({"d", mdp::Mobility::Aerial, 0.1, 0.2, {}});
  const auto T = std::to_string(n);
  const auto parsed = logic::parse_formula("[H^1 pickup]^[0," + T + "] * [H^1 drop]^[0," + T + "] * [H^1 base]^[0," + T + "]");
  if (!parsed.formula) throw std::runtime_error(logic::render(parsed.diagnostics));
  const automata::Dfa dfa = automata::to_dfa(*parsed.formula);
  const mdp::GridModel g = mdp::build_grid_model(sc, 0);
  std::size_t states = 0;
  for (auto _ : state) {
    const mdp::ProductMdp p = mdp::build_product(g.mdp, dfa);
    const mdp::Policy pi = mdp::pi_eps_policy(p);
    benchmark::DoNotOptimize(pi.choice.data());
    states = p.num_states();
  }
  state.counters["dfa_states"] = dfa.num_states();
  state.counters["product_states"] = static_cast<double>(states);
}
BENCHMARK(BM_OpenGrid)->RangeMultiplier(2)->Range(8, 128)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
