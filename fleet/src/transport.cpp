// The in-process transport (transport.hpp).
#include "twtlkit/fleet/transport.hpp"

#include <stdexcept>

namespace twtlkit::fleet {

std::vector<Role> Transport::commit(const std::vector<AssignmentMessage>&) {
  throw std::logic_error("this transport cannot split an episode into commit and run (scripted failures)");
}

std::vector<fleet::EpisodeOutcome> Transport::run_committed(std::uint64_t, const std::vector<std::size_t>&) {
  throw std::logic_error("this transport cannot split an episode into commit and run (scripted failures)");
}

InProcessTransport::InProcessTransport(const fleet::SimulationSetup& setup) {
  robots_.reserve(setup.models.size());
  for (std::size_t i = 0; i < setup.models.size(); ++i)
    robots_.emplace_back(static_cast<std::uint32_t>(i), setup.robot_names.at(i), setup.models[i],
                         setup.starts.at(i));
}

void InProcessTransport::begin_run(const RunParameters& run) {
  for (RobotNode& r : robots_) r.begin_run(run);
}

std::vector<fleet::RobotStats> InProcessTransport::stats(std::uint64_t episode,
                                                         const std::vector<bool>& alive) {
  std::vector<fleet::RobotStats> out;
  out.reserve(robots_.size());
  for (std::size_t i = 0; i < robots_.size(); ++i)
    if (alive.at(i)) out.push_back(robots_[i].stats(episode).stats);
  return out;
}

std::vector<fleet::EpisodeOutcome> InProcessTransport::execute(
    std::uint64_t, const std::vector<AssignmentMessage>& assignments) {
  std::vector<fleet::EpisodeOutcome> out;
  out.reserve(assignments.size());
  for (const AssignmentMessage& a : assignments)
    out.push_back(robots_.at(a.robot_index).execute(a).outcome);
  return out;
}

std::vector<Role> InProcessTransport::commit(const std::vector<AssignmentMessage>& assignments) {
  std::vector<Role> out;
  out.reserve(assignments.size());
  for (const AssignmentMessage& a : assignments) out.push_back(robots_.at(a.robot_index).commit(a));
  return out;
}

std::vector<fleet::EpisodeOutcome> InProcessTransport::run_committed(
    std::uint64_t episode, const std::vector<std::size_t>& robots) {
  std::vector<fleet::EpisodeOutcome> out;
  out.reserve(robots.size());
  for (std::size_t i : robots) out.push_back(robots_.at(i).run(episode).outcome);
  return out;
}

}  // namespace twtlkit::fleet
