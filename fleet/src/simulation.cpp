// The simulation set-up (scenario → static-bound tables) and its run in process (loop.hpp).
#include "twtlkit/fleet/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <mutex>
#include <stdexcept>

#include "static_bounds.hpp"
#include "twtlkit/fleet/loop.hpp"
#include "twtlkit/fleet/transport.hpp"
#include "twtlkit/mdp/grid_model.hpp"
#include "twtlkit/verify/scenario_bounds.hpp"

namespace twtlkit::fleet {

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// As `twtlkit bound` orders them: per robot, per task, one pi-eps entry; entries whose robots'
// types carry the same knowledge share one model (verify::share_models, "model_ref").
std::string write_static_bound_certificate(
    verify::ScenarioModels& models, const SimulationSetup& setup,
    const std::map<std::size_t, std::vector<verify::ScenarioBound>>& certified,
    const verify::CertificateSource& source) {
  const mdp::Scenario& scenario = models.scenario();
  std::vector<verify::BoundEntry> entries;
  for (std::size_t i = 0; i < scenario.robots.size(); ++i)
    for (std::size_t k = 0; k < scenario.tasks.size(); ++k)
      entries.push_back(verify::bound_entry(models, certified.at(scenario.robots[i].type)[k],
                                            verify::BoundPolicy::PiEps, i));
  verify::share_models(models, entries);
  // The claim names are those the robots report (TaskModel::static_initial): check, so a naming
  // change in verify cannot silently break every reference.
  for (std::size_t e = 0; e < entries.size(); ++e) {
    const std::size_t i = e / scenario.tasks.size(), k = e % scenario.tasks.size();
    const verify::BoundEntry& entry = entries[e];
    const TaskModel& tm = setup.models[i]->tasks[k];
    const verify::StaticBound& bound = certified.at(scenario.robots[i].type)[k].bound;
    for (std::size_t c = 0; c < entry.claims.size(); ++c)
      if (entry.model->state_name(entry.claims[c].initial) !=
          tm.static_initial.at(bound.starts[c].start.index()))
        throw std::logic_error("build_setup: claim " + entry.claims[c].start + " of robot " +
                               entry.robot + ", task " + entry.task +
                               " is named differently in the interval model");
  }
  return verify::write_bound_certificate(source, entries);
}

}  // namespace


SimulationSetup build_setup(const mdp::Scenario& scenario, const SetupOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  const bool certify = options.bound_certificate_source.has_value();
  SimulationSetup setup;
  setup.scenario_name = scenario.name;
  setup.episode_length = scenario.episode_length;
  setup.failures = scenario.failures;
  for (const mdp::Task& t : scenario.tasks) {
    setup.task_names.push_back(t.name);
    setup.thresholds.push_back(t.threshold);
  }
  // Alg. 1: grid models per type and DFAs per task, built once through the scenario's models.
  verify::ScenarioModels models(scenario);
  std::map<std::size_t, std::shared_ptr<const RobotModel>> by_type;
  // With a certificate: the static bounds with their interval models, per type and task, kept
  // until the certificate is written (the certificate's claims are these very numbers).
  std::map<std::size_t, std::vector<verify::ScenarioBound>> certified;
  for (std::size_t i = 0; i < scenario.robots.size(); ++i) {
    const mdp::Robot& r = scenario.robots[i];
    auto it = by_type.find(r.type);
    if (it == by_type.end()) {
      auto model = std::make_shared<RobotModel>();
      model->grid = models.grid(r.type);
      model->episode_length = scenario.episode_length;
      for (std::size_t k = 0; k < scenario.tasks.size(); ++k) {
        // Alg. 1 lines 3–6 and Alg. 2 line 6, as `twtlkit bound --from all --policy pi-eps`.
        verify::ScenarioBoundRequest request;
        request.robot = i;
        request.task = k;
        request.policy = verify::BoundPolicy::PiEps;  // the loop uses π^ε (Alg. 2)
        request.keep_models = certify;
        verify::ScenarioBound b = verify::scenario_bound(models, request);
        StaticBoundTable table = static_bound_table(b, model->grid->mdp);
        TaskModel tm{
            std::move(b.product.product), std::move(b.product.pi_eps), std::move(table.bound),
            std::move(table.initial),
            "static: robust reachability within T = " + std::to_string(scenario.episode_length) +
                " under pi^eps, epsilon_i = " + b.bound.epsilon.text};
        if (certify) certified[r.type].push_back(std::move(b));  // its bound (with the model) stays
        model->tasks.push_back(std::move(tm));
      }
      it = by_type.emplace(r.type, std::move(model)).first;
    }
    setup.robot_names.push_back(r.id);
    setup.models.push_back(it->second);
    const mdp::MdpState s = it->second->grid->state_at(r.start);
    if (!s.valid())
      throw std::invalid_argument("robot " + r.id + ": start cell " + mdp::to_string(r.start) +
                                  " is not a state of its grid model");
    setup.starts.push_back(s);
  }
  if (certify) setup.bound_certificate = write_static_bound_certificate(
                   models, setup, certified, *options.bound_certificate_source);
  setup.setup_seconds = seconds_since(t0);
  return setup;
}

