#pragma once
// What carries the bi-level loop's messages between the coordinator and its robots (paper Alg. 3
// around Alg. 2): the coordinator's view of its robots. Two implementations drive the same RobotNode
// (robot_node.hpp) and the same loop (loop.hpp) — the transport is the only difference:
//   - InProcessTransport: the robots are RobotNodes in this process, called in robot order (what
//     `twtlkit simulate` runs: fast, deterministic);
//   - the DDS transport (fleet/dds, hosts.hpp): every robot a process (or a thread of one) on DDS.
// Exactly the loop's messages cross it — stats in, assignments out, outcomes back — plus the run
// parameters that start a run; robot announce/leave and the coordinator's status are the DDS
// transport's own business (an in-process robot cannot be missing).

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "twtlkit/fleet/simulation.hpp"
#include "twtlkit/fleet/protocol.hpp"
#include "twtlkit/fleet/robot_node.hpp"

namespace twtlkit::fleet {

/// What a transport found out about its robots while it waited for them (none in process).
struct TransportEvents {
  std::vector<fleet::FailureRecord> failed;    ///< robots that died or left (episode: the one owed)
  std::vector<fleet::RestartRecord> rejoined;  ///< restarted robots back in the run
};

class Transport {
 public:
  virtual ~Transport() = default;

  /// Starts a run on every robot (RobotNode::begin_run).
  virtual void begin_run(const RunParameters& run) = 0;

  /// Alg. 3 lines 2–3: the stats of the robots with alive[i], in robot order. A transport whose
  /// robots can fail for real leaves out those it found dead and may add rejoined ones; it reports
  /// both in take_events().
  [[nodiscard]] virtual std::vector<fleet::RobotStats> stats(std::uint64_t episode,
                                                            const std::vector<bool>& alive) = 0;

  /// Alg. 3 line 7 and Alg. 2 lines 10–27: one assignment per robot that gets one (robot order),
  /// the outcomes in the same order (without the robots found dead meanwhile: take_events()).
  [[nodiscard]] virtual std::vector<fleet::EpisodeOutcome> execute(
      std::uint64_t episode, const std::vector<AssignmentMessage>& assignments) = 0;

  /// Failures and rejoins found since the last call.
  [[nodiscard]] virtual TransportEvents take_events() { return {}; }

  /// Whether commit/run are available: an episode with scripted failures (Remark 3) needs the
  /// robots' sampled tasks before it runs, to re-plan the failed robots' tasks.
  [[nodiscard]] virtual bool can_commit() const { return false; }
  /// Every assigned robot samples its task (Alg. 2 line 11); returns the tasks (same order).
  [[nodiscard]] virtual std::vector<Role> commit(const std::vector<AssignmentMessage>& assignments);
  /// Runs the committed tasks of the given robots (robot indices), outcomes in that order.
  [[nodiscard]] virtual std::vector<fleet::EpisodeOutcome> run_committed(
      std::uint64_t episode, const std::vector<std::size_t>& robots);
};

/// The robots of a setup as RobotNodes in this process.
class InProcessTransport final : public Transport {
 public:
  explicit InProcessTransport(const fleet::SimulationSetup& setup);

  void begin_run(const RunParameters& run) override;
  [[nodiscard]] std::vector<fleet::RobotStats> stats(std::uint64_t episode,
                                                    const std::vector<bool>& alive) override;
  [[nodiscard]] std::vector<fleet::EpisodeOutcome> execute(
      std::uint64_t episode, const std::vector<AssignmentMessage>& assignments) override;
  [[nodiscard]] bool can_commit() const override { return true; }
  [[nodiscard]] std::vector<Role> commit(const std::vector<AssignmentMessage>& assignments) override;
  [[nodiscard]] std::vector<fleet::EpisodeOutcome> run_committed(
      std::uint64_t episode, const std::vector<std::size_t>& robots) override;

 private:
  std::vector<RobotNode> robots_;
};

}  // namespace twtlkit::fleet
