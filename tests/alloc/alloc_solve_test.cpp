// The three solver modes against independent oracles: exhaustive enumeration (deterministic), fine
// grids over the simplices (stochastic/global), multistart; exact feasibility of every answer;
// L = 1, P_k = 0 and infeasible edge cases.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>
#include <thread>

#include "twtlkit/alloc/generate.hpp"
#include "twtlkit/alloc/solve.hpp"

namespace {

using namespace twtlkit::alloc;

// Independent float oracle of (4): margin of task k, long double product.
long double margin_ld(const AllocationProblem& p, const std::vector<double>& x, std::size_t k) {
  long double prod = 1.0L;
  for (std::size_t i = 0; i < p.num_robots(); ++i)
    prod *= 1.0L - static_cast<long double>(x[i * (p.num_tasks() + 1) + k]) * static_cast<long double>(p.l(i, k));
  return 1.0L - prod - static_cast<long double>(p.tasks[k].threshold.value);
}

double objective_of(const AllocationProblem& p, const std::vector<double>& x) {
  double s = 0;
  for (std::size_t j = 0; j < x.size(); ++j) s += x[j] * p.v(j / (p.num_tasks() + 1), j % (p.num_tasks() + 1));
  return s;
}

// Best deterministic assignment by enumeration; -inf when none. Ambiguous (|margin| < 1e-12) points
// are reported through `ambiguous`.
double brute_deterministic(const AllocationProblem& p, bool& ambiguous) {
  const std::size_t n = p.num_robots(), cols = p.num_tasks() + 1;
  std::vector<std::size_t> pick(n, 0);
  double best = -INFINITY;
  ambiguous = false;
  while (true) {
    std::vector<double> x(n * cols, 0.0);
    for (std::size_t i = 0; i < n; ++i) x[i * cols + pick[i]] = 1.0;
    bool ok = true;
    for (std::size_t k = 0; k + 1 < cols; ++k) {
      const long double m = margin_ld(p, x, k);
      if (std::fabs(static_cast<double>(m)) < 1e-12) ambiguous = true;
      if (m < 0) ok = false;
    }
    if (ok) best = std::max(best, objective_of(p, x));
    std::size_t i = 0;
    while (i < n && ++pick[i] == cols) pick[i++] = 0;
    if (i == n) break;
  }
  return best;
}

// Grid over the product of simplices with step 1/steps: best feasible objective (feasible with a float
// margin of 1e-12, which only makes the oracle more conservative).
double grid_best(const AllocationProblem& p, int steps) {
  const std::size_t n = p.num_robots(), k_count = p.num_tasks(), cols = k_count + 1;
  std::vector<std::vector<double>> simplex;  // all rows with entries multiple of 1/steps
  std::vector<int> c(k_count, 0);
  std::function<void(std::size_t, int)> rec = [&](std::size_t k, int left) {
    if (k == k_count) {
      std::vector<double> row(cols);
      for (std::size_t j = 0; j < k_count; ++j) row[j] = c[j] / static_cast<double>(steps);
      row[k_count] = left / static_cast<double>(steps);
      simplex.push_back(row);
      return;
    }
    for (int v = 0; v <= left; ++v) {
      c[k] = v;
      rec(k + 1, left - v);
    }
  };
  rec(0, steps);
  double best = -INFINITY;
  std::vector<std::size_t> pick(n, 0);
  std::vector<double> x(n * cols);
  while (true) {
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t k = 0; k < cols; ++k) x[i * cols + k] = simplex[pick[i]][k];
    bool ok = true;
    for (std::size_t k = 0; k < k_count && ok; ++k) ok = margin_ld(p, x, k) >= 1e-12L;
    if (ok) best = std::max(best, objective_of(p, x));
    std::size_t i = 0;
    while (i < n && ++pick[i] == simplex.size()) pick[i++] = 0;
    if (i == n) break;
  }
  return best;
}

