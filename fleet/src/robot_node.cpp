// One robot's side of the loop as a message handler (robot_node.hpp).
#include "twtlkit/fleet/robot_node.hpp"

#include <sstream>
#include <stdexcept>

namespace twtlkit::fleet {

RobotNode::RobotNode(std::uint32_t index, std::string id,
                     std::shared_ptr<const fleet::RobotModel> model, mdp::MdpState start)
    : index_(index), id_(std::move(id)), model_(std::move(model)), start_(start) {
  if (!model_) throw std::invalid_argument("RobotNode " + id_ + ": no model");
}

void RobotNode::begin_run(const RunParameters& run) {
  agent_.emplace(RobotId(index_), model_, start_, run.agent);
  committed_.reset();
  stream_ = mdp::make_stream(run.seed, run.iteration, index_);
}

void RobotNode::resume_run(const RunParameters& run, const RobotCheckpoint& c) {
  if (c.robot_id != id_ || c.robot_index != index_)
    throw std::invalid_argument("RobotNode " + id_ + ": the checkpoint is robot " + c.robot_id +
                                "'s");
  begin_run(run);
  agent_->restore(c.learned);
  std::istringstream in(c.stream);
  if (!(in >> stream_))
    throw std::invalid_argument("RobotNode " + id_ + ": unreadable random stream state");
}

RobotCheckpoint RobotNode::checkpoint(const std::string& run_id, std::uint64_t episodes_done,
                                      const std::string& scenario_sha256) const {
  if (!agent_ || committed_)
    throw std::logic_error("RobotNode " + id_ + ": checkpoint outside a run or inside an episode");
  RobotCheckpoint c;
  c.robot_id = id_;
  c.robot_index = index_;
  c.scenario_sha256 = scenario_sha256;
  c.run_id = run_id;
  c.episodes_done = episodes_done;
  c.learned = agent_->learned();
  std::ostringstream out;
  out << stream_;
  c.stream = out.str();
  return c;
}

StatsMessage RobotNode::stats(std::uint64_t episode) const {
  if (!agent_) throw std::logic_error("RobotNode " + id_ + ": stats outside a run");
  return StatsMessage{episode, id_, agent_->stats()};
}

Role RobotNode::commit(const AssignmentMessage& a) {
  if (!agent_) throw std::logic_error("RobotNode " + id_ + ": assignment outside a run");
  if (a.robot_index != index_ || a.robot_id != id_)
    throw std::invalid_argument("RobotNode " + id_ + ": assignment for robot " + a.robot_id);
  committed_ = agent_->sample_task(a.assignment, stream_);  // Alg. 2 line 11
  return *committed_;
}

OutcomeMessage RobotNode::run(std::uint64_t episode) {
  if (!agent_ || !committed_) throw std::logic_error("RobotNode " + id_ + ": run without a committed task");
  const Role role = *committed_;
  committed_.reset();
  return OutcomeMessage{episode, id_, agent_->run_episode(role, stream_)};  // lines 12–27
}

OutcomeMessage RobotNode::execute(const AssignmentMessage& a) {
  // Line 11 then lines 12–27 on the robot's own stream.
  commit(a);
  return run(a.episode);
}

}  // namespace twtlkit::fleet
