// Exact rational robust reachability: an independent re-implementation for audits and tests
// (see exact_reachability.hpp). Shares nothing with robust_reachability.cpp but the model.
#include "twtlkit/verify/exact_reachability.hpp"

#include <algorithm>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "rational.hpp"

namespace twtlkit::verify {

using detail::Rational;

namespace {

std::string row_name(const IntervalModel& m, std::uint32_t s, std::uint32_t c) {
  std::string name = "state '" + m.state_name(ModelState(s)) + "'";
  if (m.type() == ModelType::Imdp) name += " action '" + m.action_name(c) + "'";
  return name;
}

}  // namespace

std::vector<std::string> exact_validate(const IntervalModel& model) {
  std::vector<std::string> findings;
  std::vector<Rational> table;
  table.reserve(model.values().size());
  for (const auto& v : model.values()) table.push_back(detail::from_text(v.text));
  const auto lo_ids = model.lower_ids();
  const auto hi_ids = model.upper_ids();
  for (std::uint32_t s = 0; s < model.num_states(); ++s) {
    for (std::uint32_t c = model.choice_begin(ModelState(s)); c < model.choice_end(ModelState(s));
         ++c) {
      Rational sum_lo(0), sum_hi(0);
      std::vector<std::uint32_t> targets;
      for (std::uint32_t t = model.row_begin(c); t < model.row_end(c); ++t) {
        const Rational& lo = table[lo_ids[t]];
        const Rational& hi = table[hi_ids[t]];
        const std::string succ = "'" + model.state_name(model.target(t)) + "'";
        if (lo < Rational(0)) findings.push_back(row_name(model, s, c) + ": negative lower bound for " + succ);
        if (hi > Rational(1)) findings.push_back(row_name(model, s, c) + ": upper bound above 1 for " + succ);
        if (lo > hi) findings.push_back(row_name(model, s, c) + ": lower bound above upper bound for " + succ);
        sum_lo += lo;
        sum_hi += hi;
        targets.push_back(model.target(t).value());
      }
      std::sort(targets.begin(), targets.end());
      if (std::adjacent_find(targets.begin(), targets.end()) != targets.end())
        findings.push_back(row_name(model, s, c) + ": a successor is repeated");
      if (model.row_begin(c) == model.row_end(c))
        findings.push_back(row_name(model, s, c) + ": empty row");
      else {
        if (sum_lo > Rational(1))
          findings.push_back(row_name(model, s, c) + ": sum of lower bounds " +
                             detail::rational_text(sum_lo) + " exceeds 1");
        if (sum_hi < Rational(1))
          findings.push_back(row_name(model, s, c) + ": sum of upper bounds " +
                             detail::rational_text(sum_hi) + " is below 1");
      }
    }
  }
  return findings;
}

ExactReachabilityResult exact_robust_reachability(const IntervalModel& model,
                                                  const std::vector<bool>& goal,
                                                  std::span<const std::uint32_t> horizons,
                                                  Quantifier quantifier,
                                                  std::span<const ModelState> report,
                                                  bool record_policy) {
  const std::uint32_t n = model.num_states();
  if (goal.size() != n) throw std::invalid_argument("exact_robust_reachability: goal size mismatch");
  if (horizons.empty()) throw std::invalid_argument("exact_robust_reachability: no horizon given");
  const bool one_choice = quantifier == Quantifier::Min || quantifier == Quantifier::Max;
  const bool nature_min =
      quantifier == Quantifier::Min || quantifier == Quantifier::MaxMin || quantifier == Quantifier::MinMin;
  const bool ctrl_max = quantifier != Quantifier::MinMin && quantifier != Quantifier::MinMax;

  std::vector<Rational> table;
  table.reserve(model.values().size());
  for (const auto& v : model.values()) table.push_back(detail::from_text(v.text));
  const auto lo_ids = model.lower_ids();
  const auto hi_ids = model.upper_ids();

  ExactReachabilityResult result;
  result.quantifier = quantifier;
  result.horizons.assign(horizons.begin(), horizons.end());
  result.max_horizon = *std::max_element(horizons.begin(), horizons.end());
  if (report.empty()) {
    for (std::uint32_t s = 0; s < n; ++s) result.states.emplace_back(s);
  } else {
    result.states.assign(report.begin(), report.end());
  }
  result.values.resize(horizons.size());
  if (record_policy)
    result.policy.assign(static_cast<std::size_t>(result.max_horizon) * n,
                         std::numeric_limits<std::uint32_t>::max());

  std::vector<Rational> prev(n), next(n);
  for (std::uint32_t s = 0; s < n; ++s) {
    prev[s] = goal[s] ? Rational(1) : Rational(0);
    const std::uint32_t choices = model.choice_end(ModelState(s)) - model.choice_begin(ModelState(s));
    if (one_choice && choices > 1)
      throw std::invalid_argument("exact_robust_reachability: state '" +
                                  model.state_name(ModelState(s)) + "' has several choices");
  }
  next = prev;
  auto snapshot = [&](std::uint32_t h) {
    for (std::size_t i = 0; i < result.horizons.size(); ++i) {
      if (result.horizons[i] != h) continue;
      result.values[i].clear();
      for (ModelState s : result.states) result.values[i].push_back(detail::to_exact_number(prev[s.index()]));
    }
  };
  snapshot(0);

  std::vector<std::uint32_t> order;
  // A state none of whose successors changed value in the last step keeps its value and choice.
  std::vector<char> changed(n, 1), changed_next(n, 0);
  for (std::uint32_t h = 1; h <= result.max_horizon; ++h) {
    for (std::uint32_t s = 0; s < n; ++s) {
      const std::uint32_t c0 = model.choice_begin(ModelState(s));
      const std::uint32_t c1 = model.choice_end(ModelState(s));
      changed_next[s] = 0;
      if (goal[s] || c0 == c1) continue;
      if (h > 1) {
        bool dirty = false;
        for (std::uint32_t t = model.row_begin(c0); t < model.row_end(c1 - 1) && !dirty; ++t)
          dirty = changed[model.target(t).index()] != 0;
        if (!dirty) {
          next[s] = prev[s];
          if (record_policy)
            result.policy[static_cast<std::size_t>(h - 1) * n + s] =
                result.policy[static_cast<std::size_t>(h - 2) * n + s];
          continue;
        }
      }
      Rational best;
      std::uint32_t best_choice = std::numeric_limits<std::uint32_t>::max();
      for (std::uint32_t c = c0; c < c1; ++c) {
        const std::uint32_t b = model.row_begin(c);
        const std::uint32_t e = model.row_end(c);
        // Greedy: everybody gets its lower bound; the rest goes to the successors in order of
        // value (ascending when nature minimizes, descending when it maximizes).
        order.resize(e - b);
        std::iota(order.begin(), order.end(), b);
        std::stable_sort(order.begin(), order.end(), [&](std::uint32_t x, std::uint32_t y) {
          const Rational& vx = prev[model.target(x).index()];
          const Rational& vy = prev[model.target(y).index()];
          return nature_min ? vx < vy : vy < vx;
        });
        Rational value(0);
        Rational free(1);
        for (std::uint32_t t = b; t < e; ++t) {
          value += table[lo_ids[t]] * prev[model.target(t).index()];
          free -= table[lo_ids[t]];
        }
        for (std::uint32_t t : order) {
          if (free == Rational(0)) break;
          Rational room = table[hi_ids[t]] - table[lo_ids[t]];
          const Rational give = room < free ? room : free;
          value += give * prev[model.target(t).index()];
          free -= give;
        }
        if (best_choice == std::numeric_limits<std::uint32_t>::max() ||
            (ctrl_max ? best < value : value < best)) {
          best = value;
          best_choice = c;
        }
      }
      changed_next[s] = best != prev[s];
      next[s] = best;
      if (record_policy) result.policy[static_cast<std::size_t>(h - 1) * n + s] = best_choice;
    }
    std::swap(prev, next);
    std::swap(changed, changed_next);
    snapshot(h);
  }
  return result;
}

}  // namespace twtlkit::verify
