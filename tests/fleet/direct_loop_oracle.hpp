#pragma once
// The test oracle of the loop (loop.hpp): the bi-level loop written directly over RobotAgents, with
// no transport, no messages and no RobotNode — what `simulate` ran before transports existed.
// fleet::run_simulation (the one loop over InProcessTransport) and the DDS transport must give
// exactly its numbers: same streams, same order, bit-identical rewards.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "twtlkit/fleet/coordinator.hpp"
#include "twtlkit/fleet/robot_agent.hpp"
#include "twtlkit/fleet/simulation.hpp"
#include "twtlkit/mdp/random.hpp"

namespace twtlkit::fleet::testing {

inline void expect_same_episodes(const fleet::SimulationResult& a, const fleet::SimulationResult& b) {
  ASSERT_EQ(a.episodes.size(), b.episodes.size());
  for (std::size_t e = 0; e < a.episodes.size(); ++e) {
    const fleet::EpisodeRecord &x = a.episodes[e], &y = b.episodes[e];
    EXPECT_EQ(x.satisfied, y.satisfied) << "episode " << e;
    EXPECT_EQ(x.assigned, y.assigned) << "episode " << e;
    EXPECT_EQ(x.reward, y.reward) << "episode " << e;  // bit-identical: same sums in the same order
    EXPECT_EQ(x.fell_back, y.fell_back) << "episode " << e;
    EXPECT_EQ(x.replanned, y.replanned) << "episode " << e;
  }
}

inline SimulationResult direct_loop(const SimulationSetup& setup, const SimulationOptions& options,
                                    const AllocationSolver& solver, const Replanner& replanner = {},
                                    const CertificateSink& certificates = {}) {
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
    agents.emplace_back(RobotId(static_cast<std::uint32_t>(i)), setup.models[i], setup.starts[i],
                        options.agent);
    streams.push_back(mdp::make_stream(options.seed, options.iteration, i));
  }
  std::vector<bool> alive(n_robots, true);

  SimulationResult result;
  result.episodes.reserve(options.episodes);
  std::vector<RobotStats> stats;
  std::vector<Role> role_of(n_robots);
  auto row_id = [](std::size_t row) { return alloc::RobotId(static_cast<std::uint32_t>(row)); };
  for (std::uint64_t e = 0; e < options.episodes; ++e) {
    // Alg. 3 lines 2–3: stats from every robot still alive.
    stats.clear();
    for (std::size_t i = 0; i < n_robots; ++i)
      if (alive[i]) stats.push_back(agents[i].stats());
    AllocationDecision decision;
    try {
      decision = coordinator.allocate(stats);  // lines 4–6
    } catch (const CoordinatorError& error) {
      result.stopped = "episode " + std::to_string(e) + ": " + error.what();
      break;
    }
    EpisodeRecord rec;
    rec.satisfied.assign(k_count, 0);
    rec.assigned.assign(n_robots, Role::failed());
    rec.allocation_seconds = decision.solve_seconds;
    rec.allocation_cpu_seconds = decision.solve_cpu_seconds;
    rec.fell_back = decision.fell_back;

    // Alg. 2 line 11 for every live robot.
    for (std::size_t row = 0; row < decision.robots.size(); ++row) {
      const std::size_t i = decision.robots[row].index();
      role_of[i] = agents[i].sample_task(Coordinator::assignment(decision, row_id(row)), streams[i]);
    }

    // Failures at this episode (Remark 3): the allocation was sent, then these robots fail; the
    // tasks they were committed to are re-planned among the robots that sampled the virtual task.
    std::vector<RobotId> failed;
    for (const mdp::Failure& f : setup.failures)
      if (f.episode == e && f.robot < n_robots && alive[f.robot]) {
        alive[f.robot] = false;
        failed.push_back(RobotId(static_cast<std::uint32_t>(f.robot)));
        result.failures.push_back({failed.back(), e, "scripted by the scenario"});
      }
    if (!failed.empty() && replanner) {
      ReplanRecord replan = replan_episode(replanner, e, decision, failed, role_of, alive, rec);
      if (replan.feasible) {
        replan.executed = true;
        for (std::size_t row = 0; row < decision.robots.size(); ++row) {
          const std::size_t i = decision.robots[row].index();
          if (alive[i] && !role_of[i].is_task())  // uncommitted: sample from the new plan
            role_of[i] =
                agents[i].sample_task(Coordinator::assignment(decision, row_id(row)), streams[i]);
        }
      }
      result.replans.push_back(std::move(replan));
    }
    if (certificates && options.certificate_every > 0 && e % options.certificate_every == 0)
      certificates(e, decision);

    // Alg. 3 lines 7–8 / Alg. 2 lines 12–27.
    for (std::size_t i = 0; i < n_robots; ++i) {
      if (!alive[i]) continue;
      const EpisodeOutcome out = agents[i].run_episode(role_of[i], streams[i]);
      rec.assigned[i] = out.role;
      rec.reward += out.reward;
      if (out.role.is_task() && out.satisfied) rec.satisfied[out.role.task.index()] = 1;
    }
    result.episodes.push_back(std::move(rec));
  }
  return result;
}

}  // namespace twtlkit::fleet::testing
