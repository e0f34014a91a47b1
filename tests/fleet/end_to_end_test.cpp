// Seeded end-to-end runs of the bi-level loop on the small scenario: satisfaction rates at or above
// the thresholds (statistical margin below), determinism across thread counts, failures and
// re-planning, and the CSV/summary outputs.
#include <gtest/gtest.h>

#include <cmath>
#include <regex>

#include "fleet_test_util.hpp"
#include "twtlkit/fleet/case_study.hpp"

namespace twtlkit::fleet {
namespace {

using testing::small_setup;

// Margin. If every episode's allocation satisfies (4) with valid lower bounds, then given the past,
// episode j satisfies task k with probability ≥ P_k (Theorem 4.6). The successes minus P_k per
// episode form a submartingale with bounded increments, so by the Azuma–Hoeffding inequality
// P(rate over n episodes < P_k − δ) ≤ exp(−2 n δ²). We pool the iterations (n = E·M) and choose
// δ for a failure probability of 1e-6 per task: δ = sqrt(ln(1e6) / (2n)). (Adaptive bounds hold
// only with the confidence of the interval, which the seeded run makes a fixed outcome anyway.)
double margin(std::uint64_t n) { return std::sqrt(std::log(1e6) / (2.0 * static_cast<double>(n))); }

TEST(SimEndToEnd, RatesMeetThresholdsUnderBothBoundKinds) {
  CaseOneOptions o;
  // n = 4000 pooled episodes per bound kind: δ ≈ 0.042 (an allocation takes ~0.3 ms here).
  o.episodes = 2000;
  o.iterations = 2;
  o.threads = 2;
  o.seed = 2024;
  o.agent.confidence.switch_after = 20;
  const CaseOneResult r = run_case_one(small_setup(), o, stochastic_solver());
  ASSERT_EQ(r.runs.size(), 2u);
  const double d = margin(o.episodes * o.iterations);
  for (const RunSummary& run : r.runs) {
    ASSERT_EQ(run.tasks.size(), 2u);
    for (const TaskRate& t : run.tasks)
      EXPECT_GE(t.rate_mean, t.threshold - d)
          << bound_kind_name(run.bounds) << " " << t.name << " rate " << t.rate_mean;
    EXPECT_EQ(run.reward_curve.size(), o.episodes);
    EXPECT_GT(run.allocation_seconds_mean, 0.0);
  }
  // Outputs are well-formed.
  const std::string rates = rates_csv(r);
  EXPECT_EQ(std::count(rates.begin(), rates.end(), '\n'), 1 + 2 * 2);
  const std::string rewards = rewards_csv(r);
  EXPECT_EQ(std::count(rewards.begin(), rewards.end(), '\n'), 1 + 2000);
  EXPECT_NE(case_one_summary(r).find("shuttle"), std::string::npos);
  // Shares per window sum to 1 for every robot.
  for (const RunSummary& run : r.runs)
    for (const auto& w : run.shares)
      for (const auto& robot : w) {
        double s = 0;
        for (double x : robot) s += x;
        EXPECT_NEAR(s, 1.0, 1e-9);
      }
}

TEST(SimEndToEnd, SameNumbersWhateverTheThreadCount) {
  CaseOneOptions o;
  o.episodes = 40;
  o.iterations = 2;
  o.bounds = {BoundKind::Adaptive};
  o.agent.confidence.switch_after = 5;  // so the adaptive bounds switch within the short run
  o.seed = 77;
  o.threads = 1;
  const CaseOneResult one = run_case_one(small_setup(), o, stochastic_solver());
  o.threads = 2;
  const CaseOneResult two = run_case_one(small_setup(), o, stochastic_solver());
  EXPECT_EQ(one.iteration_rates, two.iteration_rates);
  EXPECT_EQ(one.iteration_rewards, two.iteration_rewards);
  for (std::size_t r = 0; r < one.runs.size(); ++r) {
    EXPECT_EQ(one.runs[r].reward_curve, two.runs[r].reward_curve);
    EXPECT_EQ(one.runs[r].shares, two.runs[r].shares);
  }
  // A different seed gives different numbers (the streams are really used).
  o.seed = 78;
  const CaseOneResult other = run_case_one(small_setup(), o, stochastic_solver());
  EXPECT_NE(one.iteration_rewards, other.iteration_rewards);
}

TEST(SimEndToEnd, FailedRobotIsRemovedAndTasksReplanned) {
  SimulationSetup setup = small_setup();
  setup.failures = {{2, 40}};  // g2 fails at episode 40
  SimulationOptions so;
  so.episodes = 60;
  so.seed = 5;
  const SimulationResult r =
      run_simulation(setup, so, stochastic_solver(), stochastic_replanner());
  ASSERT_EQ(r.episodes.size(), 60u);
  for (std::uint64_t e = 0; e < 60; ++e) {
    if (e < 40) EXPECT_NE(r.episodes[e].assigned[2].kind, RoleKind::Failed) << e;
    else EXPECT_EQ(r.episodes[e].assigned[2], Role::failed()) << e;
    EXPECT_EQ(r.episodes[e].replanned, e == 40) << e;
  }
  ASSERT_EQ(r.failures.size(), 1u);
  EXPECT_EQ(r.failures[0].robot, RobotId(2));
  EXPECT_EQ(r.failures[0].episode, 40u);
  ASSERT_EQ(r.replans.size(), 1u);
  EXPECT_EQ(r.replans[0].episode, 40u);
  EXPECT_EQ(r.replans[0].failed, std::vector<RobotId>{RobotId(2)});
}

TEST(SimEndToEnd, ReplannerKeepsCommittedRowsDropsFailedOnesAndMeetsFourExactly) {
  // Three robots, one task P = 0.9: robot 0 committed to the task (realized row), robot 1 failed,
  // robot 2 free. Robot 0 alone reaches 0.8 < 0.9, so the free robot must take up the rest:
  // 1 − 0.2·(1 − p·0.75) ≥ 0.9 needs p ≥ 2/3.
  const alloc::AllocationProblem problem = alloc::make_problem(
      "replan", {"t"}, {0.9}, {"a", "b", "c"}, {1, 0, 1, 0, 0, 5}, {0.8, 0.9, 0.75});
  Allocation current{3, 2, {1.0, 0.0, 1.0, 0.0, 0.0, 1.0}};
  alloc::ReplanRequest request;
  request.failed = {alloc::RobotId(1)};
  request.committed = {alloc::RobotId(0)};
  const ReplanReport report = stochastic_replanner()(problem, request, current);
  const std::optional<Allocation>& again = report.allocation;
  // The residual threshold for the free robot: 1 − (1 − 0.9)/(1 − 0.8) = 0.5, rounded up.
  ASSERT_EQ(report.residual_thresholds.size(), 1u);
  EXPECT_GE(report.residual_thresholds[0].value, 0.5);
  EXPECT_LE(report.residual_thresholds[0].value, 0.5 + 1e-15);
  ASSERT_EQ(report.affected.size(), 1u);
  ASSERT_TRUE(again.has_value());
  EXPECT_EQ(again->at(0, 0), 1.0);  // committed: unchanged
  EXPECT_EQ(again->at(1, 0), 0.0);  // failed: the virtual task
  EXPECT_EQ(again->at(1, 1), 1.0);
  EXPECT_GE(again->at(2, 0), 2.0 / 3.0 - 1e-9);
  const alloc::ExactCheck check = alloc::check_allocation_exact(problem, *again);
  EXPECT_TRUE(check.rows_ok && check.constraints_ok);
  // Without the free robot the task cannot be met: no re-plan.
  alloc::ReplanRequest none = request;
  none.failed.push_back(alloc::RobotId(2));
  EXPECT_FALSE(stochastic_replanner()(problem, none, current).allocation.has_value());
}

TEST(SimEndToEnd, CertificatesEveryKthEpisode) {
  SimulationOptions so;
  so.episodes = 25;
  so.certificate_every = 10;
  std::vector<std::uint64_t> at;
  const SimulationResult r = run_simulation(
      small_setup(), so, stochastic_solver(), {}, {},
      [&](std::uint64_t e, const AllocationDecision& d) {
        at.push_back(e);
        EXPECT_EQ(d.problem.num_robots(), 3u);
        EXPECT_EQ(d.allocation.robots, 3u);
      });
  EXPECT_EQ(at, (std::vector<std::uint64_t>{0, 10, 20}));
}

}  // namespace
}  // namespace twtlkit::fleet

