#pragma once
// A small self-contained SVG writer for the case-study figures (paper Figs. 4 and 5): grouped bar
// charts with error bars and per-category dashed threshold lines (Fig. 4a/4b), and line charts
// (Fig. 5a reward curves, Fig. 5b allocation time vs robots). Pure functions from a plain chart
// description to SVG text; O(number of points). No plotting dependency.

#include <optional>
#include <string>
#include <vector>

namespace twtlkit::cli {

struct BarSeries {
  std::string name;
  std::vector<double> values;  ///< one per category
  std::vector<double> errors;  ///< ± error bar per category (empty: none)
};

struct BarChart {
  std::string title;
  std::string y_label;
  std::vector<std::string> categories;
  std::vector<BarSeries> series;
  /// A dashed horizontal line across each category's group (e.g. the threshold P_k); nullopt: none.
  std::vector<std::optional<double>> thresholds;
  std::optional<double> y_min;  ///< axis range; default from the data
  std::optional<double> y_max;
};

struct LineSeries {
  std::string name;
  std::vector<double> x;
  std::vector<double> y;
  bool markers = false;  ///< draw a dot at every point (for short series such as Fig. 5b)
};

struct LineChart {
  std::string title;
  std::string x_label;
  std::string y_label;
  std::vector<LineSeries> series;
  std::optional<double> y_min;
  std::optional<double> y_max;
};

/// SVG text of a grouped bar chart. Throws std::invalid_argument when a series' sizes do not match
/// the categories.
[[nodiscard]] std::string render_bar_chart(const BarChart& chart);

/// SVG text of a line chart. Throws std::invalid_argument when a series' x and y differ in size.
[[nodiscard]] std::string render_line_chart(const LineChart& chart);

}  // namespace twtlkit::cli

// ---------------------------------------------------------------- case-study reporting
// Shared by `twtlkit simulate` (simulate_command.cpp) and `twtlkit demo` (demo_command.cpp).

#include <cstdint>
#include <functional>
#include <iosfwd>

#include <CLI/CLI.hpp>

#include "twtlkit/alloc/solve.hpp"
#include "twtlkit/fleet/case_study.hpp"
#include "twtlkit/fleet/coordinator.hpp"

namespace twtlkit::cli {

/// What to run and where to put it.
struct SimulateRequest {
  std::string scenario_text;
  std::string scenario_file;        ///< for diagnostics ("<embedded paper-case1.yaml>" for the demo)
  std::uint64_t episodes = 2000;
  std::uint64_t iterations = 20;
  /// The bound kinds to run, in this order (--bounds both: static, then adaptive).
  std::vector<fleet::BoundKind> bounds{fleet::BoundKind::Static, fleet::BoundKind::Adaptive};
  alloc::ConfidenceMethod confidence = alloc::ConfidenceMethod::Wilson;
  fleet::AdaptiveRule adaptive_rule = fleet::AdaptiveRule::Paper;
  alloc::LocalSolver solver = alloc::LocalSolver::InteriorPoint;  ///< of every allocation
  std::uint64_t seed = 1;
  unsigned threads = 2;
  std::string out_dir;              ///< empty: no files
  std::uint64_t certificates_every = 0;
  std::string format = "table";     ///< table | json
  bool force = false;
  bool case_two = false;            ///< also run Case 2 (robots ×1…×6)
  std::uint64_t case_two_episodes = 2000;
  bool demo_table = false;          ///< print the demo's summary table (task, threshold, rates)
  /// What runs Case 1: empty, fleet::run_case_one in this process (simulate, demo); `twtlkit
  /// coordinator` runs it over DDS with robot processes.
  std::function<fleet::CaseOneResult(const fleet::SimulationSetup&, const fleet::CaseOneOptions&,
                                     const fleet::AllocationSolver&)>
      run_case_one;
  std::string progress_label = "simulate";
};

/// The flags of a run that are not SimulateRequest fields as given.
struct RunFlags {
  std::string scenario;      ///< SCENARIO argument ('-' = stdin)
  std::string certificates;  ///< --certificates every=K
  // As text, turned into the run's enums by complete_request (no strings go into the run).
  std::string bounds = "both";              ///< --bounds adaptive | static | both
  std::string confidence = "wilson";        ///< --confidence wilson | clopper-pearson | anytime
  std::string adaptive_rule = "paper";      ///< --adaptive-rule paper | max
  std::string solver = "interior-point";    ///< --solver interior-point | ipopt
};

/// Registers SCENARIO and the run flags simulate, coordinator and fleet share (--episodes,
/// --iterations, --bounds, --confidence, --adaptive-rule, --solver, --seed, --out, --certificates,
/// --format, --force).
void add_run_options(CLI::App* cmd, SimulateRequest& request, RunFlags& flags);

/// Completes `request` from `flags` (parses --certificates, reads the scenario); prints an error and
/// returns 2 on bad usage, 0 otherwise.
[[nodiscard]] int complete_request(SimulateRequest& request, const RunFlags& flags);

/// The demo's shortened default: a fifth of Case 1 (2000 episodes × 4 iterations per bound kind)
/// and Case 2 with 500 episodes per point. Measured ≈ 7 s + 9 s on two cores; --full is ≈ 40 s + 35 s.
inline constexpr std::uint64_t kDemoEpisodes = 2000;
inline constexpr std::uint64_t kDemoIterations = 4;
inline constexpr std::uint64_t kDemoCaseTwoEpisodes = 500;

/// Runs Case 1 (and optionally Case 2) as requested, writes CSV/SVG/summary into out_dir, prints the
/// result on `out` and progress (only when stderr is a terminal) and errors on `err`. Returns the
/// exit code: 0 ok, 1 bad scenario or infeasible allocation, 2 bad usage / existing output files.
int run_simulate(const SimulateRequest& request, std::ostream& out, std::ostream& err);

}  // namespace twtlkit::cli
