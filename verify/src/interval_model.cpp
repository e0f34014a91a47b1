// IntervalModel storage and its validating builder (see interval_model.hpp).
#include "twtlkit/verify/interval_model.hpp"

#include <algorithm>
#include <limits>
#include <map>
#include <stdexcept>

#include "decimal_enclosure.hpp"
#include "rational.hpp"

namespace twtlkit::verify {

std::string_view to_string(ModelType type) { return type == ModelType::Idtmc ? "idtmc" : "imdp"; }

std::optional<ModelState> IntervalModel::find_state(std::string_view name) const {
  const auto it = state_index_.find(std::string(name));
  if (it == state_index_.end()) return std::nullopt;
  return ModelState(it->second);
}

ExactNumber IntervalModel::value(std::uint32_t id) const {
  if (value_canonical_.empty() || value_canonical_[id]) return values_[id];
  return detail::to_exact_number(detail::from_text(values_[id].text));
}

std::size_t IntervalModel::memory_bytes() const {
  std::size_t bytes = 0;
  for (const auto& n : state_names_) bytes += sizeof(std::string) + n.capacity() + 32;
  bytes += (group_start_.capacity() + choice_action_.capacity() + row_start_.capacity() +
            column_.capacity() + lower_id_.capacity() + upper_id_.capacity()) * 4;
  bytes += (lower_down_.capacity() + lower_up_.capacity() + upper_down_.capacity() +
            upper_up_.capacity()) * 8;
  return bytes;
}

ModelState IntervalModelBuilder::add_state(std::string name) {
  names_.push_back(std::move(name));
  return ModelState(static_cast<std::uint32_t>(names_.size() - 1));
}

std::uint32_t IntervalModelBuilder::action(std::string_view name) {
  if (const auto it = action_index_.find(name); it != action_index_.end()) return it->second;
  const auto [it, inserted] =
      action_index_.try_emplace(std::string(name), static_cast<std::uint32_t>(actions_.size()));
  if (inserted) actions_.emplace_back(name);
  return it->second;
}

std::uint32_t IntervalModelBuilder::value(const ExactNumber& number) {
  const auto [it, inserted] =
      value_index_.try_emplace(number.text, static_cast<std::uint32_t>(values_.size()));
  if (inserted) {
    values_.push_back(number);
    value_canonical_.push_back(1);
  }
  return it->second;
}

std::optional<std::uint32_t> IntervalModelBuilder::value_text(std::string_view text,
                                                              std::string* error) {
  if (const auto it = value_index_.find(text); it != value_index_.end()) return it->second;
  const auto id = static_cast<std::uint32_t>(values_.size());
  if (const auto enclosure = detail::decimal_enclosure(text)) {
    values_.push_back(ExactNumber{std::string(text), enclosure->down, enclosure->up});
    value_canonical_.push_back(0);
  } else {
    auto number = parse_exact(text, error);
    if (!number) return std::nullopt;
    values_.push_back(std::move(*number));
    value_canonical_.push_back(1);
  }
  value_index_.emplace(std::string(text), id);
  return id;
}

void IntervalModelBuilder::add_transition(ModelState from, std::uint32_t action, ModelState to,
                                          std::uint32_t lo, std::uint32_t hi) {
  entries_.push_back(Entry{from.value(), action, to.value(), lo, hi, static_cast<std::uint32_t>(entries_.size())});
}

void IntervalModelBuilder::reserve(std::size_t states, std::size_t transitions) {
  names_.reserve(states);
  entries_.reserve(transitions);
}

namespace {

using detail::Rational;

// Exact facts about the value table, each computed at most once and only when the double
// enclosures [down, up] cannot decide (a value read as text is parsed exactly only then).
class ValueFacts {
 public:
  explicit ValueFacts(const std::vector<ExactNumber>& values)
      : values_(values), exact_(values.size()), in_unit_(values.size(), -1) {}
  const Rational& exact(std::uint32_t id) {
    if (!exact_[id]) exact_[id] = detail::from_text(values_[id].text);
    return *exact_[id];
  }
  /// 0 ≤ v ≤ 1.
  bool in_unit(std::uint32_t id) {
    if (in_unit_[id] < 0) {
      const ExactNumber& v = values_[id];
      if (v.down >= 0 && v.up <= 1) in_unit_[id] = 1;
      else if (v.up < 0 || v.down > 1) in_unit_[id] = 0;
      else in_unit_[id] = exact(id) >= Rational(0) && exact(id) <= Rational(1);
    }
    return in_unit_[id] != 0;
  }
  /// lo ≤ hi.
  bool ordered(std::uint32_t lo, std::uint32_t hi) {
    if (values_[lo].up <= values_[hi].down) return true;
    if (values_[lo].down > values_[hi].up) return false;
    return exact(lo) <= exact(hi);
  }

