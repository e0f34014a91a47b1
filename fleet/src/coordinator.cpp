// The coordinator of the bi-level loop (paper Alg. 3).
#include "twtlkit/fleet/coordinator.hpp"

#include <algorithm>
#include <ctime>

#include "twtlkit/alloc/certificate.hpp"
#include "twtlkit/alloc/solve.hpp"
#include "twtlkit/verify/confidence.hpp"
#include "twtlkit/verify/probability_text.hpp"

namespace twtlkit::fleet {

const char* bound_kind_name(BoundKind kind) {
  return kind == BoundKind::Static ? "static" : "adaptive";
}

Coordinator::Coordinator(std::vector<std::string> task_names, std::vector<double> thresholds,
                         std::vector<std::string> robot_names, CoordinatorOptions options,
                         AllocationSolver solver)
    : task_names_(std::move(task_names)),
      thresholds_(std::move(thresholds)),
      robot_names_(std::move(robot_names)),
      options_(options),
      solver_(std::move(solver)) {
  if (task_names_.size() != thresholds_.size())
    throw std::invalid_argument("Coordinator: " + std::to_string(task_names_.size()) +
                                " task names but " + std::to_string(thresholds_.size()) +
                                " thresholds");
  if (!solver_) throw std::invalid_argument("Coordinator: no solver");
}

AllocationProblem Coordinator::build_problem(const std::vector<RobotStats>& stats,
                                             BoundKind bounds) const {
  const std::size_t k_count = task_names_.size();
  std::vector<bool> seen(robot_names_.size(), false);
  std::vector<std::string> names;
  std::vector<double> value, lower;
  names.reserve(stats.size());
  value.reserve(stats.size() * (k_count + 1));
  lower.reserve(stats.size() * k_count);
  for (const RobotStats& s : stats) {
    if (!s.robot.valid() || s.robot.index() >= robot_names_.size() || seen[s.robot.index()])
      throw std::invalid_argument("Coordinator: stats of unknown or duplicate robot " +
                                  std::to_string(s.robot.value()));
    if (s.tasks.size() != k_count)
      throw std::invalid_argument("Coordinator: robot " + robot_names_[s.robot.index()] + " reports " +
                                  std::to_string(s.tasks.size()) + " tasks, expected " +
                                  std::to_string(k_count));
    seen[s.robot.index()] = true;
    names.push_back(robot_names_[s.robot.index()]);
    for (const TaskStats& t : s.tasks) {
      value.push_back(t.value);
      lower.push_back(bounds == BoundKind::Adaptive ? t.adaptive_bound : t.static_bound);
    }
    value.push_back(s.unassigned_value);
  }
  AllocationProblem problem =
      alloc::make_problem("episode", task_names_, thresholds_, std::move(names), value, lower);
  // P_k as the scenario states it (0.7, not the double 0.6999999999999999555…): the shortest decimal
  // that reads back as the same double, so (4) is certified against the specification's threshold.
  for (alloc::Task& task : problem.tasks) task.threshold.text = verify::shortest_decimal(task.threshold.value);
  // Provenance of every bound, so a certificate of this problem can be audited (issue 4).
  problem.provenance.reserve(stats.size() * k_count);
  const StaticBoundReference& cert = options_.static_certificate;
  for (const RobotStats& s : stats)
    for (std::size_t k = 0; k < k_count; ++k) {
      const TaskStats& t = s.tasks[k];
      if (bounds == BoundKind::Adaptive && t.from_data) {
        alloc::AdaptiveProvenance a;
        a.n = t.n;
        a.n_success = t.n_success;
        a.method = options_.confidence.method;
        a.z = verify::exact_decimal(options_.confidence.z);
        a.alpha = verify::exact_decimal(options_.confidence.alpha);
        problem.provenance.emplace_back(std::move(a));
      } else if (cert.certificate.empty()) {
        problem.provenance.emplace_back(alloc::StaticProvenance{});
      } else {
        // Without the claim's initial state the audit would compare with the entry's smallest
        // claim, which a correct bound need not meet: refuse instead of writing a wrong reference.
        if (t.static_initial.empty())
          throw std::invalid_argument(
              "Coordinator: robot " + robot_names_[s.robot.index()] + ", task " + task_names_[k] +
              ": static bound without its certificate claim's initial state");
        problem.provenance.emplace_back(alloc::StaticProvenance{cert.certificate, cert.sha256,
                                                         robot_names_[s.robot.index()], task_names_[k],
                                                         t.static_initial});
      }
    }
  return problem;
}

std::string shortfall(const AllocationProblem& problem) {
  // Per task the most it can reach, every robot on it alone: 1 − Π_i (1 − L[i][k]) (checked
  // exactly by alloc); a task below its threshold there cannot be met by any allocation.
  const alloc::InfeasibilityReport report = alloc::single_task_reachability(problem);
  // P_k as the scenario wrote it (the loop's problems carry that text); the long exact expansion
  // of a double becomes its shortest round-trip decimal (a requirement, not a computed bound).
  auto threshold_text = [](const alloc::Task& t) {
    return t.threshold.text.size() <= 20 ? t.threshold.text : verify::shortest_decimal(t.threshold.value);
  };
  std::string out;
  for (alloc::TaskId k : report.unreachable) {
    // Full precision (issue 13 §5): "at most" rounded up, the shortfall rounded down.
    const double reach = report.max_probability.at(k.index());
    const alloc::Task& task = problem.tasks[k.index()];
    out += (out.empty() ? "task " : "; task ") + task.name + " reaches at most " +
           verify::probability_text(reach, verify::Rounding::Up, 15) +
           " with every robot on it, below P = " + threshold_text(task) + " by " +
           verify::probability_text(task.threshold.value - reach, verify::Rounding::Down, 15);
  }
  if (out.empty())
    out = "every task is reachable alone (most reachable:";
  else
    return out;
  for (std::size_t k = 0; k < problem.num_tasks(); ++k)
    out += std::string(k ? ", " : " ") + problem.tasks[k].name + " " +
           verify::probability_text(report.max_probability.at(k), verify::Rounding::Up, 15) +
           " (P = " + threshold_text(problem.tasks[k]) + ")";
  return out + "), but the solver found no allocation meeting them all together";
}

double thread_cpu_seconds() {
  timespec ts{};
  if (clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts) != 0) return 0.0;
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

AllocationDecision Coordinator::allocate(const std::vector<RobotStats>& stats) {
  AllocationDecision d;
  d.robots.reserve(stats.size());
  for (const RobotStats& s : stats) d.robots.push_back(s.robot);

  // The warm start is usable only when the same robots are allocated (failures change the rows).
  const Allocation* warm =
      options_.warm_start && previous_ && previous_robots_ == d.robots ? &*previous_ : nullptr;
  const auto t0 = std::chrono::steady_clock::now();
  const double c0 = thread_cpu_seconds();
  auto elapsed = [&] {
    d.solve_cpu_seconds = thread_cpu_seconds() - c0;
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };

  std::string adaptive_message;
  if (options_.bounds == BoundKind::Adaptive) {  // line 4
    d.problem = build_problem(stats, BoundKind::Adaptive);
    SolveReply r = solver_(d.problem, warm);
    if (r.feasible) {
      d.allocation = std::move(r.allocation);
      d.used = BoundKind::Adaptive;
      d.solve_seconds = elapsed();
      previous_ = d.allocation;
      previous_robots_ = d.robots;
      return d;
    }
    adaptive_message = r.message;
    d.fell_back = true;
  }
  d.problem = build_problem(stats, BoundKind::Static);  // lines 5–6
  SolveReply r = solver_(d.problem, warm);
  d.solve_seconds = elapsed();
  if (!r.feasible) {
    std::string what =
        "allocation infeasible with the static lower bounds (Assumption 2 fails) for "
        "the " +
        std::to_string(stats.size()) + " robot(s) left: " + shortfall(d.problem);
    if (!r.message.empty()) what += "; solver: " + r.message;
    if (!adaptive_message.empty()) what += "; with the adaptive bounds: " + adaptive_message;
    throw CoordinatorError(what);
  }
  d.allocation = std::move(r.allocation);
  d.used = BoundKind::Static;
  previous_ = d.allocation;
  previous_robots_ = d.robots;
  return d;
}

Assignment Coordinator::assignment(const AllocationDecision& decision, alloc::RobotId row) {
  const Allocation& a = decision.allocation;
  if (!row.valid() || row.index() >= a.robots)
    throw std::out_of_range("Coordinator::assignment: row out of range");
  Assignment out;
  out.distribution.assign(a.p.begin() + static_cast<std::ptrdiff_t>(row.index() * a.columns),
                          a.p.begin() + static_cast<std::ptrdiff_t>((row.index() + 1) * a.columns));
  return out;
}

std::string decision_certificate(const AllocationDecision& d, const alloc::CertificateContext& source) {
  const alloc::ExactCheck check = alloc::check_allocation_exact(d.problem, d.allocation);
  if (!check.rows_ok || !check.constraints_ok)
    throw std::logic_error("decision_certificate: the allocation of episode problem '" +
                           d.problem.name + "' fails the exact check of (3c), (3d), (4)");
  // What the loop knows of its own decision; the audit re-checks everything but these claims.
  alloc::AllocationResult r;
  r.status = alloc::SolveStatus::Feasible;
  r.mode = alloc::Mode::Stochastic;
  r.allocation = d.allocation;
  r.objective = alloc::objective_value(d.problem, d.allocation);
  r.solve_seconds = d.solve_seconds;
  r.message = std::string("bi-level loop: solved with the ") + bound_kind_name(d.used) +
              " lower bounds" + (d.fell_back ? " (adaptive were infeasible)" : "");
  return alloc::write_allocation_certificate(d.problem, r, source);
}

}  // namespace twtlkit::fleet