// Issue 13 §5: the rates in rates.csv and the summary keep their digits (rounded down), so a rate
// of 1 − 10⁻¹⁰ is not printed as 1 and one of 10⁻¹³ not as 0; thresholds print as written.
namespace twtlkit::fleet {

TEST(CaseStudyText, RatesKeepFullPrecision) {
  CaseOneResult r;
  r.episodes = 10;
  r.iterations = 1;
  r.early_episodes = 5;
  r.task_names = {"t"};
  r.robot_names = {"r1"};
  RunSummary run;
  TaskRate t;
  t.name = "t";
  t.threshold = 0.955;
  t.rate_mean = 1.0 - 1e-10;
  t.min_rate = 1.0 - 1e-10;
  t.early_mean = 1e-13;
  run.tasks.push_back(t);
  r.runs.push_back(run);
  const std::string csv = rates_csv(r);
  // The double nearest 1 − 10⁻¹⁰ lies just below it: 0.99999999989999999…
  EXPECT_NE(csv.find(",0.99999999989999999,"), std::string::npos) << csv;
  EXPECT_EQ(csv.find(",1.0"), std::string::npos) << csv;
  EXPECT_TRUE(std::regex_search(csv, std::regex(",[0-9](\\.[0-9]+)?e-1[34],"))) << csv;
  const std::string summary = case_one_summary(r);
  EXPECT_NE(summary.find("P_k=0.955  rate 0.999999999899999 "), std::string::npos) << summary;
  EXPECT_EQ(summary.find("1.0000"), std::string::npos) << summary;
  EXPECT_EQ(summary.find("0.0000 ±"), std::string::npos) << summary;
}

}  // namespace twtlkit::fleet
