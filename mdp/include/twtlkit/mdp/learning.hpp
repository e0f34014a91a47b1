#pragma once
// Learning primitives of the robot side of the bi-level loop (paper §4.2 A–C, Alg. 2):
//  - reproducible random streams: SplitMix64 (Steele, Lea & Flood, OOPSLA 2014) derives one 64-bit
//    seed per (run seed, iteration, robot), which seeds a std::mt19937_64; each robot owns its stream,
//    so results never depend on how robots or iterations are spread over threads;
//  - the tabular TD(0) state-value update of Alg. 2 line 18 (Sutton & Barto §6.1);
//  - a tabular Q-table over the ENABLED actions of each state, with the Q-learning update of eq. (10)
//    (Watkins 1992) and ε-greedy action selection (Alg. 2 line 21).
// Everything here is O(1) per update except max/argmax over a state's enabled actions, O(|A(s)|).
// Options are plain structs; nothing here knows about MDP types, so the same code serves the robot
// MDP (Q-learning) and product MDPs (TD(0)).

#include <cstddef>
#include <cstdint>
#include <random>
#include <span>
#include <stdexcept>
#include <vector>

namespace twtlkit::mdp {

// ---------------------------------------------------------------- random streams

/// One step of SplitMix64: advances `state` and returns a well-mixed 64-bit value.
[[nodiscard]] constexpr std::uint64_t splitmix64_next(std::uint64_t& state) {
  state += 0x9E3779B97F4A7C15ull;
  std::uint64_t z = state;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

/// Derives the seed of an independent stream from a run seed and a path of indices (for example
/// iteration, robot). Each component is folded in through a SplitMix64 step, so (s, 1, 2) and
/// (s, 2, 1) give unrelated seeds. O(path length).
[[nodiscard]] std::uint64_t derive_seed(std::uint64_t seed, std::span<const std::uint64_t> path);

/// The random engine every stochastic component uses.
using Rng = std::mt19937_64;

/// The stream of robot `robot` in iteration `iteration` of a run seeded with `seed`.
[[nodiscard]] Rng make_stream(std::uint64_t seed, std::uint64_t iteration, std::uint64_t robot);

/// A uniform double in [0, 1) from the top 53 bits of one draw. Written out (instead of
/// std::uniform_real_distribution, whose algorithm is implementation-defined) so that a seed gives
/// the same numbers with every standard library.
[[nodiscard]] inline double uniform01(Rng& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

/// A uniform integer in [0, n) by rejection of the biased low range (unbiased, portable).
/// Requires n > 0.
[[nodiscard]] std::uint64_t uniform_index(Rng& rng, std::uint64_t n);

/// Samples an index from a discrete distribution `weights` (non-negative, positive sum; need not be
/// normalized) by inversion with one uniform draw. O(|weights|). Throws std::invalid_argument on an
/// empty, negative or all-zero weight vector.
[[nodiscard]] std::size_t sample_discrete(std::span<const double> weights, Rng& rng);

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

}  // namespace twtlkit::mdp