mdp::Scenario duplicate_robots(const mdp::Scenario& scenario, std::size_t factor) {
  if (factor == 0) throw std::invalid_argument("duplicate_robots: factor must be at least 1");
  mdp::Scenario out = scenario;
  out.robots.clear();
  for (std::size_t f = 0; f < factor; ++f)
    for (const mdp::Robot& r : scenario.robots) {
      mdp::Robot copy = r;
      if (f > 0) copy.id += "#" + std::to_string(f + 1);
      out.robots.push_back(std::move(copy));
    }
  return out;
}


AllocationSolver stochastic_solver(alloc::SolveOptions base) {
  base.mode = alloc::Mode::Stochastic;
  return [base](const AllocationProblem& problem, const Allocation* warm) {
    alloc::SolveOptions o = base;
    if (warm) o.warm_start = *warm;
    // No lock here: the own interior-point solver is reentrant and every Ipopt call (creation, solve,
    // MUMPS init/terminate) is serialized inside alloc (ipopt.cpp).
    alloc::AllocationResult r = alloc::solve_allocation(problem, o);
    SolveReply reply;
    reply.feasible =
        r.status == alloc::SolveStatus::Optimal || r.status == alloc::SolveStatus::Feasible;
    reply.message = r.message;
    if (reply.feasible) reply.allocation = std::move(r.allocation);
    return reply;
  };
}

Replanner stochastic_replanner(alloc::SolveOptions base) {
  base.mode = alloc::Mode::Stochastic;
  // Remark 3 has one implementation, alloc::replan: the committed robots' rows are their realized
  // tasks (as replan_episode passes them), the free robots are re-allocated against residual
  // thresholds computed exactly, and the combined allocation is checked exactly on the full
  // problem.
  return [base](const AllocationProblem& problem, const alloc::ReplanRequest& request,
                const Allocation& current) {
    alloc::ReplanResult r = alloc::replan(problem, current, request, base);
    const bool ok = (r.result.status == alloc::SolveStatus::Optimal ||
                     r.result.status == alloc::SolveStatus::Feasible) &&
                    r.result.exactly_verified;
    ReplanReport report;
    if (ok) report.allocation = std::move(r.result.allocation);
    report.affected = std::move(r.affected_tasks);
    report.residual_thresholds = std::move(r.residual_thresholds);
    report.message = std::move(r.result.message);
    return report;
  };
}

ReplanRecord replan_episode(const Replanner& replanner, std::uint64_t episode,
                            AllocationDecision& decision, const std::vector<RobotId>& failed,
                            const std::vector<Role>& role_of, const std::vector<bool>& alive,
                            EpisodeRecord& record) {
  auto row_id = [](std::size_t row) { return alloc::RobotId(static_cast<std::uint32_t>(row)); };
  const std::size_t k_count = decision.problem.num_tasks();
  ReplanRecord out;
  out.episode = episode;
  out.failed = failed;
  alloc::ReplanRequest request;
  for (std::size_t row = 0; row < decision.robots.size(); ++row) {
    const RobotId i = decision.robots[row];
    if (std::find(failed.begin(), failed.end(), i) != failed.end())
      request.failed.push_back(row_id(row));
    else if (alive.at(i.index()) && role_of.at(i.index()).is_task())
      request.committed.push_back(row_id(row));
  }
  // The replanner sees the committed robots' rows as their realized (sampled) task.
  Allocation realized = decision.allocation;
  for (alloc::RobotId row : request.committed) {
    for (std::size_t k = 0; k <= k_count; ++k) realized.at(row.index(), k) = 0.0;
    realized.at(row.index(), role_of[decision.robots[row.index()].index()].task.index()) = 1.0;
  }
  const auto t0 = std::chrono::steady_clock::now();
  const double c0 = thread_cpu_seconds();
  ReplanReport report = replanner(decision.problem, request, realized);
  record.allocation_seconds += seconds_since(t0);
  record.allocation_cpu_seconds += thread_cpu_seconds() - c0;
  record.replanned = true;
  out.affected = std::move(report.affected);
  for (const alloc::ExactValue& v : report.residual_thresholds)
    out.residual_thresholds.push_back(v.text);
  out.message = std::move(report.message);
  out.feasible = report.allocation.has_value();
  if (report.allocation) decision.allocation = std::move(*report.allocation);
  return out;
}

SimulationResult run_simulation(const SimulationSetup& setup, const SimulationOptions& options,
                                const AllocationSolver& solver, const Replanner& replanner,
                                const EpisodeCallback& progress,
                                const CertificateSink& certificates) {
  // One loop for every transport (loop.hpp): here the robots are RobotNodes of this process.
  InProcessTransport robots(setup);
  return run_loop(setup, options, solver, robots, replanner, progress, certificates);
}

}  // namespace twtlkit::fleet