void expect_exactly_feasible(const AllocationProblem& p, const AllocationResult& r) {
  ASSERT_TRUE(r.status == SolveStatus::Optimal || r.status == SolveStatus::Feasible) << r.message;
  EXPECT_TRUE(r.exactly_verified);
  const auto check = check_allocation_exact(p, r.allocation);
  EXPECT_TRUE(check.rows_ok);
  EXPECT_TRUE(check.constraints_ok);
  // Independent float re-check: rows sum to 1 and (4) holds up to rounding.
  for (std::size_t i = 0; i < p.num_robots(); ++i) {
    long double s = 0;
    for (std::size_t k = 0; k <= p.num_tasks(); ++k) {
      EXPECT_GE(r.allocation.at(i, k), 0.0);
      s += r.allocation.at(i, k);
    }
    EXPECT_EQ(s, 1.0L);
  }
  for (std::size_t k = 0; k < p.num_tasks(); ++k) EXPECT_GE(margin_ld(p, r.allocation.p, k), -1e-15L);
}

SolveOptions mode(Mode m, double gap = 1e-7) {
  SolveOptions o;
  o.mode = m;
  o.gap = gap;
  o.time_limit = 10;
  return o;
}

TEST(Deterministic, MatchesExhaustiveEnumeration) {
  int compared = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    RandomInstanceOptions o;
    o.robots = 2 + seed % 4;  // 2..5
    o.tasks = 1 + seed % 3;   // 1..3
    o.seed = seed;
    o.t_lo = 0.3;
    o.t_hi = 0.8;
    const auto p = random_instance(o);
    bool ambiguous = false;
    const double best = brute_deterministic(p, ambiguous);
    if (ambiguous) continue;
    const auto r = solve_allocation(p, mode(Mode::Deterministic));
    if (best == -INFINITY) {
      EXPECT_EQ(r.status, SolveStatus::Infeasible) << "seed " << seed;
      continue;
    }
    expect_exactly_feasible(p, r);
    EXPECT_EQ(r.status, SolveStatus::Optimal);
    EXPECT_NEAR(r.objective, best, 1e-9) << "seed " << seed;
    for (double v : r.allocation.p) EXPECT_TRUE(v == 0.0 || v == 1.0);
    ++compared;
  }
  EXPECT_GE(compared, 25);
}

TEST(StochasticAndGlobal, AgreeWithGridSearch) {
  // N = 2, K = 1 (grid step 1/400) and N = 2, K = 2 / N = 3, K = 1 (step 1/40).
  struct Case {
    std::size_t n, k;
    int steps;
  };
  for (const Case c : {Case{2, 1, 400}, Case{2, 2, 40}, Case{3, 1, 60}}) {
    for (std::uint64_t seed = 1; seed <= 6; ++seed) {
      RandomInstanceOptions o;
      o.robots = c.n;
      o.tasks = c.k;
      o.seed = 100 * c.n + 10 * c.k + seed;
      const auto p = random_instance(o);
      const double grid = grid_best(p, c.steps);
      const auto g = solve_allocation(p, mode(Mode::Global, 1e-7));
      if (grid == -INFINITY) continue;  // grid too coarse to see a feasible point
      expect_exactly_feasible(p, g);
      ASSERT_TRUE(g.upper_bound.has_value());
      // The bound is above every feasible point, the incumbent within the gap of the optimum >= grid.
      EXPECT_GE(*g.upper_bound, grid - 1e-9) << p.name;
      EXPECT_GE(g.objective, grid - 1e-6) << p.name;
      EXPECT_EQ(g.status, SolveStatus::Optimal) << p.name;
      EXPECT_LE(*g.upper_bound - g.objective, 1e-6 * std::max(1.0, std::fabs(*g.upper_bound)) + 1e-12);
      const auto s = solve_allocation(p, mode(Mode::Stochastic));
      expect_exactly_feasible(p, s);
      EXPECT_LE(s.objective, *g.upper_bound + 1e-7) << p.name;
      // The stochastic optimum is at least the deterministic one when both exist (relaxation).
      const auto d = solve_allocation(p, mode(Mode::Deterministic));
      if (d.status == SolveStatus::Optimal) {
        EXPECT_GE(g.objective, d.objective - 1e-7) << p.name;
      }
    }
  }
}

