// Assumption-1 interval models of product MDPs (see product_interval.hpp).
#include "twtlkit/verify/product_interval.hpp"

#include <cmath>
#include <algorithm>
#include <map>
#include <tuple>
#include <sstream>
#include <stdexcept>

#include "twtlkit/verify/probability_text.hpp"

namespace twtlkit::verify {

ExactNumber exact_epsilon(double epsilon_estimate) {
  if (!(epsilon_estimate >= 0.0 && epsilon_estimate < 1.0))
    throw std::invalid_argument("epsilon_i must lie in [0, 1)");
  return *parse_exact(shortest_decimal(epsilon_estimate));
}

std::string product_state_name(const mdp::ProductMdp& product, const mdp::LabeledMdp& mdp,
                               mdp::ProductState p) {
  if (product.rejected(p)) return "rejected";
  const mdp::MdpState s = product.mdp_state(p);
  std::ostringstream name;
  if (mdp.state_name(s).empty()) name << 's' << s.value();
  else name << mdp.state_name(s);
  name << "|q" << product.dfa_state(p).value();
  if (product.has_secondary()) {
    const auto q2 = product.secondary_dfa_state(p);
    name << ',';
    if (q2.valid()) name << q2.value();
    else name << 'x';
  }
  return name.str();
}

namespace {

struct Endpoints {
  std::uint32_t intended_lo, intended_hi, other_lo, other_hi;
};

// Interval endpoints (value ids in the builder) for choices with k intended successors.
class EndpointCache {
 public:
  EndpointCache(IntervalModelBuilder& b, const ExactNumber& eps) : b_(b), eps_(eps) {
    one_ = id(*parse_exact("1"));
    zero_ = id(*parse_exact("0"));
  }
  std::uint32_t one() const { return one_; }
  const Endpoints& get(std::size_t k) {
    auto it = cache_.find(k);
    if (it != cache_.end()) return it->second;
    const ExactNumber one = *parse_exact("1");
    const ExactNumber keep = exact_sub(one, eps_);  // 1 − ε_i
    // (k−1)(1 − ε_i) and k(1 − ε_i) by repeated exact addition (k is tiny).
    ExactNumber km1 = *parse_exact("0");
    for (std::size_t i = 1; i < k; ++i) km1 = exact_add(km1, keep);
    const ExactNumber kk = exact_add(km1, keep);
    const ExactNumber others_hi = k == 1 ? eps_ : exact_sub(one, kk);
    if (compare_exact(others_hi, *parse_exact("0")) < 0) {
      std::ostringstream message;
      message << "Assumption 1 is contradictory: " << k
              << " intended successors each with probability >= 1 - eps_i = " << keep.text;
      throw std::invalid_argument(message.str());
    }
    Endpoints e;
    e.intended_lo = id(keep);
    e.intended_hi = id(k == 1 ? one : exact_sub(one, km1));
    e.other_lo = zero_;
    e.other_hi = id(others_hi);
    return cache_.emplace(k, e).first->second;
  }

  /// The id of a + b (clamped to 1 when `clamp`): the interval of several MDP successors that
  /// land on one product state (the shared rejected state). Exact: projecting the row polytope
  /// {lo ≤ p ≤ hi, Σ p = 1} onto merged coordinates gives exactly the summed box.
  std::uint32_t sum(std::uint32_t a, std::uint32_t b, bool clamp) {
    const auto key = std::make_tuple(a, b, clamp);
    auto it = sums_.find(key);
    if (it != sums_.end()) return it->second;
    ExactNumber total = exact_add(numbers_.at(a), numbers_.at(b));
    if (clamp && compare_exact(total, numbers_.at(one_)) > 0) total = numbers_.at(one_);
    const std::uint32_t r = id(total);
    sums_.emplace(key, r);
    return r;
  }

 private:
  std::uint32_t id(const ExactNumber& x) {
    const std::uint32_t i = b_.value(x);
    numbers_.emplace(i, x);
    return i;
  }

