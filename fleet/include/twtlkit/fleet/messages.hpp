#pragma once
// The messages of the bi-level loop (paper §4.2 C, §4.3): the one contract between a robot (Alg. 2)
// and the coordinator (Alg. 3), and so what a transport between separate processes carries.
//
//   robot → coordinator, before an episode:  RobotStats  (Alg. 2 stats(), lines 33–39)
//   coordinator → robot:                       Assignment  (a row of the solution of problem (3))
//   robot → coordinator, after an episode:     EpisodeOutcome
//
// Plain values with the project's own types: robots and tasks are strong ids (never bare integers),
// and what a robot does in an episode is a Role — a TWTL task, the virtual task K+1 (own reward) or
// nothing because it failed — instead of the integer sentinels "K means unassigned", "−1 failed".
// Nothing here refers to a robot's model: a message holds only what crosses the boundary.

#include <cstdint>
#include <string>
#include <vector>

#include "twtlkit/alloc/problem.hpp"
#include "twtlkit/logic/strong_id.hpp"
#include "twtlkit/mdp/labeled_mdp.hpp"

namespace twtlkit::fleet {

struct FleetRobotTag;
/// A robot of the run: index into the run's robot list (SimulationSetup::robot_names), the
/// scenario's robot order. Not a row of an allocation problem (alloc::RobotId), which counts the
/// live robots only.
using RobotId = logic::StrongId<FleetRobotTag>;
/// A TWTL task: index into the scenario's task list, the same index as in the allocation problem.
using TaskId = alloc::TaskId;

/// What a robot does in an episode.
enum class RoleKind : std::uint8_t {
  Task,         ///< executes TWTL task `Role::task`
  VirtualTask,  ///< the virtual task K+1: collects its own reward (Alg. 2 lines 20–25)
  Failed,       ///< out of the run (Remark 3): allocated nothing, does nothing
};

struct Role {
  RoleKind kind = RoleKind::VirtualTask;
  TaskId task = TaskId::invalid();  ///< valid iff kind == RoleKind::Task

  [[nodiscard]] static Role on_task(TaskId k) { return {RoleKind::Task, k}; }
  [[nodiscard]] static Role virtual_task() { return {RoleKind::VirtualTask, TaskId::invalid()}; }
  [[nodiscard]] static Role failed() { return {RoleKind::Failed, TaskId::invalid()}; }
  [[nodiscard]] bool is_task() const { return kind == RoleKind::Task; }
  friend bool operator==(const Role&, const Role&) = default;
};

/// The column of `role` in a distribution over K tasks and the virtual task (K+1 entries: task k
/// is column k, the virtual task column K) or in a per-role table with a last column for Failed
/// (K+2 entries).
[[nodiscard]] inline std::size_t role_column(Role role, std::size_t num_tasks) {
  switch (role.kind) {
    case RoleKind::Task: return role.task.index();
    case RoleKind::VirtualTask: return num_tasks;
    case RoleKind::Failed: break;
  }
  return num_tasks + 1;
}

/// What a robot reports about one task from its current cell (Alg. 2 lines 35–37).
struct TaskStats {
  double value = 0.0;             ///< V_{i,k}(p): TD(0) estimate under π^ε
  double static_bound = 0.0;      ///< static lower bound from p
  double confidence_bound = 0.0;  ///< confidence bound of the counts, computed once n ≥ N (0 before)
  double adaptive_bound = 0.0;    ///< line 37: confidence_bound if n ≥ N, else static_bound
  std::uint64_t n = 0;            ///< episodes that started at p following π^ε_k
  std::uint64_t n_success = 0;    ///< … and satisfied φ_k
  bool from_data = false;  ///< adaptive_bound is the confidence bound (n ≥ N; rule max: not below static)
  /// Where static_bound is certified: the initial state of the bound certificate's claim for the
  /// robot's current cell (the run's static-bound table); empty when not recorded.
  std::string static_initial;
};

/// Robot → coordinator before an episode.
struct RobotStats {
  RobotId robot;
  mdp::MdpState state;            ///< current MDP state s0 (for logs and certificates)
  std::vector<TaskStats> tasks;   ///< K entries, in task order
  double unassigned_value = 0.0;  ///< V_{i,K+1} = max_a Q(s0, a) (line 38)
};

/// Coordinator → robot: the distribution {P_{i,k}}, K+1 entries, the last one the virtual task.
struct Assignment {
  std::vector<double> distribution;
};

/// Robot → coordinator after an episode.
struct EpisodeOutcome {
  RobotId robot;
  Role role;                      ///< what it executed (Task or VirtualTask)
  bool satisfied = false;         ///< φ_task satisfied within T (false unless role is a task)
  double reward = 0.0;            ///< undiscounted reward collected over the T steps
  mdp::MdpState start_state;
  mdp::MdpState end_state;
};

}  // namespace twtlkit::fleet
