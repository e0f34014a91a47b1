// Tests of the coordinator (Alg. 3): the adaptive → static fallback, the error when both are
// infeasible, static mode, warm starts — with a scripted solver and with the real Ipopt solver.
#include <gtest/gtest.h>

#include <cmath>

#include "twtlkit/fleet/coordinator.hpp"
#include "twtlkit/fleet/simulation.hpp"

namespace twtlkit::fleet {
namespace {

RobotStats robot(std::uint32_t id, std::vector<std::pair<double, double>> static_adaptive,
                 double unassigned_value, double task_value = 1.0) {
  RobotStats s;
  s.robot = RobotId(id);
  for (auto [st, ad] : static_adaptive) {
    TaskStats t;
    t.static_bound = st;
    t.adaptive_bound = ad;
    t.confidence_bound = ad;
    t.from_data = st != ad;
    t.n = t.from_data ? 100 : 0;
    t.n_success = t.from_data ? 95 : 0;
    t.value = task_value;
    s.tasks.push_back(t);
  }
  s.unassigned_value = unassigned_value;
  return s;
}

/// A scripted solver: feasible iff every lower bound in the problem is ≥ `min_bound`; answers the
/// allocation "everyone on task 0". Records what it saw.
struct ScriptedSolver {
  double min_bound;
  std::vector<std::vector<double>> seen_bounds;
  std::vector<bool> saw_warm;
  SolveReply operator()(const AllocationProblem& p, const Allocation* warm) {
    std::vector<double> b;
    for (std::size_t i = 0; i < p.num_robots(); ++i)
      for (std::size_t k = 0; k < p.num_tasks(); ++k) b.push_back(p.l(i, k));
    seen_bounds.push_back(b);
    saw_warm.push_back(warm != nullptr);
    SolveReply r;
    r.feasible = true;
    for (double x : b) r.feasible = r.feasible && x >= min_bound;
    if (!r.feasible) {
      r.message = "scripted: bound below " + std::to_string(min_bound);
      return r;
    }
    r.allocation.robots = p.num_robots();
    r.allocation.columns = p.num_tasks() + 1;
    r.allocation.p.assign(r.allocation.robots * r.allocation.columns, 0.0);
    for (std::size_t i = 0; i < p.num_robots(); ++i) r.allocation.at(i, 0) = 1.0;
    return r;
  }
};

TEST(SimCoordinator, AdaptiveFeasibleIsUsed) {
  auto script = std::make_shared<ScriptedSolver>(ScriptedSolver{0.5, {}, {}});
  Coordinator c({"t"}, {0.5}, {"a", "b"}, {},
                [script](const AllocationProblem& p, const Allocation* w) { return (*script)(p, w); });
  const auto d = c.allocate({robot(0, {{0.6, 0.9}}, 0.0), robot(1, {{0.6, 0.8}}, 0.0)});
  EXPECT_EQ(d.used, BoundKind::Adaptive);
  EXPECT_FALSE(d.fell_back);
  ASSERT_EQ(script->seen_bounds.size(), 1u);
  EXPECT_EQ(script->seen_bounds[0], (std::vector<double>{0.9, 0.8}));
  // Provenance: adaptive rows carry their counts.
  ASSERT_EQ(d.problem.provenance.size(), 2u);
  EXPECT_TRUE(std::holds_alternative<alloc::AdaptiveProvenance>(d.problem.provenance[0]));
  EXPECT_EQ(std::get<alloc::AdaptiveProvenance>(d.problem.provenance[0]).n, 100u);
  EXPECT_EQ(Coordinator::assignment(d, alloc::RobotId(1)).distribution, (std::vector<double>{1.0, 0.0}));
}

TEST(SimCoordinator, ThresholdsKeepTheDecimalTheScenarioStates) {
  // 0.7 is certified as 7/10, not as the double 0.6999999999999999555910790149937383830547332763671875.
  auto script = std::make_shared<ScriptedSolver>(ScriptedSolver{0.0, {}, {}});
  Coordinator c({"t", "u", "v"}, {0.7, 0.9, 1e-5}, {"a"}, {},
                [script](const AllocationProblem& p, const Allocation* w) { return (*script)(p, w); });
  const auto d = c.allocate({robot(0, {{0.95, 0.95}, {0.95, 0.95}, {0.95, 0.95}}, 0.0)});
  ASSERT_EQ(d.problem.tasks.size(), 3u);
  EXPECT_EQ(d.problem.tasks[0].threshold.text, "0.7");
  EXPECT_EQ(d.problem.tasks[1].threshold.text, "0.9");
  EXPECT_EQ(d.problem.tasks[2].threshold.text, "1e-05");
  EXPECT_FALSE(alloc::validate(d.problem).has_value());
}

TEST(SimCoordinator, FallsBackToStaticWhenAdaptiveInfeasible) {
  auto script = std::make_shared<ScriptedSolver>(ScriptedSolver{0.5, {}, {}});
  Coordinator c({"t"}, {0.5}, {"a", "b"}, {},
                [script](const AllocationProblem& p, const Allocation* w) { return (*script)(p, w); });
  const auto d = c.allocate({robot(0, {{0.6, 0.1}}, 0.0), robot(1, {{0.7, 0.9}}, 0.0)});
  EXPECT_EQ(d.used, BoundKind::Static);
  EXPECT_TRUE(d.fell_back);
  ASSERT_EQ(script->seen_bounds.size(), 2u);
  EXPECT_EQ(script->seen_bounds[1], (std::vector<double>{0.6, 0.7}));
  EXPECT_TRUE(std::holds_alternative<alloc::StaticProvenance>(d.problem.provenance[0]));
}

TEST(SimCoordinator, BothInfeasibleIsAnError) {
  auto script = std::make_shared<ScriptedSolver>(ScriptedSolver{0.5, {}, {}});
  Coordinator c({"t"}, {0.5}, {"a"}, {},
                [script](const AllocationProblem& p, const Allocation* w) { return (*script)(p, w); });
  try {
    (void)c.allocate({robot(0, {{0.2, 0.1}}, 0.0)});
    FAIL() << "expected CoordinatorError";
  } catch (const CoordinatorError& e) {
    EXPECT_NE(std::string(e.what()).find("Assumption 2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("scripted"), std::string::npos) << e.what();
  }
}

TEST(SimCoordinator, StaticModeNeverTriesAdaptiveAndWarmStartsFollow) {
  auto script = std::make_shared<ScriptedSolver>(ScriptedSolver{0.5, {}, {}});
  CoordinatorOptions o;
  o.bounds = BoundKind::Static;
  Coordinator c({"t"}, {0.5}, {"a", "b"}, o,
                [script](const AllocationProblem& p, const Allocation* w) { return (*script)(p, w); });
  (void)c.allocate({robot(0, {{0.6, 0.99}}, 0.0), robot(1, {{0.7, 0.99}}, 0.0)});
  (void)c.allocate({robot(0, {{0.6, 0.99}}, 0.0), robot(1, {{0.7, 0.99}}, 0.0)});
  // A robot fewer (failure): the previous allocation has the wrong rows, so no warm start.
  (void)c.allocate({robot(1, {{0.7, 0.99}}, 0.0)});
  ASSERT_EQ(script->seen_bounds.size(), 3u);
  EXPECT_EQ(script->seen_bounds[0], (std::vector<double>{0.6, 0.7}));
  EXPECT_EQ(script->saw_warm, (std::vector<bool>{false, true, false}));
}

TEST(SimCoordinator, MalformedStatsAreRejected) {
  auto script = std::make_shared<ScriptedSolver>(ScriptedSolver{0.0, {}, {}});
  Coordinator c({"t"}, {0.5}, {"a"}, {},
                [script](const AllocationProblem& p, const Allocation* w) { return (*script)(p, w); });
  EXPECT_THROW((void)c.allocate({robot(3, {{0.6, 0.6}}, 0.0)}), std::invalid_argument);
  EXPECT_THROW((void)c.allocate({robot(0, {{0.6, 0.6}, {0.5, 0.5}}, 0.0)}), std::invalid_argument);
  EXPECT_THROW((void)c.allocate({robot(0, {{0.6, 0.6}}, 0.0), robot(0, {{0.6, 0.6}}, 0.0)}),
               std::invalid_argument);
  const AllocationSolver fn = [script](const AllocationProblem& p, const Allocation* w) {
    return (*script)(p, w);
  };
  EXPECT_THROW(Coordinator({"t"}, {0.5, 0.6}, {"a"}, {}, fn), std::invalid_argument);
  EXPECT_THROW(Coordinator({"t"}, {0.5}, {"a"}, {}, AllocationSolver{}), std::invalid_argument);
}

// The same paths with the real stochastic (Ipopt) solver: threshold 0.9 with two robots.
TEST(SimCoordinator, RealSolverFallbackAndError) {
  Coordinator c({"t"}, {0.9}, {"a", "b"}, {}, stochastic_solver());
  // Adaptive bounds 0.5 and 0.5 reach at most 1 − 0.25 = 0.75 < 0.9: infeasible. Static 0.8 and
  // 0.8 reach 0.96 ≥ 0.9: feasible.
  const auto d = c.allocate({robot(0, {{0.8, 0.5}}, 1.0, 0.0), robot(1, {{0.8, 0.5}}, 1.0, 0.0)});
  EXPECT_TRUE(d.fell_back);
  EXPECT_EQ(d.used, BoundKind::Static);
  // (4) holds for the returned allocation with the static bounds.
  const double q = (1 - d.allocation.at(0, 0) * 0.8) * (1 - d.allocation.at(1, 0) * 0.8);
  EXPECT_GE(1 - q, 0.9 - 1e-9);
  for (std::size_t i = 0; i < 2; ++i)
    EXPECT_NEAR(d.allocation.at(i, 0) + d.allocation.at(i, 1), 1.0, 1e-12);
  // Both infeasible: static 0.6 and 0.6 reach 0.84 < 0.9.
  EXPECT_THROW((void)c.allocate({robot(0, {{0.6, 0.5}}, 1.0), robot(1, {{0.6, 0.5}}, 1.0)}),
               CoordinatorError);
  // Adaptive feasible: used directly, and it frees mass for the virtual task compared with static.
  Coordinator c2({"t"}, {0.9}, {"a", "b"}, {}, stochastic_solver());
  const auto e = c2.allocate({robot(0, {{0.8, 0.99}}, 1.0, 0.0), robot(1, {{0.8, 0.99}}, 1.0, 0.0)});
  EXPECT_FALSE(e.fell_back);
  EXPECT_EQ(e.used, BoundKind::Adaptive);
  EXPECT_GT(e.allocation.at(0, 1) + e.allocation.at(1, 1), 0.5);
}

}  // namespace
}  // namespace twtlkit::fleet

namespace twtlkit::fleet {
namespace {

// The stop report of an infeasible allocation (Assumption 2 fails): per task 1 − Π(1 − L),
// hand-checked.
TEST(SimCoordinator, ShortfallNamesTheTasksAndHowFarShort) {
  // Task t: robots 0.5 and 0.5 reach at most 1 − 0.25 = 0.75 < 0.9 (short by 0.15); task u: 0.2,
  // 0.2 reach 0.36 ≥ 0.3, reachable alone.
  const alloc::AllocationProblem p = alloc::make_problem("p", {"t", "u"}, {0.9, 0.3}, {"a", "b"},
                                                         {1, 1, 0, 1, 1, 0}, {0.5, 0.2, 0.5, 0.2});
  const std::string s = shortfall(p);
  EXPECT_NE(s.find("task t reaches at most 0.75 with every robot on it, below P = 0.9 by 0.15"),
            std::string::npos)
      << s;
  EXPECT_EQ(s.find("task u"), std::string::npos) << s;
  // Tiny bounds keep their digits (issue 13 §5): 1 − (1 − 10⁻¹³)² ≈ 2·10⁻¹³, short by ≈ 0.5.
  const alloc::AllocationProblem tiny =
      alloc::make_problem("tiny", {"t"}, {0.5}, {"a", "b"}, {1, 0, 1, 0}, {1e-13, 1e-13});
  const std::string st = shortfall(tiny);
  EXPECT_NE(st.find("task t reaches at most 1.99999999999"), std::string::npos) << st;
  EXPECT_NE(st.find("e-13 with every robot on it, below P = 0.5 by 0.49999999999979"),
            std::string::npos)
      << st;
  // Every task reachable alone: said so, with the most each reaches.
  const alloc::AllocationProblem q =
      alloc::make_problem("q", {"t"}, {0.7}, {"a", "b"}, {1, 0, 1, 0}, {0.5, 0.5});
  EXPECT_NE(shortfall(q).find("every task is reachable alone (most reachable: t 0.75 (P = 0.7))"),
            std::string::npos)
      << shortfall(q);
  // And the coordinator's error carries it.
  Coordinator c({"t", "u"}, {0.9, 0.3}, {"a", "b"}, {}, stochastic_solver());
  RobotStats a{
      RobotId(0),
      mdp::MdpState(0),
      {TaskStats{1, 0.5, 0, 0.5, 0, 0, false, ""}, TaskStats{1, 0.2, 0, 0.2, 0, 0, false, ""}},
      0};
  RobotStats b = a;
  b.robot = RobotId(1);
  try {
    (void)c.allocate({a, b});
    FAIL() << "expected CoordinatorError";
  } catch (const CoordinatorError& e) {
    EXPECT_NE(std::string(e.what()).find("for the 2 robot(s) left: task t reaches at most 0.75"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace twtlkit::fleet
