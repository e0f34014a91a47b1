// Re-planning after robot failures (paper Remark 3; see solve.hpp).
#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

#include "exact.hpp"
#include "twtlkit/alloc/solve.hpp"

namespace twtlkit::alloc {

ReplanResult replan(const AllocationProblem& p, const Allocation& current, const ReplanRequest& request,
                    const SolveOptions& options) {
  if (auto e = validate(p)) throw std::invalid_argument(*e);
  const std::size_t n = p.num_robots(), k_count = p.num_tasks(), cols = k_count + 1;
  if (current.robots != n || current.columns != cols || current.p.size() != n * cols)
    throw std::invalid_argument("replan: current allocation does not match the problem");
  std::set<std::size_t> failed, committed;
  for (auto r : request.failed) {
    if (r.index() >= n) throw std::invalid_argument("replan: failed robot id out of range");
    failed.insert(r.index());
  }
  for (auto r : request.committed) {
    if (r.index() >= n) throw std::invalid_argument("replan: committed robot id out of range");
    if (!failed.count(r.index())) committed.insert(r.index());
  }
  ReplanResult out;
  // The allocation without the failed robots: their rows become the virtual task.
  Allocation base = current;
  for (auto i : failed) {
    for (std::size_t k = 0; k < k_count; ++k) base.at(i, k) = 0.0;
    base.at(i, k_count) = 1.0;
  }
  const auto exact = detail::exact_problem(p);
  const auto after = detail::exact_margins(exact, base);
  for (std::size_t k = 0; k < k_count; ++k)
    if (after[k] < 0) out.affected_tasks.push_back(TaskId(static_cast<std::uint32_t>(k)));

  std::vector<std::size_t> free_robots;
  for (std::size_t i = 0; i < n; ++i)
    if (!failed.count(i) && !committed.count(i)) free_robots.push_back(i);

  if (out.affected_tasks.empty()) {
    out.result.mode = options.mode;
    out.result.status = SolveStatus::Feasible;
    out.result.allocation = base;
    out.result.message = "no task is affected by the failures; allocation kept";
  } else if (free_robots.empty()) {
    out.result.mode = options.mode;
    out.result.status = SolveStatus::Infeasible;
    out.result.message = "tasks are affected but no uncommitted robot is available";
    out.result.infeasibility = single_task_reachability(p);
    return out;
  } else {
    // Sub-problem on the free robots with residual thresholds
    //   P'_k = 1 − (1 − P_k) / C_k,   C_k = Π_{committed} (1 − P·L),
    // so that Π_free (1 − P·L) ≤ 1 − P'_k  ⇔  Π_all (1 − P·L) ≤ 1 − P_k. Negative P'_k → 0 (vacuous).
    // Unaffected tasks are kept in the sub-problem (the free robots keep covering them as needed).
    AllocationProblem sub;
    sub.name = p.name + "-replan";
    for (std::size_t k = 0; k < k_count; ++k) {
      detail::Q c(1);
      for (auto i : committed) c *= detail::Q(1) - detail::Q(base.at(i, k)) * exact.l[k][i];
      detail::Q residual = c == 0 ? detail::Q(0) : detail::Q(detail::Q(1) - (detail::Q(1) - exact.threshold[k]) / c);
      if (residual < 0) residual = 0;
      // Round the residual UP to a 4·10^-17-fine decimal so the text stays short and the guarantee holds.
      const double up = std::nextafter(detail::to_double(residual), 2.0);
      detail::Q rq = residual == 0 ? detail::Q(0) : detail::Q(up);
      if (rq < residual) rq = residual;  // paranoia: never below the exact residual
      sub.tasks.push_back(Task{p.tasks[k].name, ExactValue{detail::to_double(rq), detail::q_text(rq)}});
    }
    for (const Task& t : sub.tasks) out.residual_thresholds.push_back(t.threshold);
    for (auto i : free_robots) {
      sub.robots.push_back(p.robots[i]);
      for (std::size_t k = 0; k < cols; ++k) sub.value.push_back(p.value[i * cols + k]);
      for (std::size_t k = 0; k < k_count; ++k) sub.lower_bound.push_back(p.lower_bound[i * k_count + k]);
    }
    for (const auto& t : sub.tasks)
      if (t.threshold.value >= 1.0) {
        out.result.mode = options.mode;
        out.result.status = SolveStatus::Infeasible;
        out.result.message = "committed robots leave a residual threshold of 1 for task " + t.name;
        return out;
      }
    SolveOptions sub_options = options;
    if (sub_options.warm_start) {
      Allocation w{free_robots.size(), cols, {}};
      for (auto i : free_robots)
        for (std::size_t k = 0; k < cols; ++k) w.p.push_back(current.at(i, k));
      sub_options.warm_start = w;
    }
    AllocationResult sub_result = solve_allocation(sub, sub_options);
    out.result = sub_result;
    if (sub_result.status != SolveStatus::Optimal && sub_result.status != SolveStatus::Feasible) {
      out.result.allocation = Allocation{};
      out.result.message = "re-planning sub-problem: " + sub_result.message;
      return out;
    }
    out.result.allocation = base;
    for (std::size_t j = 0; j < free_robots.size(); ++j)
      for (std::size_t k = 0; k < cols; ++k) out.result.allocation.at(free_robots[j], k) = sub_result.allocation.at(j, k);
    for (auto i : free_robots) out.reallocated.push_back(RobotId(static_cast<std::uint32_t>(i)));
    out.result.message = "re-planned " + std::to_string(free_robots.size()) + " uncommitted robot(s): " + sub_result.message;
  }
  // The combined allocation is checked on the FULL problem; never reported unless it holds exactly.
  const auto check = check_allocation_exact(p, out.result.allocation);
  out.result.task_margin = check.margin;
  out.result.exactly_verified = check.rows_ok && check.constraints_ok;
  out.result.objective = objective_value(p, out.result.allocation);
  out.result.upper_bound.reset();
  out.result.gap.reset();
  out.result.task_probability.assign(k_count, 0.0);
  for (std::size_t k = 0; k < k_count; ++k) {
    double log_prod = 0.0;
    for (std::size_t i = 0; i < n; ++i) log_prod += std::log1p(-out.result.allocation.at(i, k) * p.l(i, k));
    out.result.task_probability[k] = -std::expm1(log_prod);
  }
  if (!out.result.exactly_verified) {
    out.result.status = SolveStatus::Unknown;
    out.result.allocation = Allocation{};
    out.result.message += "; combined allocation failed the exact check, withheld";
  } else if (out.result.status == SolveStatus::Optimal) {
    out.result.status = SolveStatus::Feasible;  // optimal for the sub-problem only
  }
  return out;
}

}  // namespace twtlkit::alloc