TEST(Global, UpperBoundIsAboveEveryMultistartPoint) {
  std::mt19937_64 rng(99);
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    RandomInstanceOptions o;
    o.robots = 6;
    o.tasks = 2;
    o.seed = 500 + seed;
    const auto p = random_instance(o);
    const auto g = solve_allocation(p, mode(Mode::Global, 1e-6));
    ASSERT_TRUE(g.status == SolveStatus::Optimal || g.status == SolveStatus::Feasible) << g.message;
    ASSERT_TRUE(g.upper_bound.has_value());
    for (int start = 0; start < 8; ++start) {
      Allocation a{p.num_robots(), p.num_tasks() + 1, {}};
      for (std::size_t i = 0; i < p.num_robots(); ++i) {
        double total = 0;
        std::vector<double> row(p.num_tasks() + 1);
        for (double& v : row) total += (v = std::uniform_real_distribution<double>(0, 1)(rng));
        for (double v : row) a.p.push_back(v / total);
      }
      SolveOptions so = mode(Mode::Stochastic);
      so.warm_start = a;
      const auto s = solve_allocation(p, so);
      if (s.status != SolveStatus::Feasible) continue;
      expect_exactly_feasible(p, s);
      EXPECT_LE(s.objective, *g.upper_bound + 1e-7) << p.name << " start " << start;
    }
  }
}

TEST(EdgeCases, LowerBoundOneAndZeroThreshold) {
  // Robot 1 has L = 1 for task 1: one robot at P = threshold meets it exactly.
  const auto p = make_problem("l1", {"a", "b"}, {0.75, 0.0}, {"r1", "r2"},
                              {0.0, 0.0, 1.0,   //
                               0.0, 0.0, 2.0},  //
                              {1.0, 0.5,        //
                               0.0, 0.5});
  for (Mode m : {Mode::Stochastic, Mode::Global, Mode::Deterministic}) {
    const auto r = solve_allocation(p, mode(m));
    expect_exactly_feasible(p, r);
    // Task b has threshold 0: nobody needs to work on it.
    EXPECT_EQ(r.allocation.at(0, 1), 0.0) << to_string(m);
    EXPECT_EQ(r.allocation.at(1, 1), 0.0) << to_string(m);
    EXPECT_EQ(r.allocation.at(1, 2), 1.0) << to_string(m);
    if (m == Mode::Deterministic) {
      EXPECT_EQ(r.allocation.at(0, 0), 1.0);
      EXPECT_NEAR(r.objective, 2.0, 1e-12);
    } else {
      // Optimum: r1 gives exactly 0.75 to task a: objective 0.25 + 2 (the solver rounds up a hair).
      EXPECT_NEAR(r.objective, 2.25, 1e-6) << to_string(m);
      EXPECT_GE(r.allocation.at(0, 0), 0.75);
    }
  }
}

TEST(EdgeCases, AllThresholdsZeroGiveEveryoneTheBestValue) {
  const auto p = make_problem("free", {"a"}, {0.0}, {"r1", "r2"}, {3.0, 1.0, 0.0, 5.0}, {0.9, 0.9});
  for (Mode m : {Mode::Stochastic, Mode::Global, Mode::Deterministic}) {
    const auto r = solve_allocation(p, mode(m));
    expect_exactly_feasible(p, r);
    EXPECT_NEAR(r.objective, 8.0, 1e-6) << to_string(m);
  }
}

TEST(Infeasible, SingleTaskUnreachableIsReportedWithItsReach) {
  // Task b needs 0.9 but 1 − (1 − 0.5)(1 − 0.6) = 0.8.
  const auto p = make_problem("inf", {"a", "b"}, {0.1, 0.9}, {"r1", "r2"}, {0, 0, 1, 0, 0, 1}, {0.5, 0.5, 0.5, 0.6});
  for (Mode m : {Mode::Stochastic, Mode::Global, Mode::Deterministic}) {
    const auto r = solve_allocation(p, mode(m));
    EXPECT_EQ(r.status, SolveStatus::Infeasible);
    EXPECT_TRUE(r.allocation.p.empty());
    ASSERT_EQ(r.infeasibility.unreachable.size(), 1u);
    EXPECT_EQ(r.infeasibility.unreachable[0].index(), 1u);
    EXPECT_NEAR(r.infeasibility.max_probability[1], 0.8, 1e-15);
    EXPECT_NEAR(r.infeasibility.max_probability[0], 0.75, 1e-15);
  }
}

