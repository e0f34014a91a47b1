// One run of the bi-level loop over a transport (loop.hpp).
#include "twtlkit/fleet/loop.hpp"

#include <chrono>
#include <optional>
#include <stdexcept>

namespace twtlkit::fleet {

namespace {
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

RunParameters run_parameters(const fleet::SimulationSetup& setup,
                             const fleet::SimulationOptions& options, std::string scenario_sha256) {
  RunParameters run;
  run.scenario_name = setup.scenario_name;
  run.scenario_sha256 = std::move(scenario_sha256);
  run.iteration = options.iteration;
  run.seed = options.seed;
  run.episodes = options.episodes;
  run.bounds = options.bounds;
  run.agent = options.agent;
  run.task_names = setup.task_names;
  run.thresholds = setup.thresholds;
  run.robot_ids = setup.robot_names;
  return run;
}

fleet::SimulationResult run_loop(const fleet::SimulationSetup& setup,
                                 const fleet::SimulationOptions& options,
                                 const fleet::AllocationSolver& solver, Transport& transport,
                                 const fleet::Replanner& replanner,
                                 const fleet::EpisodeCallback& progress,
                                 const fleet::CertificateSink& certificates) {
  const auto t_start = std::chrono::steady_clock::now();
  const std::size_t n_robots = setup.models.size();
  const std::size_t k_count = setup.task_names.size();
  if (!setup.failures.empty() && !transport.can_commit())
    throw std::logic_error("the scenario scripts robot failures, which need a transport that can "
                           "commit (the in-process one); over DDS robots fail for real");
  CoordinatorOptions copts;
  copts.bounds = options.bounds;
  copts.warm_start = options.warm_start;
  copts.confidence = options.agent.confidence;
  copts.static_certificate = options.static_certificate;
  Coordinator coordinator(setup.task_names, setup.thresholds, setup.robot_names, copts, solver);
  transport.begin_run(run_parameters(setup, options));
  std::vector<bool> alive(n_robots, true);

  SimulationResult result;
  result.episodes.reserve(options.episodes);
  std::vector<Role> role_of(n_robots);
  auto row_id = [](std::size_t row) { return alloc::RobotId(static_cast<std::uint32_t>(row)); };
  // What the transport found out (robot processes that died, left or came back), as of episode e.
  auto take_events = [&](std::uint64_t e) {
    TransportEvents ev = transport.take_events();
    std::vector<RobotId> failed;
    for (fleet::FailureRecord& f : ev.failed) {
      if (!alive.at(f.robot.index())) continue;
      alive[f.robot.index()] = false;
      f.episode = e;
      failed.push_back(f.robot);
      result.failures.push_back(std::move(f));
    }
    for (fleet::RestartRecord& r : ev.rejoined) {
      alive.at(r.robot.index()) = true;
      r.episode = e;
      result.restarts.push_back(std::move(r));
    }
    return failed;
  };
  for (std::uint64_t e = 0; e < options.episodes; ++e) {
    const std::vector<RobotStats> stats = transport.stats(e, alive);  // Alg. 3 lines 2–3
    // Failed before sending their stats: allocated nothing from e on.
    const std::vector<RobotId> gone = take_events(e);
    if (stats.empty()) {
      result.stopped = "episode " + std::to_string(e) + ": no robot is left";
      break;
    }
    AllocationDecision decision;
    try {
      decision = coordinator.allocate(stats);  // lines 4–6, among the robots left
    } catch (const CoordinatorError& error) {
      result.stopped = "episode " + std::to_string(e) + ": " + error.what();
      break;
    }
    if (!gone.empty()) {
      // Nothing of episode e was committed when these robots were found dead, so Remark 3's
      // re-planning is the allocation itself among the robots left: residual thresholds = P_k.
      ReplanRecord replan;
      replan.episode = e;
      replan.failed = gone;
      for (const alloc::Task& t : decision.problem.tasks)
        replan.residual_thresholds.push_back(t.threshold.text);
      replan.feasible = replan.executed = true;
      replan.message = "allocated among the " + std::to_string(stats.size()) +
                       " robot(s) left before episode " + std::to_string(e) +
                       " (nothing committed yet: the residual thresholds are the P_k), " +
                       bound_kind_name(decision.used) + " bounds";
      result.replans.push_back(std::move(replan));
    }
    EpisodeRecord rec;
    rec.satisfied.assign(k_count, 0);
    rec.assigned.assign(n_robots, Role::failed());
    rec.allocation_seconds = decision.solve_seconds;
    rec.allocation_cpu_seconds = decision.solve_cpu_seconds;
    rec.fell_back = decision.fell_back;
    auto assignment_of = [&](std::size_t row) {
      const RobotId i = decision.robots[row];
      return AssignmentMessage{e, setup.robot_names[i.index()], i.value(),
                               Coordinator::assignment(decision, row_id(row)), decision.used,
                               decision.fell_back};
    };
    std::vector<AssignmentMessage> assignments;
    assignments.reserve(decision.robots.size());
    for (std::size_t row = 0; row < decision.robots.size(); ++row) assignments.push_back(assignment_of(row));

    std::vector<RobotId> scripted;
    for (const mdp::Failure& f : setup.failures)
      if (f.episode == e && f.robot < n_robots && alive[f.robot])
        scripted.push_back(RobotId(static_cast<std::uint32_t>(f.robot)));
    std::vector<EpisodeOutcome> outcomes;
    if (scripted.empty()) {
      if (certificates && options.certificate_every > 0 && e % options.certificate_every == 0)
        certificates(e, decision);
      outcomes = transport.execute(e, assignments);  // Alg. 3 line 7, Alg. 2 lines 10–27
      // Robots that died during the episode (their outcome never came): Remark 3 on this episode's
      // plan with the others' realized roles. Every live robot has already run, so the re-plan
      // records what the failure cost (affected tasks, residual thresholds) and is not executed;
      // the next episode is allocated among the robots left.
      const std::vector<RobotId> died = take_events(e);
      if (!died.empty() && replanner) {
        for (const EpisodeOutcome& out : outcomes) role_of[out.robot.index()] = out.role;
        result.replans.push_back(
            fleet::replan_episode(replanner, e, decision, died, role_of, alive, rec));
      }
    } else {
      // Remark 3: the allocation was sent and every robot sampled its task; then these robots fail,
      // and the tasks they were committed to are re-planned among the robots that sampled the
      // virtual task.
      const std::vector<Role> sampled = transport.commit(assignments);
      for (std::size_t row = 0; row < decision.robots.size(); ++row)
        role_of[decision.robots[row].index()] = sampled[row];
      for (RobotId i : scripted) {
        alive[i.index()] = false;
        result.failures.push_back({i, e, "scripted by the scenario"});
      }
      if (replanner) {
        ReplanRecord replan =
            fleet::replan_episode(replanner, e, decision, scripted, role_of, alive, rec);
        if (replan.feasible) {
          replan.executed = true;
          std::vector<AssignmentMessage> resample;
          std::vector<std::size_t> resampled_robots;
          for (std::size_t row = 0; row < decision.robots.size(); ++row) {
            const std::size_t i = decision.robots[row].index();
            if (alive[i] && !role_of[i].is_task()) {  // uncommitted: sample from the new plan
              resample.push_back(assignment_of(row));
              resampled_robots.push_back(i);
            }
          }
          const std::vector<Role> again_sampled = transport.commit(resample);
          for (std::size_t j = 0; j < resampled_robots.size(); ++j)
            role_of[resampled_robots[j]] = again_sampled[j];
        }
        result.replans.push_back(std::move(replan));
      }
      if (certificates && options.certificate_every > 0 && e % options.certificate_every == 0)
        certificates(e, decision);
      std::vector<std::size_t> running;
      for (std::size_t i = 0; i < n_robots; ++i)
        if (alive[i]) running.push_back(i);
      outcomes = transport.run_committed(e, running);
    }
    for (const EpisodeOutcome& out : outcomes) {
      rec.assigned.at(out.robot.index()) = out.role;
      rec.reward += out.reward;
      if (out.role.is_task() && out.satisfied) rec.satisfied[out.role.task.index()] = 1;
    }
    result.episodes.push_back(std::move(rec));
    if (progress) progress(e + 1);
  }
  result.wall_seconds = seconds_since(t_start);
  return result;
}

}  // namespace twtlkit::fleet
