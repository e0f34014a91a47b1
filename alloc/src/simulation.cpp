// One run of the bi-level loop (paper Alg. 3 around Alg. 2).
#include "twtlkit/alloc/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <mutex>
#include <stdexcept>

#include "static_bounds.hpp"
#include "twtlkit/automata/construct.hpp"
#include "twtlkit/logic/print.hpp"
#include "twtlkit/mdp/distance.hpp"
#include "twtlkit/mdp/grid_model.hpp"
#include "twtlkit/mdp/pi_eps.hpp"

namespace twtlkit::alloc {

namespace {
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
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
  // Alg. 1 line 2: one DFA per task, shared by every robot type.
  std::vector<automata::Dfa> dfas;
  dfas.reserve(scenario.tasks.size());
  for (const mdp::Task& t : scenario.tasks) dfas.push_back(automata::to_dfa(*t.formula));

  std::map<std::size_t, std::shared_ptr<const RobotModel>> by_type;
  // With a certificate: the static bounds with their interval models, per type and task, kept
  // until the certificate is written (the certificate's claims are these very numbers).
  std::map<std::size_t, std::vector<EveryStartBounds>> certified;
  for (const mdp::Robot& r : scenario.robots) {
    auto it = by_type.find(r.type);
    if (it == by_type.end()) {
      auto model = std::make_shared<RobotModel>();
      model->grid = std::make_shared<const mdp::GridModel>(mdp::build_grid_model(scenario, r.type));
      model->episode_length = scenario.episode_length;
      const mdp::LabeledMdp& m = model->grid->mdp;
      for (std::size_t k = 0; k < dfas.size(); ++k) {
        // Alg. 1 lines 3–6 and Alg. 2 line 6, as `twtlkit bound --from all` computes them.
        EveryStartBounds b =
            static_bounds_from_every_start(m, dfas[k], scenario.episode_length, certify);
        std::vector<double> bound = bound_per_state(b);
        std::vector<std::string> initial = claim_initial_per_state(b, m);
        TaskModel tm{
            std::move(b.product), std::move(b.policy), std::move(bound), std::move(initial),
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
  if (certify) {
    // As `twtlkit bound` orders them: per robot, per task. One entry per (type, task) carries the
    // model — or none, when an earlier type's model for the task is the same model (same
    // knowledge: mobility, ε_i) — and every other entry refers to it ("model_ref").
    std::vector<verify::BoundEntry> entries;
    std::map<std::pair<std::size_t, std::size_t>, std::size_t> owner_of;  // (type, task) → entry
    std::vector<std::size_t> owners;  // entries that carry their model
    for (std::size_t i = 0; i < scenario.robots.size(); ++i) {
      const mdp::Robot& r = scenario.robots[i];
      for (std::size_t k = 0; k < scenario.tasks.size(); ++k) {
        verify::BoundEntry e = static_bound_entry(certified.at(r.type)[k], *setup.models[i]->grid,
                                                  r.id, scenario.tasks[k].name,
                                                  logic::to_string(*scenario.tasks[k].formula));
        const auto key = std::make_pair(r.type, k);
        auto owner = owner_of.find(key);
        if (owner == owner_of.end()) {
          std::size_t index = entries.size();
          for (std::size_t o : owners)
            if (entries[o].task == e.task && same_model(entries[o], e)) {
              index = o;
              break;
            }
          if (index == entries.size()) owners.push_back(index);
          owner = owner_of.emplace(key, index).first;
        }
        if (owner->second != entries.size())
          refer_to_model(e, entries[owner->second], owner->second);
        // The claim names are those the robots report (TaskModel::static_initial): check, so a
        // naming change in verify cannot silently break every reference.
        const TaskModel& tm = setup.models[i]->tasks[k];
        const verify::StaticBound& bound = certified.at(r.type)[k].bound;
        for (std::size_t c = 0; c < e.claims.size(); ++c)
          if (e.model->state_name(e.claims[c].initial) !=
              tm.static_initial.at(bound.starts[c].start.index()))
            throw std::logic_error("build_setup: claim " + e.claims[c].start + " of robot " + r.id +
                                   ", task " + e.task +
                                   " is named differently in the interval model");
        entries.push_back(std::move(e));
      }
    }
    setup.bound_certificate =
        verify::write_bound_certificate(*options.bound_certificate_source, entries);
  }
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


AllocationSolver stochastic_solver(SolveOptions base) {
  base.mode = Mode::Stochastic;
  return [base](const AllocationProblem& problem, const Allocation* warm) {
    SolveOptions o = base;
    if (warm) o.warm_start = *warm;
    // No lock here: the own interior-point solver is reentrant and every Ipopt call (creation, solve,
    // MUMPS init/terminate) is serialized inside alloc (ipopt.cpp).
    AllocationResult r = solve_allocation(problem, o);
    SolveReply reply;
    reply.feasible = r.status == SolveStatus::Optimal || r.status == SolveStatus::Feasible;
    reply.message = r.message;
    if (reply.feasible) reply.allocation = std::move(r.allocation);
    return reply;
  };
}

Replanner stochastic_replanner(SolveOptions base) {
  base.mode = Mode::Stochastic;
  // Remark 3 on the realized commitments: the committed robots have already sampled their task k_i,
  // so task k is met by them with probability ≥ 1 − Π_{i committed to k} (1 − L[i][k]) (independent
  // robots). The uncommitted robots are re-allocated by problem (3) with the residual thresholds
  //   P'_k = 1 − (1 − P_k) / Π_{i committed to k} (1 − L[i][k])   (0 when already met),
  // which makes the combined team satisfy 1 − Π (1 − ·) ≥ P_k again (Proposition 4.1). Failed robots
  // are dropped. The residual thresholds are computed in floating point and rounded UP by a small
  // margin, so rounding can only make the plan more conservative.
  return [base](const AllocationProblem& problem, const std::vector<std::size_t>& failed_rows,
                const std::vector<std::size_t>& committed_rows,
                const Allocation& current) -> std::optional<Allocation> {
    const std::size_t n = problem.num_robots(), k_count = problem.num_tasks();
    std::vector<int> role(n, 0);  // 0 free, 1 committed, 2 failed
    for (std::size_t r : committed_rows) role.at(r) = 1;
    for (std::size_t r : failed_rows) role.at(r) = 2;
    // `current` gives each committed robot's row as its realized task (mass 1 on the sampled task,
    // as run_simulation passes it).
    std::vector<double> miss(k_count, 1.0);
    for (std::size_t i = 0; i < n; ++i)
      if (role[i] == 1)
        for (std::size_t k = 0; k < k_count; ++k)
          if (current.at(i, k) == 1.0) miss[k] *= 1.0 - problem.l(i, k);
    std::vector<std::string> task_names, robots;
    std::vector<double> thresholds, value, lower;
    std::vector<std::size_t> free_rows;
    for (std::size_t k = 0; k < k_count; ++k) {
      task_names.push_back(problem.tasks[k].name);
      const double pk = problem.tasks[k].threshold.value;
      double residual = miss[k] <= 0.0 ? 0.0 : 1.0 - (1.0 - pk) / miss[k];
      residual = residual <= 0.0 ? 0.0 : std::min(std::nextafter(residual + 1e-12, 2.0), 1.0);
      if (residual >= 1.0) return std::nullopt;  // no free robot set can reach it
      thresholds.push_back(residual);
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (role[i] != 0) continue;
      free_rows.push_back(i);
      robots.push_back(problem.robots[i]);
      for (std::size_t k = 0; k <= k_count; ++k) value.push_back(problem.v(i, k));
      for (std::size_t k = 0; k < k_count; ++k) lower.push_back(problem.l(i, k));
    }
    Allocation out = current;
    for (std::size_t i = 0; i < n; ++i)
      if (role[i] == 2) {
        for (std::size_t k = 0; k < k_count; ++k) out.at(i, k) = 0.0;
        out.at(i, k_count) = 1.0;
      }
    if (free_rows.empty()) {
      for (double t : thresholds)
        if (t > 0.0) return std::nullopt;
      return out;
    }
    const AllocationProblem sub =
        make_problem(problem.name + "-replan", task_names, thresholds, robots, value, lower);
    const AllocationResult r = solve_allocation(sub, base);
    if (r.status != SolveStatus::Optimal && r.status != SolveStatus::Feasible) return std::nullopt;
    for (std::size_t j = 0; j < free_rows.size(); ++j)
      for (std::size_t k = 0; k <= k_count; ++k) out.at(free_rows[j], k) = r.allocation.at(j, k);
    return out;
  };
}

SimulationResult run_simulation(const SimulationSetup& setup, const SimulationOptions& options,
                                const AllocationSolver& solver, const Replanner& replanner,
                                const EpisodeCallback& progress,
                                const CertificateSink& certificates) {
  const auto t_start = std::chrono::steady_clock::now();
  const std::size_t n_robots = setup.models.size();
  const std::size_t k_count = setup.task_names.size();
  CoordinatorOptions copts;
  copts.bounds = options.bounds;
  copts.warm_start = options.warm_start;
  copts.confidence = options.agent.confidence;
  copts.static_certificate = options.static_certificate;
  Coordinator coordinator(setup.task_names, setup.thresholds, setup.robot_names, copts, solver);

  std::vector<RobotAgent> agents;
  std::vector<mdp::Rng> streams;
  agents.reserve(n_robots);
  streams.reserve(n_robots);
  for (std::size_t i = 0; i < n_robots; ++i) {
    agents.emplace_back(static_cast<std::uint32_t>(i), setup.models[i], setup.starts[i],
                        options.agent);
    streams.push_back(mdp::make_stream(options.seed, options.iteration, i));
  }
  std::vector<bool> alive(n_robots, true);

  SimulationResult result;
  result.episodes.reserve(options.episodes);
  std::vector<RobotStats> stats;
  std::vector<std::size_t> task_of(n_robots);
  for (std::uint64_t e = 0; e < options.episodes; ++e) {
    // Alg. 3 lines 2–3: stats from every robot still alive.
    stats.clear();
    for (std::size_t i = 0; i < n_robots; ++i)
      if (alive[i]) stats.push_back(agents[i].stats());
    AllocationDecision decision = coordinator.allocate(stats);  // lines 4–6
    EpisodeRecord rec;
    rec.satisfied.assign(k_count, 0);
    rec.assigned.assign(n_robots, -1);
    rec.allocation_seconds = decision.solve_seconds;
    rec.allocation_cpu_seconds = decision.solve_cpu_seconds;
    rec.fell_back = decision.fell_back;

    // Alg. 2 line 11 for every live robot.
    for (std::size_t row = 0; row < decision.robots.size(); ++row) {
      const std::size_t i = decision.robots[row];
      task_of[i] = agents[i].sample_task(Coordinator::assignment(decision, row), streams[i]);
    }

    // Failures at this episode (Remark 3): the allocation was sent, then these robots fail; the
    // tasks they were committed to are re-planned among the robots that sampled the virtual task.
    std::vector<std::size_t> failed_rows;
    for (const mdp::Failure& f : setup.failures)
      if (f.episode == e && f.robot < n_robots && alive[f.robot]) {
        alive[f.robot] = false;
        for (std::size_t row = 0; row < decision.robots.size(); ++row)
          if (decision.robots[row] == f.robot) failed_rows.push_back(row);
      }
    if (!failed_rows.empty() && replanner) {
      std::vector<std::size_t> committed;
      for (std::size_t row = 0; row < decision.robots.size(); ++row) {
        const std::size_t i = decision.robots[row];
        if (alive[i] && task_of[i] < k_count) committed.push_back(row);
      }
      // The replanner sees the committed robots' rows as their realized (sampled) task.
      Allocation realized = decision.allocation;
      for (std::size_t row : committed) {
        for (std::size_t k = 0; k <= k_count; ++k) realized.at(row, k) = 0.0;
        realized.at(row, task_of[decision.robots[row]]) = 1.0;
      }
      const auto t0 = std::chrono::steady_clock::now();
      const double c0 = thread_cpu_seconds();
      std::optional<Allocation> again =
          replanner(decision.problem, failed_rows, committed, realized);
      rec.allocation_seconds += seconds_since(t0);
      rec.allocation_cpu_seconds += thread_cpu_seconds() - c0;
      rec.replanned = true;
      if (again) {
        decision.allocation = std::move(*again);
        for (std::size_t row = 0; row < decision.robots.size(); ++row) {
          const std::size_t i = decision.robots[row];
          if (alive[i] && task_of[i] == k_count)  // uncommitted: sample from the new plan
            task_of[i] = agents[i].sample_task(Coordinator::assignment(decision, row), streams[i]);
        }
      }
    }
    if (certificates && options.certificate_every > 0 && e % options.certificate_every == 0)
      certificates(e, decision);

    // Alg. 3 lines 7–8 / Alg. 2 lines 12–27.
    for (std::size_t i = 0; i < n_robots; ++i) {
      if (!alive[i]) continue;
      const EpisodeOutcome out = agents[i].run_episode(task_of[i], streams[i]);
      rec.assigned[i] = static_cast<std::int16_t>(out.task);
      rec.reward += out.reward;
      if (out.task < k_count && out.satisfied) rec.satisfied[out.task] = 1;
    }
    result.episodes.push_back(std::move(rec));
    if (progress) progress(e + 1);
  }
  result.wall_seconds = seconds_since(t_start);
  return result;
}

}  // namespace twtlkit::alloc