TEST(Infeasible, ExactBoundaryIsFeasibleAndJustAboveIsNot) {
  // One robot, L = 0.5: max reach 0.5. Threshold 0.5 is feasible (P = 1), 0.5000000001 is not.
  const auto ok = make_problem("edge", {"a"}, {0.5}, {"r"}, {0, 1}, {0.5});
  for (Mode m : {Mode::Stochastic, Mode::Global, Mode::Deterministic}) {
    const auto r = solve_allocation(ok, mode(m));
    expect_exactly_feasible(ok, r);
    EXPECT_EQ(r.allocation.at(0, 0), 1.0);
  }
  const auto bad = make_problem("edge2", {"a"}, {0.5000000001}, {"r"}, {0, 1}, {0.5});
  for (Mode m : {Mode::Stochastic, Mode::Global, Mode::Deterministic})
    EXPECT_EQ(solve_allocation(bad, mode(m)).status, SolveStatus::Infeasible);
}

TEST(Infeasible, JointlyInfeasibleTasksAreProven) {
  // One robot, two tasks each reachable alone (L = 0.9 ≥ 0.6) but not together: P_a + P_b ≤ 1 and
  // 0.9·P ≥ 0.6 needs P ≥ 2/3 for each.
  const auto p = make_problem("joint", {"a", "b"}, {0.6, 0.6}, {"r"}, {0, 0, 1}, {0.9, 0.9});
  for (Mode m : {Mode::Stochastic, Mode::Global, Mode::Deterministic}) {
    const auto r = solve_allocation(p, mode(m));
    EXPECT_EQ(r.status, SolveStatus::Infeasible) << to_string(m) << ": " << r.message;
    EXPECT_TRUE(r.infeasibility.unreachable.empty());
    EXPECT_TRUE(r.infeasibility.jointly_infeasible);
  }
}

TEST(Stochastic, Case2AnswersAreExactlyFeasibleAndWarmStartAgrees) {
  for (std::size_t copies : {1u, 3u, 6u}) {
    const auto p = case2_instance(copies, 7);
    const auto cold = solve_allocation(p, mode(Mode::Stochastic));
    expect_exactly_feasible(p, cold);
    SolveOptions warm = mode(Mode::Stochastic);
    warm.warm_start = cold.allocation;
    const auto again = solve_allocation(p, warm);
    expect_exactly_feasible(p, again);
    // A warm start never ends below its (feasible) start point.
    EXPECT_GE(again.objective, cold.objective - 1e-9 * std::max(1.0, cold.objective));
  }
}

TEST(Global, Case2SmallIsSolvedToGap) {
  const auto p = case2_instance(1, 7);
  // The status is the claim under test, not the speed: the search stops as soon as the gap is
  // closed (about 1 s here in a Release build), so a generous wall-clock cap only matters on a
  // slow run — the sanitizer build (scripts/sanitize.sh) on a loaded machine needed over 10 s.
  SolveOptions global = mode(Mode::Global, 1e-6);
  global.time_limit = 300;
  const auto g = solve_allocation(p, global);
  expect_exactly_feasible(p, g);
  EXPECT_EQ(g.status, SolveStatus::Optimal) << g.message;
  const auto s = solve_allocation(p, mode(Mode::Stochastic));
  EXPECT_LE(s.objective, *g.upper_bound + 1e-7);
  const auto d = solve_allocation(p, mode(Mode::Deterministic));
  if (d.status == SolveStatus::Optimal) {
    EXPECT_LE(d.objective, *g.upper_bound + 1e-7);
  }
}

}  // namespace

namespace {

TEST(Stochastic, ConcurrentSolvesAreSerializedSafely) {
  // MUMPS (Ipopt 3.11) is not thread-safe; the global Ipopt mutex must make this safe.
  const auto p = twtlkit::alloc::case2_instance(1, 31);
  std::vector<twtlkit::alloc::AllocationResult> results(4);
  std::vector<std::thread> threads;
  for (std::size_t t = 0; t < results.size(); ++t)
    threads.emplace_back([&, t] { results[t] = twtlkit::alloc::solve_allocation(p, twtlkit::alloc::SolveOptions{}); });
  for (auto& th : threads) th.join();
  for (const auto& r : results) {
    EXPECT_EQ(r.status, twtlkit::alloc::SolveStatus::Feasible) << r.message;
    EXPECT_TRUE(r.exactly_verified);
    EXPECT_NEAR(r.objective, results[0].objective, 1e-9);
  }
}

}  // namespace
