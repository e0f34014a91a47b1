// Learning primitives: SplitMix64-derived streams, TD(0), Q-learning (paper eq. 10), ε-greedy.
#include "twtlkit/mdp/learning.hpp"

#include <cmath>
#include <string>

namespace twtlkit::mdp {

std::uint64_t derive_seed(std::uint64_t seed, std::span<const std::uint64_t> path) {
  std::uint64_t state = seed;
  std::uint64_t out = splitmix64_next(state);
  for (std::uint64_t component : path) {
    // Mix the component into the state, then draw; distinct paths give unrelated outputs because
    // every step goes through the SplitMix64 finalizer.
    state ^= out + component * 0xD1B54A32D192ED03ull;
    out = splitmix64_next(state);
  }
  return out;
}

Rng make_stream(std::uint64_t seed, std::uint64_t iteration, std::uint64_t robot) {
  const std::uint64_t path[] = {iteration, robot};
  const std::uint64_t derived = derive_seed(seed, path);
  // Seed all 312 words of the Mersenne Twister state through a seed_seq of four 32-bit words of
  // two SplitMix64 outputs, so that nearby derived seeds do not give correlated initial states.
  std::uint64_t s = derived;
  const std::uint64_t a = splitmix64_next(s);
  const std::uint64_t b = splitmix64_next(s);
  std::seed_seq seq{static_cast<std::uint32_t>(a), static_cast<std::uint32_t>(a >> 32),
                    static_cast<std::uint32_t>(b), static_cast<std::uint32_t>(b >> 32)};
  return Rng(seq);
}

std::uint64_t uniform_index(Rng& rng, std::uint64_t n) {
  if (n == 0) throw std::invalid_argument("uniform_index: empty range");
  // Rejection of the lowest (2^64 mod n) values makes r mod n exactly uniform.
  const std::uint64_t threshold = (0 - n) % n;
  for (;;) {
    const std::uint64_t r = rng();
    if (r >= threshold) return r % n;
  }
}

std::size_t sample_discrete(std::span<const double> weights, Rng& rng) {
  if (weights.empty()) throw std::invalid_argument("sample_discrete: no weights");
  double total = 0.0;
  for (double w : weights) {
    if (!(w >= 0.0) || !std::isfinite(w))
      throw std::invalid_argument("sample_discrete: weight " + std::to_string(w) +
                                  " is negative or not finite");
    total += w;
  }
  if (total <= 0.0) throw std::invalid_argument("sample_discrete: all weights are zero");
  const double u = uniform01(rng) * total;
  double acc = 0.0;
  std::size_t last_positive = 0;
  for (std::size_t i = 0; i < weights.size(); ++i) {
    if (weights[i] <= 0.0) continue;
    last_positive = i;
    acc += weights[i];
    if (u < acc) return i;
  }
  // Rounding can leave u ≥ the running sum at the end; the last positive weight takes it.
  return last_positive;
}

double td0_update(std::span<double> values, std::size_t state, double reward, std::size_t next,
                  const TdOptions& options) {
  if (state >= values.size() || next >= values.size())
    throw std::out_of_range("td0_update: state " + std::to_string(state) + " or successor " +
                            std::to_string(next) + " outside a table of " +
                            std::to_string(values.size()));
  const double error = reward + options.gamma * values[next] - values[state];
  values[state] += options.alpha * error;
  return error;
}

QTable::QTable(std::span<const std::uint32_t> actions_per_state, double initial) {
  offsets_.reserve(actions_per_state.size() + 1);
  offsets_.push_back(0);
  for (std::uint32_t n : actions_per_state) offsets_.push_back(offsets_.back() + n);
  values_.assign(offsets_.back(), initial);
}

std::size_t QTable::slot(std::size_t s, std::uint32_t a) const {
  if (s + 1 >= offsets_.size() || offsets_[s] + a >= offsets_[s + 1])
    throw std::out_of_range("QTable: state " + std::to_string(s) + " action " +
                            std::to_string(a) + " does not exist");
  return offsets_[s] + a;
}

double QTable::max_q(std::size_t s) const {
  const std::uint32_t n = num_actions(s);
  if (n == 0) return 0.0;
  double best = values_[offsets_[s]];
  for (std::uint32_t a = 1; a < n; ++a) best = std::max(best, values_[offsets_[s] + a]);
  return best;
}

std::uint32_t QTable::greedy(std::size_t s) const {
  const std::uint32_t n = num_actions(s);
  if (n == 0) throw std::invalid_argument("QTable::greedy: state " + std::to_string(s) +
                                          " has no enabled action");
  std::uint32_t best = 0;
  for (std::uint32_t a = 1; a < n; ++a)
    if (values_[offsets_[s] + a] > values_[offsets_[s] + best]) best = a;
  return best;
}

double q_update(QTable& table, std::size_t state, std::uint32_t action, double reward,
                std::size_t next, const QLearningOptions& options) {
  const double target = reward + options.gamma * table.max_q(next);
  double& q = table.q(state, action);
  const double error = target - q;
  q += options.alpha * error;
  return error;
}

std::uint32_t epsilon_greedy(const QTable& table, std::size_t state, double exploration,
                             Rng& rng) {
  const std::uint32_t n = table.num_actions(state);
  if (n == 0)
    throw std::invalid_argument("epsilon_greedy: state " + std::to_string(state) +
                                " has no enabled action");
  if (uniform01(rng) < exploration) return static_cast<std::uint32_t>(uniform_index(rng, n));
  const double best = table.max_q(state);
  std::uint32_t ties = 0;
  for (std::uint32_t a = 0; a < n; ++a) ties += table.q(state, a) == best ? 1u : 0u;
  if (ties == 1) return table.greedy(state);
  auto pick = static_cast<std::uint32_t>(uniform_index(rng, ties));
  for (std::uint32_t a = 0; a < n; ++a)
    if (table.q(state, a) == best && pick-- == 0) return a;
  return table.greedy(state);  // unreachable: pick < ties
}

}  // namespace twtlkit::mdp
