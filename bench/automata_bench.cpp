// Benchmarks of the DFA constructions (issue 2, "Performance"): the paper's Table 2 tasks and
// Fig. 2, and the three scaling families
//   (a) [H^1 a]^[0,n] * [H^1 b]^[0,n] * [H^1 c]^[0,n]        n = 15 … 480
//   (b) [H^2 a1]^[0,20] & … & [H^2 ak]^[0,20]                  k = 1 … 6
//   (c) [[H^1 a]^[0,n] * [H^1 b]^[0,n]]^[0,3n]                 n = 15 … 120
//   (d) [H^n a * H^n a]^[0,4n]                                  n = 50 … 800 (issue 14: (2n+1)²
//       states holding O(n) attempts each; the cost should grow like the states, 4× per step)
// each as the normal DFA, the relaxed DFA, and the minimized normal DFA (construction +
// minimization timed together). Counters: states (trimmed DFA), min_states, transitions and
// maxrss_MB — the process's peak resident set so far (ru_maxrss), so run one family member alone
// (--benchmark_filter) to read its own peak.
//
//   /work/build-automata/bench/automata_bench --benchmark_filter='FamilyC' --benchmark_min_time=0.2
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <functional>
#include <string>
#include <vector>

#include "twtlkit/automata/algorithms.hpp"
#include "twtlkit/automata/construct.hpp"
#include "twtlkit/logic/parse.hpp"

namespace {

using namespace twtlkit;

double maxrss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // Linux: kilobytes
}

logic::FormulaRef parse(const std::string& text) {
  auto r = logic::parse_formula(text);
  if (!r.formula) throw std::runtime_error("bench: cannot parse " + text);
  return r.formula;
}

enum class Variant { Normal, Relaxed, NormalMinimized, RelaxedMinimized };

void run(benchmark::State& state, const std::string& text, Variant variant) {
  const logic::FormulaRef f = parse(text);
  const automata::DfaKind kind = (variant == Variant::Normal || variant == Variant::NormalMinimized)
                                     ? automata::DfaKind::Normal
                                     : automata::DfaKind::Relaxed;
  const bool minimize = variant == Variant::NormalMinimized || variant == Variant::RelaxedMinimized;
  std::uint32_t states = 0, min_states = 0;
  std::size_t transitions = 0;
  for (auto _ : state) {
    automata::Dfa d = automata::to_dfa(*f, kind);
    states = d.num_states();
    transitions = d.num_transitions();
    if (minimize) {
      d = automata::minimize(d);
      min_states = d.num_states();
    }
    benchmark::DoNotOptimize(d);
  }
  state.counters["states"] = states;
  state.counters["transitions"] = static_cast<double>(transitions);
  if (minimize) state.counters["min_states"] = min_states;
  state.counters["maxrss_MB"] = maxrss_mb();
}

std::string family_a(int n) {
  const std::string s = std::to_string(n);
  return "[H^1 a]^[0," + s + "] * [H^1 b]^[0," + s + "] * [H^1 c]^[0," + s + "]";
}
std::string family_b(int k) {
  std::string f;
  for (int i = 1; i <= k; ++i) f += (i > 1 ? " & " : "") + std::string("[H^2 a") + std::to_string(i) + "]^[0,20]";
  return f;
}
std::string family_d(int n) {
  const std::string s = std::to_string(n);
  return "[H^" + s + " a * H^" + s + " a]^[0," + std::to_string(4 * n) + "]";
}
std::string family_c(int n) {
  const std::string s = std::to_string(n);
  return "[[H^1 a]^[0," + s + "] * [H^1 b]^[0," + s + "]]^[0," + std::to_string(3 * n) + "]";
}

void register_all() {
  const std::vector<std::pair<std::string, std::string>> table2 = {
      {"phi1", "[H^1 W2]^[0,15] * [H^1 P2]^[0,15] * [H^1 O]^[0,15]"},
      {"phi2", "[H^1 W2]^[0,15] * [H^1 P1]^[0,15] * [H^1 O]^[0,15]"},
      {"phi3_phi4", "[H^1 W1]^[0,20] * [H^1 P1]^[0,10] * [H^1 O]^[0,15]"},
      {"fig2", "[H^1 P]^[1,2] * [H^0 D]^[0,2]"}};
  const std::vector<std::pair<std::string, Variant>> variants = {
      {"normal", Variant::Normal},
      {"relaxed", Variant::Relaxed},
      {"normal_min", Variant::NormalMinimized},
      {"relaxed_min", Variant::RelaxedMinimized}};
  for (const auto& [vname, v] : variants) {
    for (const auto& [name, text] : table2)
      benchmark::RegisterBenchmark(("Table2/" + name + "/" + vname).c_str(), run, text, v)
          ->Unit(benchmark::kMicrosecond);
    for (const int n : {15, 30, 60, 120, 240, 480})
      benchmark::RegisterBenchmark(("FamilyA/" + vname + "/n=" + std::to_string(n)).c_str(), run,
                                   family_a(n), v)
          ->Unit(benchmark::kMillisecond);
    for (int k = 1; k <= 6; ++k)
      benchmark::RegisterBenchmark(("FamilyB/" + vname + "/k=" + std::to_string(k)).c_str(), run,
                                   family_b(k), v)
          ->Unit(benchmark::kMillisecond);
    for (const int n : {15, 30, 60, 90, 120})
      benchmark::RegisterBenchmark(("FamilyC/" + vname + "/n=" + std::to_string(n)).c_str(), run,
                                   family_c(n), v)
          ->Unit(benchmark::kMillisecond);
    for (const int n : {50, 100, 200, 400, 800})
      benchmark::RegisterBenchmark(("FamilyD/" + vname + "/n=" + std::to_string(n)).c_str(), run,
                                   family_d(n), v)
          ->Unit(benchmark::kMillisecond);
  }
}

}  // namespace

int main(int argc, char** argv) {
  register_all();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