  IntervalModelBuilder& b_;
  ExactNumber eps_;
  std::map<std::uint32_t, ExactNumber> numbers_;
  std::map<std::tuple<std::uint32_t, std::uint32_t, bool>, std::uint32_t> sums_;
  std::uint32_t one_ = 0, zero_ = 0;
  std::map<std::size_t, Endpoints> cache_;
};

ProductIntervalModel build(const mdp::ProductMdp& product, const mdp::LabeledMdp& mdp,
                           const mdp::Policy* policy, const ExactNumber& epsilon,
                           std::span<const mdp::ProductState> initial) {
  const std::uint32_t n = product.num_states();
  if (policy && policy->choice.size() != n)
    throw std::invalid_argument("assumption1_dtmc: the policy has " +
                                std::to_string(policy->choice.size()) + " entries for " +
                                std::to_string(n) + " product states");
  ProductIntervalModel out;
  out.epsilon = epsilon;
  out.model_of.assign(n, ModelState::invalid());

  // States kept: reachable (under the policy, or under any choice) from the initial states.
  auto visit_choices = [&](mdp::ProductState p, auto&& f) {
    if (policy) {
      f(policy->at(p));
    } else {
      for (auto c = product.first_choice(p); c < product.end_choice(p); c = mdp::ProductChoice(c.value() + 1)) f(c);
    }
  };
  std::vector<mdp::ProductState> order;
  std::vector<char> seen(n, 0);
  auto push = [&](mdp::ProductState p) {
    if (!p.valid() || seen[p.index()]) return;
    seen[p.index()] = 1;
    order.push_back(p);
  };
  if (initial.empty()) {
    for (std::uint32_t p = 0; p < n; ++p) push(mdp::ProductState(p));
  } else {
    for (auto p : initial) push(p);
    for (std::size_t i = 0; i < order.size(); ++i)
      visit_choices(order[i], [&](mdp::ProductChoice c) {
        for (auto q : product.successors(c)) push(q);
      });
  }

  IntervalModelBuilder b(policy ? ModelType::Idtmc : ModelType::Imdp);
  std::size_t transitions = 0;
  for (auto p : order) visit_choices(p, [&](mdp::ProductChoice c) { transitions += product.successors(c).size(); });
  b.reserve(order.size(), transitions);
  for (auto p : order) {
    out.model_of[p.index()] = b.add_state(product_state_name(product, mdp, p));
    out.product_of.push_back(p);
    out.goal.push_back(product.accepting(p));
  }
  EndpointCache ends(b, epsilon);
  struct Entry {
    std::uint32_t to, lo, hi;
  };
  std::vector<Entry> row;
  const std::uint32_t loop_action = b.action(policy ? "" : "loop");
  std::vector<std::uint32_t> action_ids(mdp.action_names().size());
  for (std::size_t a = 0; a < action_ids.size(); ++a) action_ids[a] = b.action(policy ? "" : mdp.action_names()[a]);
  for (auto p : order) {
    const ModelState from = out.model_of[p.index()];
    visit_choices(p, [&](mdp::ProductChoice c) {
      const auto succ = product.successors(c);
      const std::size_t k = product.intended(c).size();
      if (!product.mdp_choice(c).valid()) {  // absorbing self-loop
        b.add_transition(from, loop_action, out.model_of[succ[0].index()], ends.one(), ends.one());
        return;
      }
      const std::uint32_t action = action_ids[product.action(c).index()];
      const Endpoints& e = ends.get(k);
      row.clear();
      for (std::size_t j = 0; j < succ.size(); ++j) {
        const ModelState to = out.model_of[succ[j].index()];
        row.push_back(j < k ? Entry{to.value(), e.intended_lo, e.intended_hi}
                            : Entry{to.value(), e.other_lo, e.other_hi});
      }
      // Several MDP successors may map to one product state (the shared rejected state):
      // merge them by summing their intervals.
      std::sort(row.begin(), row.end(), [](const Entry& x, const Entry& y) { return x.to < y.to; });
      std::size_t w = 0;
      for (std::size_t j = 0; j < row.size(); ++j) {
        if (w > 0 && row[w - 1].to == row[j].to) {
          row[w - 1].lo = ends.sum(row[w - 1].lo, row[j].lo, false);
          row[w - 1].hi = ends.sum(row[w - 1].hi, row[j].hi, true);
        } else {
          row[w++] = row[j];
        }
      }
      row.resize(w);
      for (const Entry& x : row) b.add_transition(from, action, ModelState(x.to), x.lo, x.hi);
    });
  }
  auto built = b.build();
  if (!built.model) {
    const auto& pr = built.problems.front();
    throw std::invalid_argument("Assumption-1 interval model is invalid: " + pr.message);
  }
  out.model = std::move(*built.model);
  return out;
}

}  // namespace

ProductIntervalModel assumption1_dtmc(const mdp::ProductMdp& product, const mdp::LabeledMdp& mdp,
                                      const mdp::Policy& policy, const ExactNumber& epsilon,
                                      std::span<const mdp::ProductState> initial) {
  return build(product, mdp, &policy, epsilon, initial);
}

ProductIntervalModel assumption1_mdp(const mdp::ProductMdp& product, const mdp::LabeledMdp& mdp,
                                     const ExactNumber& epsilon,
                                     std::span<const mdp::ProductState> initial) {
  return build(product, mdp, nullptr, epsilon, initial);
}

}  // namespace twtlkit::verify
