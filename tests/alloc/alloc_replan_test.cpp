// Re-planning (Remark 3): failed robots drop out, committed rows are kept, the free robots are
// re-allocated, and the combined allocation satisfies (4) exactly on the full problem.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "twtlkit/alloc/generate.hpp"
#include "twtlkit/alloc/solve.hpp"

namespace {

using namespace twtlkit::alloc;

double reach(const AllocationProblem& p, const Allocation& a, std::size_t k) {
  long double prod = 1;
  for (std::size_t i = 0; i < p.num_robots(); ++i) prod *= 1.0L - a.at(i, k) * p.l(i, k);
  return static_cast<double>(1.0L - prod);
}

TEST(Replan, FailedRobotIsReplacedByUncommittedOnes) {
  const auto p = case2_instance(2, 21);
  SolveOptions o;
  const auto first = solve_allocation(p, o);
  ASSERT_EQ(first.status, SolveStatus::Feasible);
  const std::size_t n = p.num_robots(), k_count = p.num_tasks();
  // The robot carrying the most TWTL mass fails; the next two busiest are committed.
  std::vector<std::pair<double, std::size_t>> load;
  for (std::size_t i = 0; i < n; ++i) load.push_back({1.0 - first.allocation.at(i, k_count), i});
  std::sort(load.rbegin(), load.rend());
  ASSERT_GT(load[0].first, 0.5);
  ReplanRequest req;
  req.failed.push_back(RobotId(static_cast<std::uint32_t>(load[0].second)));
  req.committed.push_back(RobotId(static_cast<std::uint32_t>(load[1].second)));
  req.committed.push_back(RobotId(static_cast<std::uint32_t>(load[2].second)));
  const auto out = replan(p, first.allocation, req, o);
  ASSERT_EQ(out.result.status, SolveStatus::Feasible) << out.result.message;
  EXPECT_TRUE(out.result.exactly_verified);
  EXPECT_FALSE(out.affected_tasks.empty());
  const auto& a = out.result.allocation;
  // Failed row is the virtual task; committed rows unchanged.
  EXPECT_EQ(a.at(load[0].second, k_count), 1.0);
  for (std::size_t j : {load[1].second, load[2].second})
    for (std::size_t k = 0; k <= k_count; ++k) EXPECT_EQ(a.at(j, k), first.allocation.at(j, k));
  EXPECT_EQ(out.reallocated.size(), n - 3);
  const auto check = check_allocation_exact(p, a);
  EXPECT_TRUE(check.rows_ok && check.constraints_ok);
  for (std::size_t k = 0; k < k_count; ++k) EXPECT_GE(reach(p, a, k), p.tasks[k].threshold.value - 1e-12);
}

TEST(Replan, NoAffectedTaskKeepsTheAllocation) {
  const auto p = case2_instance(2, 22);
  const auto first = solve_allocation(p, SolveOptions{});
  ASSERT_EQ(first.status, SolveStatus::Feasible);
  // A robot with no TWTL mass fails: nothing to do.
  std::size_t idle = p.num_robots();
  for (std::size_t i = 0; i < p.num_robots(); ++i)
    if (first.allocation.at(i, p.num_tasks()) == 1.0) idle = i;
  if (idle == p.num_robots()) GTEST_SKIP() << "every robot works on some task";
  ReplanRequest req;
  req.failed.push_back(RobotId(static_cast<std::uint32_t>(idle)));
  const auto out = replan(p, first.allocation, req, SolveOptions{});
  EXPECT_TRUE(out.affected_tasks.empty());
  EXPECT_EQ(out.result.allocation.p, first.allocation.p);
}

TEST(Replan, EveryoneCommittedOrFailedIsInfeasible) {
  const auto p = case2_instance(1, 23);
  const auto first = solve_allocation(p, SolveOptions{});
  ASSERT_EQ(first.status, SolveStatus::Feasible);
  ReplanRequest req;
  std::size_t busiest = 0;
  for (std::size_t i = 0; i < p.num_robots(); ++i)
    if (first.allocation.at(i, p.num_tasks()) < first.allocation.at(busiest, p.num_tasks())) busiest = i;
  req.failed.push_back(RobotId(static_cast<std::uint32_t>(busiest)));
  for (std::size_t i = 0; i < p.num_robots(); ++i)
    if (i != busiest) req.committed.push_back(RobotId(static_cast<std::uint32_t>(i)));
  const auto out = replan(p, first.allocation, req, SolveOptions{});
  EXPECT_EQ(out.result.status, SolveStatus::Infeasible);
  EXPECT_TRUE(out.result.allocation.p.empty());
}

TEST(Replan, RejectsBadIds) {
  const auto p = case2_instance(1, 24);
  const auto first = solve_allocation(p, SolveOptions{});
  ReplanRequest req;
  req.failed.push_back(RobotId(999));
  EXPECT_THROW((void)replan(p, first.allocation, req, SolveOptions{}), std::invalid_argument);
}

}  // namespace
