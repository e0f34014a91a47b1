// Learning primitives of the robots: TD(0), Q-learning (paper eq. 10), ε-greedy.
#include "twtlkit/fleet/learning.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace twtlkit::fleet {

using mdp::uniform01;
using mdp::uniform_index;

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

void QTable::set_entries(std::span<const double> values) {
  if (values.size() != values_.size())
    throw std::invalid_argument("QTable: " + std::to_string(values.size()) +
                                " entries for a table of " + std::to_string(values_.size()));
  values_.assign(values.begin(), values.end());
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

}  // namespace twtlkit::fleet
