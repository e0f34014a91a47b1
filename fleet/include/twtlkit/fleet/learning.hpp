#pragma once
// Learning primitives of the robot side of the bi-level loop (paper §4.2 A–C, Alg. 2):
//  - the tabular TD(0) state-value update of Alg. 2 line 18 (Sutton & Barto §6.1);
//  - a tabular Q-table over the ENABLED actions of each state, with the Q-learning update of eq. (10)
//    (Watkins 1992) and ε-greedy action selection (Alg. 2 line 21).
// Everything here is O(1) per update except max/argmax over a state's enabled actions, O(|A(s)|).
// Options are plain structs; nothing here knows about MDP types, so the same code serves the robot
// MDP (Q-learning) and product MDPs (TD(0)). Random draws come from mdp/random.hpp's streams.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "twtlkit/mdp/random.hpp"

namespace twtlkit::fleet {

using mdp::Rng;

// ---------------------------------------------------------------- TD(0)

/// Step size and discount of TD(0) and Q-learning.
struct TdOptions {
  double alpha = 0.1;  ///< learning rate α ∈ (0, 1]
  double gamma = 0.95; ///< discount γ ∈ [0, 1]
};

/// Alg. 2 line 18: V(p) ← V(p) + α (r + γ V(p') − V(p)). Returns the TD error r + γV(p') − V(p).
/// Pass next = state for a self-loop. O(1). Indices are checked (std::out_of_range).
double td0_update(std::span<double> values, std::size_t state, double reward, std::size_t next,
                  const TdOptions& options);

// ---------------------------------------------------------------- Q-learning

/// Options of the auxiliary-reward learner: α, γ and the exploration rate of ε-greedy.
struct QLearningOptions {
  double alpha = 0.1;
  double gamma = 0.95;
  double exploration = 0.1;  ///< probability of a uniformly random enabled action
};

/// A dense Q-table whose rows have one entry per enabled action of the state (CSR layout): the
/// caller maps the local action index 0…num_actions(s)−1 to its own action ids. Initial values 0
/// (Alg. 2 line 8).
class QTable {
 public:
  /// `actions_per_state[s]` = number of enabled actions of state s (0 allowed: absorbing state).
  explicit QTable(std::span<const std::uint32_t> actions_per_state, double initial = 0.0);

  [[nodiscard]] std::size_t num_states() const { return offsets_.size() - 1; }
  [[nodiscard]] std::uint32_t num_actions(std::size_t s) const {
    return static_cast<std::uint32_t>(offsets_.at(s + 1) - offsets_[s]);
  }
  [[nodiscard]] double q(std::size_t s, std::uint32_t a) const { return values_[slot(s, a)]; }
  double& q(std::size_t s, std::uint32_t a) { return values_[slot(s, a)]; }
  /// max_a Q(s, a) over enabled actions; 0 for a state without actions (V_{i,K+1} of Alg. 2 l. 38).
  [[nodiscard]] double max_q(std::size_t s) const;
  /// The lowest-index action with maximal Q (the deterministic greedy policy π(s) of line 9/24).
  [[nodiscard]] std::uint32_t greedy(std::size_t s) const;
  /// Every entry, state by state (CSR order), for checkpoints.
  [[nodiscard]] std::span<const double> entries() const { return values_; }
  /// Replaces every entry; std::invalid_argument unless `values` has entries().size() of them.
  void set_entries(std::span<const double> values);

 private:
  [[nodiscard]] std::size_t slot(std::size_t s, std::uint32_t a) const;
  std::vector<std::size_t> offsets_;
  std::vector<double> values_;
};

/// Eq. (10): Q(s,a) ← Q(s,a) + α (r + γ max_a' Q(s',a') − Q(s,a)). Returns the TD error. O(|A(s')|).
double q_update(QTable& table, std::size_t state, std::uint32_t action, double reward,
                std::size_t next, const QLearningOptions& options);

/// ε-greedy selection (Alg. 2 line 21): with probability `exploration` a uniformly random enabled
/// action, otherwise a greedy one with ties among maximal actions broken uniformly at random (so an
/// all-zero table does not always pick the first action). Requires num_actions(s) > 0
/// (std::invalid_argument otherwise). Consumes one or two draws of `rng`.
[[nodiscard]] std::uint32_t epsilon_greedy(const QTable& table, std::size_t state,
                                           double exploration, Rng& rng);

}  // namespace twtlkit::fleet
