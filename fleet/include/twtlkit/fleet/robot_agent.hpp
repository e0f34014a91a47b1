#pragma once
// The robot side of the bi-level loop: paper Alg. 2 (single-agent task execution, §4.2 C).
//
// A RobotAgent owns one robot's LEARNED state — TD(0) values V[k](p) on each task's product MDP,
// the counts n, n_S, n_F per task and initial product state with their confidence lower bounds
// (eq. 9), and a Q-table for the auxiliary reward — over an immutable, shareable RobotModel (the
// product MDPs, π^ε policies and static lower bounds of Alg. 1 / line 6; robots of one type share
// it). The robot ↔ coordinator boundary is the exchange of messages of messages.hpp, so each robot
// can run in its own process: `stats()` produces a RobotStats (Alg. 2 lines 33–39), the coordinator
// answers with an Assignment (a distribution over the K tasks and the virtual task K+1), and
// `execute()` runs one episode (lines 10–27) and returns an EpisodeOutcome.
//
// Episode semantics (Alg. 2): the robot samples k from the distribution (line 11), starts in the
// initial product state p0 of its current cell s0 (lines 12–13), and for t = 1…T follows π^ε_k while
// the task is neither satisfied nor decided, updating V[k] by TD(0) (lines 15–19); once the product
// reaches F⊗ (satisfied), or when k = K+1, it acts ε-greedily on Q and learns by eq. (10)
// (lines 20–25). Deviation, documented: when the product reaches its REJECTED state (the formula can
// no longer be satisfied in this episode), the outcome is already decided, so the robot switches to
// the Q-learner for the rest of the episode instead of idling in the absorbing state. After the
// episode the counts of (k, p0) are updated (line 26) and the next episode starts where this one
// ended (line 27).
//
// Adaptive bound (line 37): for (k, p0) the confidence lower bound once n ≥ N (the switch
// threshold), the static bound before. Two confidence methods: the Wilson score bound of eq. (9) —
// the paper's choice, APPROXIMATE coverage (can undercover for small n or rates near 0/1) — and the
// one-sided Clopper–Pearson bound, EXACT (conservative) coverage 1 − α for every p. Both are taken
// through verify's `*_sound` functions, so the double reported is provably at most the real-valued
// formula for those counts (what `twtlkit audit` re-checks exactly).
//
// Complexity: stats() O(K); execute() O(T · (log actions + support)) plus one confidence-bound
// evaluation (O(1) for Wilson; O(min(n_S, n_F)) big-integer work for Clopper–Pearson).

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "twtlkit/alloc/problem.hpp"
#include "twtlkit/fleet/learning.hpp"
#include "twtlkit/fleet/messages.hpp"
#include "twtlkit/mdp/grid_model.hpp"
#include "twtlkit/mdp/pi_eps.hpp"
#include "twtlkit/mdp/product.hpp"
#include "twtlkit/mdp/random.hpp"
#include "twtlkit/mdp/simulator.hpp"

namespace twtlkit::fleet {

/// The confidence method is alloc's (problem.hpp), so that certificates record the same enum.
using alloc::ConfidenceMethod;

/// Alg. 2 line 37's adaptive bound once n ≥ N. Paper: the confidence bound. Max (beyond the paper):
/// max(static bound, confidence bound) — both are valid lower bounds, so their maximum is one too
/// (with the confidence bound's guarantee); the robot's stats then cite whichever it took
/// (from_data), so a certificate's provenance names the source the audit checks the number against.
enum class AdaptiveRule { Paper, Max };

struct ConfidenceOptions {
  ConfidenceMethod method = ConfidenceMethod::Wilson;
  double z = 2.58;       ///< Wilson: z of eq. (9) (2.58 ≈ 99 % two-sided, as in the paper)
  double alpha = 0.01;   ///< (anytime) Clopper–Pearson: one-sided level 1 − alpha
  std::uint64_t switch_after = 30;  ///< N of Alg. 2 line 37: samples before the switch
  AdaptiveRule rule = AdaptiveRule::Paper;
};

/// Learning rates of the robot (plain values; the paper's exact parameters are in its extended
/// version [19], which we do not have).
struct AgentOptions {
  TdOptions td{.alpha = 0.1, .gamma = 0.9};
  QLearningOptions q{.alpha = 0.1, .gamma = 0.9, .exploration = 0.1};
  ConfidenceOptions confidence;
};

/// One task's offline part for one robot type (Alg. 1 and Alg. 2 line 6).
struct TaskModel {
  mdp::ProductMdp product;
  mdp::Policy policy;                ///< π^ε on `product`
  std::vector<double> static_bound;  ///< per MdpState s: bound from product.initial_state(s)
  /// Per MdpState s: the name of product.initial_state(s) in the static bound's interval model,
  /// i.e. the "initial" of s's claim in the bound certificate of the run (static_bounds.hpp);
  /// empty vector: not recorded.
  std::vector<std::string> static_initial;
  std::string bound_provenance;      ///< e.g. content hash / description of the bound computation
};

/// The immutable part of a robot: its grid model (with the true dynamics the simulator reads) and
/// one TaskModel per task. Shared between robots of the same type.
struct RobotModel {
  std::shared_ptr<const mdp::GridModel> grid;
  std::vector<TaskModel> tasks;      ///< K entries, in the scenario's task order
  std::uint64_t episode_length = 0;  ///< T
};

// ---------------------------------------------------------------- the agent

/// Everything a robot has learned, as plain values (checkpoint.hpp writes it): the current cell,
/// TD(0) values per task and product state, the counts n and n_S per task and MDP state (the
/// initial product state of a cell), the Q-table entries. The confidence bounds are not part of it:
/// they are a function of the counts and the options, recomputed on restore.
struct LearnedState {
  mdp::MdpState state;
  std::vector<std::vector<double>> values;    ///< [k][product state]
  std::vector<std::vector<std::uint64_t>> n;  ///< [k][mdp state]
  std::vector<std::vector<std::uint64_t>> n_success;
  std::vector<double> q;  ///< QTable::entries()
  friend bool operator==(const LearnedState&, const LearnedState&) = default;
};

class RobotAgent {
 public:
  /// `start` is the robot's initial MDP state s0. Throws std::invalid_argument when the model has
  /// no grid, a task's static bounds do not cover every MDP state, or `start` is out of range.
  RobotAgent(RobotId robot, std::shared_ptr<const RobotModel> model, mdp::MdpState start,
             AgentOptions options);