 private:
  const std::vector<ExactNumber>& values_;
  std::vector<std::optional<Rational>> exact_;
  std::vector<signed char> in_unit_;
};

}  // namespace

BuildResult IntervalModelBuilder::build() {
  BuildResult result;
  auto problem = [&](std::uint32_t state, std::uint32_t action, std::size_t entry,
                     std::string message) {
    const bool named = type_ == ModelType::Imdp && action < actions_.size();
    result.problems.push_back(
        ModelProblem{ModelState(state), named ? actions_[action] : "", entry, std::move(message)});
  };

  if (names_.size() >= std::numeric_limits<std::uint32_t>::max() ||
      entries_.size() >= std::numeric_limits<std::uint32_t>::max()) {
    result.problems.push_back(
        ModelProblem{ModelState::invalid(), "", 0, "model too large (limit 2^32-1 states/transitions)"});
    return result;
  }

  IntervalModel m;
  m.type_ = type_;
  m.state_names_ = std::move(names_);
  m.state_index_.reserve(m.state_names_.size());
  for (std::uint32_t i = 0; i < m.state_names_.size(); ++i) {
    if (m.state_names_[i].empty())
      problem(i, 0, 0, "state " + std::to_string(i) + " has an empty name");
    if (!m.state_index_.try_emplace(m.state_names_[i], i).second)
      problem(i, 0, 0, "duplicate state name '" + m.state_names_[i] + "'");
  }
  const std::uint32_t n = static_cast<std::uint32_t>(m.state_names_.size());

  ValueFacts facts(values_);

  // In an interval DTMC every transition of a state belongs to its single choice.
  if (type_ == ModelType::Idtmc) {
    actions_.assign(1, "");
    for (auto& e : entries_) e.action = 0;
  }
  for (const auto& e : entries_) {
    if (e.from >= n || e.to >= n) {
      result.problems.push_back(ModelProblem{ModelState::invalid(), "", e.order,
                                             "transition refers to an unknown state id"});
      return result;
    }
  }
  auto full_less = [](const Entry& a, const Entry& b) {
    if (a.from != b.from) return a.from < b.from;
    if (a.action != b.action) return a.action < b.action;
    if (a.to != b.to) return a.to < b.to;
    return a.order < b.order;
  };
  // Builders and model files usually list each state's transitions together (product models and
  // DRN files also in row order, model files in any action order): then only each state's few
  // entries need sorting. The order is total (entry order breaks ties), so the result is the one
  // a sort of all entries gives.
  bool states_contiguous = true;
  for (std::size_t k = 1; k < entries_.size() && states_contiguous; ++k)
    states_contiguous = entries_[k - 1].from <= entries_[k].from;
  if (states_contiguous) {
    for (std::size_t b = 0; b < entries_.size();) {
      std::size_t e = b + 1;
      while (e < entries_.size() && entries_[e].from == entries_[b].from) ++e;
      const auto first = entries_.begin() + static_cast<std::ptrdiff_t>(b);
      const auto last = entries_.begin() + static_cast<std::ptrdiff_t>(e);
      if (!std::is_sorted(first, last, full_less)) std::sort(first, last, full_less);
      b = e;
    }
  } else {
    std::sort(entries_.begin(), entries_.end(), full_less);
  }

  // Memo of exact row-sum decisions keyed by the multiset of endpoint ids (product models
  // repeat a handful of row shapes many times).
  std::map<std::vector<std::uint32_t>, std::string> sum_memo;
  std::map<std::pair<std::uint32_t, std::uint32_t>, bool> order_memo;

  m.column_.reserve(entries_.size());
  m.lower_id_.reserve(entries_.size());
  m.upper_id_.reserve(entries_.size());
  m.group_start_.assign(1, 0);
  m.row_start_.assign(1, 0);
  std::size_t i = 0;
  for (std::uint32_t s = 0; s < n; ++s) {
    while (i < entries_.size() && entries_[i].from == s) {
      const std::uint32_t action = entries_[i].action;
      const std::size_t row_first = i;
      double sum_lo = 0;
      double sum_hi = 0;
      bool row_ok = true;
      for (; i < entries_.size() && entries_[i].from == s && entries_[i].action == action; ++i) {
        const Entry& e = entries_[i];
        if (i > row_first && entries_[i - 1].to == e.to) {
          problem(s, action, e.order,
                  "successor '" + m.state_names_[e.to] + "' is listed twice in this row");
          row_ok = false;
        }
        for (std::uint32_t id : {e.lo, e.hi}) {
          if (!facts.in_unit(id)) {
            problem(s, action, e.order,
                    "probability " + detail::rational_text(facts.exact(id)) + " of successor '" + m.state_names_[e.to] +
                        "' is outside [0, 1]");
            row_ok = false;
          }
        }
        // The enclosures decide lo ≤ hi almost always; only the rest go through the memo.
        if (e.lo != e.hi && values_[e.lo].up > values_[e.hi].down) {
          auto [it, fresh] = order_memo.try_emplace({e.lo, e.hi}, true);
          if (fresh) it->second = facts.ordered(e.lo, e.hi);
          if (!it->second) {
            problem(s, action, e.order,
                    "lower bound " + detail::rational_text(facts.exact(e.lo)) + " exceeds upper bound " +
                        detail::rational_text(facts.exact(e.hi)) + " for successor '" + m.state_names_[e.to] + "'");
            row_ok = false;
          }
        }
        sum_lo += values_[e.lo].up;
        sum_hi += values_[e.hi].down;
        m.column_.push_back(e.to);
        m.lower_id_.push_back(e.lo);
        m.upper_id_.push_back(e.hi);
      }
      const std::size_t d = i - row_first;
      // Σ lo ≤ 1 ≤ Σ hi. The double sums (of upward/downward enclosures, rounding error below
      // d·2^-53 relative) decide unless they land within 1e-6 of 1; then decide exactly.
      const bool decided = d < 1000000 && sum_lo <= 1 - 1e-6 && sum_hi >= 1 + 1e-6;
      if (row_ok && !decided) {
        std::vector<std::uint32_t> key;
        key.reserve(2 * d + 1);
        for (std::size_t k = row_first; k < i; ++k) key.push_back(entries_[k].lo);
        std::sort(key.begin(), key.end());
        key.push_back(std::numeric_limits<std::uint32_t>::max());
        const std::size_t mid = key.size();
        for (std::size_t k = row_first; k < i; ++k) key.push_back(entries_[k].hi);
        std::sort(key.begin() + static_cast<std::ptrdiff_t>(mid), key.end());
        auto [it, fresh] = sum_memo.try_emplace(std::move(key));
        if (fresh) {
          Rational lo(0);
          Rational hi(0);
          for (std::size_t k = row_first; k < i; ++k) {
            lo += facts.exact(entries_[k].lo);
            hi += facts.exact(entries_[k].hi);
          }
          if (lo > Rational(1))
            it->second = "sum of lower bounds " + detail::rational_text(lo) + " exceeds 1";
          else if (hi < Rational(1))
            it->second = "sum of upper bounds " + detail::rational_text(hi) + " is below 1";
        }
        if (!it->second.empty()) problem(s, action, entries_[row_first].order, it->second);
      }
      m.choice_action_.push_back(action);
      m.row_start_.push_back(static_cast<std::uint32_t>(m.column_.size()));
    }
    m.group_start_.push_back(static_cast<std::uint32_t>(m.choice_action_.size()));
  }
  if (!result.problems.empty()) return result;
  // The staging entries are done with: give their memory back before the enclosure arrays take
  // theirs (a lower peak, issue 13 §4).
  std::vector<Entry>().swap(entries_);

  m.action_names_ = std::move(actions_);
  m.values_ = std::move(values_);
  m.value_canonical_ = std::move(value_canonical_);
  const std::size_t t = m.column_.size();
  for (auto* v : {&m.lower_down_, &m.lower_up_, &m.upper_down_, &m.upper_up_}) v->resize(t);
  for (std::size_t k = 0; k < t; ++k) {
    const ExactNumber& lo = m.values_[m.lower_id_[k]];
    const ExactNumber& hi = m.values_[m.upper_id_[k]];
    // Clamp to [0, 1] (the exact values are inside, so this only tightens enclosures).
    m.lower_down_[k] = std::max(0.0, lo.down);
    m.lower_up_[k] = std::min(1.0, lo.up);
    m.upper_down_[k] = std::max(0.0, hi.down);
    m.upper_up_[k] = std::min(1.0, hi.up);
  }
  values_.clear();
  value_canonical_.clear();
  value_index_.clear();
  action_index_.clear();
  result.model = std::move(m);
  return result;
}

}  // namespace twtlkit::verify
