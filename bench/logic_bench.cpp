// Benchmarks of the logic module (issue 2): parsing and printing the paper's Table 2 formula φ1,
// the semantics monitor (satisfaction, verdict, temporal relaxation τ*) on random traces of growing
// length, and parsing a large formula (a 4096-window disjunction chain).
//
//   build/bench/logic_bench --benchmark_min_time=0.2
#include <benchmark/benchmark.h>

#include <random>
#include <string>

#include "twtlkit/logic/monitor.hpp"
#include "twtlkit/logic/parse.hpp"
#include "twtlkit/logic/print.hpp"

namespace {

using namespace twtlkit;

const std::string kPhi1 = "[H^1 W2]^[0,15] * [H^1 P2]^[0,15] * [H^1 O]^[0,15]";

logic::FormulaRef parse_or_throw(const std::string& text) {
  auto result = logic::parse_formula(text);
  if (!result.formula) throw std::runtime_error("logic_bench: cannot parse " + text);
  return result.formula;
}

// A trace over φ1's propositions where each holds with probability 1/4 at each step.
logic::Word random_trace(std::size_t length, std::size_t num_props, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<logic::Letter> letter(0, (1u << num_props) - 1);
  logic::Word word(length);
  for (auto& l : word) l = letter(rng) & letter(rng);
  return word;
}

void BM_ParsePhi1(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(logic::parse_formula(kPhi1));
}
BENCHMARK(BM_ParsePhi1);

void BM_PrintPhi1(benchmark::State& state) {
  const auto f = parse_or_throw(kPhi1);
  for (auto _ : state) benchmark::DoNotOptimize(logic::to_string(*f));
}
BENCHMARK(BM_PrintPhi1);

void BM_ParseLargeDisjunction(benchmark::State& state) {
  std::string text;
  for (int i = 0; i < state.range(0); ++i) {
    if (i) text += " | ";
    text += "[H^1 p" + std::to_string(i % 8) + "]^[0," + std::to_string(2 + i % 5) + "]";
  }
  for (auto _ : state) benchmark::DoNotOptimize(logic::parse_formula(text));
  state.counters["bytes"] = static_cast<double>(text.size());
}
BENCHMARK(BM_ParseLargeDisjunction)->Arg(4096);

void BM_Satisfies(benchmark::State& state) {
  const auto f = parse_or_throw(kPhi1);
  const auto props = logic::propositions(*f);
  const auto word = random_trace(static_cast<std::size_t>(state.range(0)), props.size(), 7);
  for (auto _ : state) benchmark::DoNotOptimize(logic::satisfies(*f, props, word));
}
BENCHMARK(BM_Satisfies)->Arg(48)->Arg(1000)->Arg(10000);

void BM_MonitorVerdict(benchmark::State& state) {
  const auto f = parse_or_throw(kPhi1);
  const auto props = logic::propositions(*f);
  const auto word = random_trace(static_cast<std::size_t>(state.range(0)), props.size(), 11);
  for (auto _ : state) benchmark::DoNotOptimize(logic::monitor(*f, props, word));
}
BENCHMARK(BM_MonitorVerdict)->Arg(48)->Arg(1000);

void BM_TemporalRelaxation(benchmark::State& state) {
  const auto f = parse_or_throw(kPhi1);
  const auto props = logic::propositions(*f);
  const auto word = random_trace(static_cast<std::size_t>(state.range(0)), props.size(), 13);
  for (auto _ : state) benchmark::DoNotOptimize(logic::temporal_relaxation(*f, props, word));
}
BENCHMARK(BM_TemporalRelaxation)->Arg(100)->Arg(1000);

}  // namespace

BENCHMARK_MAIN();