  [[nodiscard]] RobotId robot() const { return robot_; }
  [[nodiscard]] std::size_t num_tasks() const { return model_->tasks.size(); }
  [[nodiscard]] mdp::MdpState state() const { return state_; }
  [[nodiscard]] const RobotModel& model() const { return *model_; }
  [[nodiscard]] const AgentOptions& options() const { return options_; }

  /// Alg. 2 stats(), lines 33–39. O(K).
  [[nodiscard]] RobotStats stats() const;

  /// Line 11: samples a task or the virtual task from the distribution (K+1 entries; the last is
  /// the virtual task). Throws std::invalid_argument on a distribution of the wrong size or with no
  /// positive mass.
  [[nodiscard]] Role sample_task(const Assignment& assignment, mdp::Rng& rng) const;

  /// Lines 12–27 for a task or the virtual task: runs T steps in the true dynamics with `rng`,
  /// learns, updates the counts and moves the robot. Throws std::invalid_argument for
  /// RoleKind::Failed or a task out of range.
  EpisodeOutcome run_episode(Role role, mdp::Rng& rng);

  /// execute() of Alg. 2: sample_task then run_episode.
  EpisodeOutcome execute(const Assignment& assignment, mdp::Rng& rng);

  /// The learned state, and its restore (std::invalid_argument when its shape is not this robot
  /// model's or a count is inconsistent, n_S > n). O(size of the state).
  [[nodiscard]] LearnedState learned() const;
  void restore(const LearnedState& state);

  // Read access for tests and reports.
  [[nodiscard]] std::span<const double> values(TaskId task) const { return values_.at(task.index()); }
  [[nodiscard]] const QTable& q_table() const { return q_; }
  /// Counts of (task, initial product state of MDP state s).
  [[nodiscard]] std::uint64_t count(TaskId task, mdp::MdpState s) const;
  [[nodiscard]] std::uint64_t successes(TaskId task, mdp::MdpState s) const;

 private:
  /// One ε-greedy Q-learning step from state_ (lines 21–25); returns the reward.
  double q_step(mdp::Rng& rng);
  void update_counts(std::size_t task, mdp::MdpState s0, bool satisfied);

  RobotId robot_;
  std::shared_ptr<const RobotModel> model_;
  AgentOptions options_;
  mdp::World world_;
  mdp::MdpState state_;
  std::vector<std::vector<double>> values_;       ///< [k][product state]
  std::vector<std::vector<std::uint64_t>> n_;     ///< [k][mdp state]
  std::vector<std::vector<std::uint64_t>> n_s_;   ///< [k][mdp state]
  std::vector<std::vector<double>> confidence_;   ///< [k][mdp state]
  QTable q_;
};

/// The confidence lower bound for counts (n, n_S) with the chosen method (0 when n = 0), through
/// verify's sound functions. O(1) Wilson; Clopper–Pearson as in verify/confidence.hpp.
[[nodiscard]] double confidence_lower_bound(std::uint64_t n, std::uint64_t n_success,
                                            const ConfidenceOptions& options);

}  // namespace twtlkit::fleet
