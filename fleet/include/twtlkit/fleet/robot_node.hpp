#pragma once
// One robot's side of the bi-level loop (paper Alg. 2) as a message handler, whatever transport
// carries the messages: a run starts from RunParameters (fresh learned state, the robot's own
// random stream make_stream(seed, iteration, robot) — so its numbers depend only on those), then
// `stats(e)` answers Alg. 2 stats() for episode e and `execute` samples the task from the assignment
// (line 11) and runs the episode (lines 12–27). Exactly the calls simulate's loop makes on a
// RobotAgent, in the same order on the same stream: the transport cannot change the numbers.
// Complexity: as RobotAgent (stats O(K), execute O(T · (log actions + support))).

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "twtlkit/fleet/checkpoint.hpp"
#include "twtlkit/fleet/protocol.hpp"
#include "twtlkit/fleet/robot_agent.hpp"
#include "twtlkit/mdp/random.hpp"

namespace twtlkit::fleet {

class RobotNode {
 public:
  /// Robot `index` of the scenario, named `id`, with its (shared, immutable) model and start state.
  RobotNode(std::uint32_t index, std::string id, std::shared_ptr<const fleet::RobotModel> model,
            mdp::MdpState start);

  [[nodiscard]] std::uint32_t index() const { return index_; }
  [[nodiscard]] const std::string& id() const { return id_; }

  /// Starts a run: a fresh agent with the run's learning options at the start state, the stream
  /// make_stream(run.seed, run.iteration, index).
  void begin_run(const RunParameters& run);
  [[nodiscard]] bool in_run() const { return agent_.has_value(); }

  /// Resumes a run from a checkpoint of this robot (issue 11): the run's learning options, the
  /// learned state and the stream position of the checkpoint, exactly. Throws std::invalid_argument
  /// when the checkpoint is another robot's or does not fit the robot's model.
  void resume_run(const RunParameters& run, const RobotCheckpoint& checkpoint);

  /// The checkpoint of the run in progress after `episodes_done` episodes (std::logic_error
  /// outside a run or with a task committed but not run).
  [[nodiscard]] RobotCheckpoint checkpoint(const std::string& run_id, std::uint64_t episodes_done,
                                           const std::string& scenario_sha256) const;

  /// Alg. 2 stats() before episode `episode`. Throws std::logic_error outside a run.
  [[nodiscard]] StatsMessage stats(std::uint64_t episode) const;

  /// Samples the task of the assignment (line 11) and runs the episode (lines 12–27). Throws
  /// std::logic_error outside a run, std::invalid_argument on an assignment for another robot or
  /// with a distribution RobotAgent refuses.
  OutcomeMessage execute(const AssignmentMessage& assignment);

  /// execute() in two steps, for an episode whose plan may change after the robots sampled
  /// (scripted failures, Remark 3): `commit` samples the task (line 11) and returns it; `run` runs
  /// the committed task. commit may be called again (re-planned robots sample from the new plan).
  Role commit(const AssignmentMessage& assignment);
  OutcomeMessage run(std::uint64_t episode);

 private:
  std::uint32_t index_;
  std::string id_;
  std::shared_ptr<const fleet::RobotModel> model_;
  mdp::MdpState start_;
  std::optional<fleet::RobotAgent> agent_;
  mdp::Rng stream_;
  std::optional<Role> committed_;
};

}  // namespace twtlkit::fleet
