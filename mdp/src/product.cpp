#include "twtlkit/mdp/product.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

namespace twtlkit::mdp {

// Grants product.cpp's builder access to ProductMdp's private storage.
struct ProductAccess {
  static ProductMdp build(const LabeledMdp& mdp, const automata::Dfa& a1, const automata::Dfa* a2,
                          const ProductOptions& options);
};

namespace {
constexpr std::uint32_t kUnset = std::numeric_limits<std::uint32_t>::max();
}

ProductMdp ProductAccess::build(const LabeledMdp& mdp, const automata::Dfa& a1, const automata::Dfa* a2,
                                const ProductOptions& options) {
  const std::vector<logic::Letter> l1 = letters_for(mdp, a1.propositions());
  const std::vector<logic::Letter> l2 = a2 ? letters_for(mdp, a2->propositions()) : std::vector<logic::Letter>{};

  ProductMdp p;
  p.has_secondary_ = a2 != nullptr;
  p.primary_kind_ = a1.kind();
  p.epsilon_estimate_ = mdp.epsilon_estimate();
  p.q1_count_ = a1.num_states();
  // The secondary coordinate has one extra value, num_states(), standing for "A2 has rejected".
  p.q2_count_ = a2 ? std::uint64_t{a2->num_states()} + 1 : 1;
  const std::uint64_t entries = std::uint64_t{mdp.num_states()} * p.q1_count_ * p.q2_count_;
  if (entries > options.max_index_entries)
    throw std::length_error("product: |S|·|Q| = " + std::to_string(entries) + " exceeds the limit of " +
                            std::to_string(options.max_index_entries) + " (ProductOptions::max_index_entries)");
  ProductMdp::Big<std::uint32_t> id_of(static_cast<std::size_t>(entries), kUnset);
  p.mdp_action_.reserve(mdp.num_choices());
  p.mdp_reward_.reserve(mdp.num_choices());
  p.mdp_intended_.reserve(mdp.num_choices());
  for (std::uint32_t c = 0; c < mdp.num_choices(); ++c) {
    p.mdp_action_.push_back(mdp.action(Choice(c)));
    p.mdp_reward_.push_back(mdp.reward(Choice(c)));
    p.mdp_intended_.push_back(static_cast<std::uint32_t>(mdp.intended(Choice(c)).size()));
  }

  const auto key = [&](MdpState s, DfaState q1, DfaState q2) {
    const std::uint64_t q2v = a2 ? (q2.valid() ? q2.value() : a2->num_states()) : 0;
    return (std::uint64_t{s.value()} * p.q1_count_ + q1.value()) * p.q2_count_ + q2v;
  };
  const auto new_state = [&](MdpState s, DfaState q1, DfaState q2, bool acc) {
    if (p.state_mdp_.size() >= options.max_states)
      throw std::length_error("product: more than " + std::to_string(options.max_states) +
                              " reachable states (ProductOptions::max_states)");
    p.state_mdp_.push_back(s);
    p.state_q1_.push_back(q1);
    if (a2) p.state_q2_.push_back(q2);
    p.accepting_.push_back(acc ? 1 : 0);
    if (acc) ++p.num_accepting_;
    return ProductState(static_cast<std::uint32_t>(p.state_mdp_.size() - 1));
  };
  const auto rejected = [&] {
    if (!p.rejected_.valid()) p.rejected_ = new_state(MdpState::invalid(), DfaState::invalid(), DfaState::invalid(), false);
    return p.rejected_;
  };
  // The product image of MDP state s' entered from DFA states (q1, q2): (s', δ1(q1, l(s')), δ2(…)).
  const auto enter = [&](MdpState s, DfaState q1, DfaState q2) {
    const DfaState n1 = a1.next(q1, l1[s.index()]);
    if (!n1.valid()) return rejected();
    const DfaState n2 = (a2 && q2.valid()) ? a2->next(q2, l2[s.index()]) : DfaState::invalid();
    auto& slot = id_of[key(s, n1, n2)];
    if (slot == kUnset) slot = new_state(s, n1, n2, a1.accepting(n1)).value();
    return ProductState(slot);
  };

  p.initial_of_.assign(mdp.num_states(), ProductState::invalid());
  const auto seed = [&](MdpState s) {
    if (!s.valid() || s.index() >= mdp.num_states())
      throw std::invalid_argument("product: initial MDP state " + std::to_string(s.value()) + " out of range");
    p.initial_of_[s.index()] = enter(s, a1.initial(), a2 ? a2->initial() : DfaState::invalid());
  };
  if (options.initial_states.empty())
    for (std::uint32_t s = 0; s < mdp.num_states(); ++s) seed(MdpState(s));
  else
    for (MdpState s : options.initial_states) seed(s);

  // States are numbered in discovery order, so processing them by id is a breadth-first search.
  for (std::uint32_t pi = 0; pi < p.state_mdp_.size(); ++pi) {
    const ProductState ps(pi);
    const bool absorbing = p.accepting_[pi] != 0 || ps == p.rejected_;
    if (absorbing) {
      p.choice_mdp_.push_back(Choice::invalid());
      p.successors_.push_back(ps);
      p.succ_begin_.push_back(static_cast<std::uint32_t>(p.successors_.size()));
    } else {
      const MdpState s = p.state_mdp_[pi];
      const DfaState q1 = p.state_q1_[pi];
      const DfaState q2 = a2 ? p.state_q2_[pi] : DfaState::invalid();
      for (Choice c = mdp.first_choice(s); c < mdp.end_choice(s); c = Choice(c.value() + 1)) {
        p.choice_mdp_.push_back(c);
        for (MdpState t : mdp.successors(c)) p.successors_.push_back(enter(t, q1, q2));
        p.succ_begin_.push_back(static_cast<std::uint32_t>(p.successors_.size()));
      }
    }
    if (p.successors_.size() > std::numeric_limits<std::uint32_t>::max() - 1)
      throw std::length_error("product: more than 2^32 transitions");
    if (p.choice_mdp_.size() > std::numeric_limits<std::uint32_t>::max() - 1)
      throw std::length_error("product: more than 2^32 choices");
    p.choice_begin_.push_back(static_cast<std::uint32_t>(p.choice_mdp_.size()));
  }

  // find_state's index: keep the dense table when it costs at most ~4x the sorted pairs.
  if (!options.force_sorted_index && entries <= 16 * std::uint64_t{p.state_mdp_.size()} + (1u << 16)) {
    p.dense_index_ = std::move(id_of);
  } else {
    id_of = {};
    p.sorted_index_.reserve(p.state_mdp_.size());
    for (std::uint32_t pi = 0; pi < p.state_mdp_.size(); ++pi) {
      if (ProductState(pi) == p.rejected_) continue;
      p.sorted_index_.emplace_back(
          key(p.state_mdp_[pi], p.state_q1_[pi], a2 ? p.state_q2_[pi] : DfaState::invalid()), ProductState(pi));
    }
    std::sort(p.sorted_index_.begin(), p.sorted_index_.end());
  }
  return p;
}

ProductState ProductMdp::find_state(MdpState s, DfaState q1, DfaState q2) const {
  if (!s.valid() || !q1.valid() || s.index() >= initial_of_.size() || q1.value() >= q1_count_)
    return ProductState::invalid();
  std::uint64_t q2v = 0;
  if (has_secondary_) q2v = q2.valid() ? q2.value() : q2_count_ - 1;
  if (q2v >= q2_count_) return ProductState::invalid();
  const std::uint64_t k = (std::uint64_t{s.value()} * q1_count_ + q1.value()) * q2_count_ + q2v;
  if (!dense_index_.empty()) {
    const std::uint32_t id = dense_index_[static_cast<std::size_t>(k)];
    return id == kUnset ? ProductState::invalid() : ProductState(id);
  }
  auto it = std::lower_bound(sorted_index_.begin(), sorted_index_.end(), std::make_pair(k, ProductState(0)),
                             [](const auto& x, const auto& y) { return x.first < y.first; });
  if (it == sorted_index_.end() || it->first != k) return ProductState::invalid();
  return it->second;
}

ProductState ProductMdp::state_of(ProductChoice c) const {
  // choice_begin_ is non-decreasing; the owner is the last state whose first choice is <= c.
  const auto it = std::upper_bound(choice_begin_.begin(), choice_begin_.end(), c.value());
  return ProductState(static_cast<std::uint32_t>(it - choice_begin_.begin() - 1));
}

ProductMdp build_product(const LabeledMdp& mdp, const automata::Dfa& dfa, const ProductOptions& options) {
  return ProductAccess::build(mdp, dfa, nullptr, options);
}

ProductMdp build_product(const LabeledMdp& mdp, const automata::Dfa& primary, const automata::Dfa& secondary,
                         const ProductOptions& options) {
  return ProductAccess::build(mdp, primary, &secondary, options);
}

std::string to_dot(const ProductMdp& product, const LabeledMdp& mdp, const DotOptions& options) {
  if (product.num_states() > options.max_states)
    throw std::length_error("to_dot: " + std::to_string(product.num_states()) + " states exceed the limit of " +
                            std::to_string(options.max_states));
  std::string out = "digraph product {\n  rankdir=LR;\n  node [shape=circle];\n";
  for (std::uint32_t pi = 0; pi < product.num_states(); ++pi) {
    const ProductState p(pi);
    out += "  p" + std::to_string(pi) + " [label=\"";
    if (product.rejected(p)) {
      out += "rejected\", shape=box];\n";
      continue;
    }
    const MdpState s = product.mdp_state(p);
    out += mdp.state_name(s).empty() ? "s" + std::to_string(s.value()) : mdp.state_name(s);
    out += ",q" + std::to_string(product.dfa_state(p).value());
    if (product.has_secondary()) {
      const DfaState q2 = product.secondary_dfa_state(p);
      out += q2.valid() ? ",r" + std::to_string(q2.value()) : ",r-";
    }
    out += "\"";
    if (product.accepting(p)) out += ", shape=doublecircle";
    out += "];\n";
  }
  for (std::uint32_t pi = 0; pi < product.num_states(); ++pi) {
    const ProductState p(pi);
    for (ProductChoice c = product.first_choice(p); c < product.end_choice(p); c = ProductChoice(c.value() + 1)) {
      const auto succ = product.successors(c);
      const std::size_t n_int = product.intended(c).size();
      const std::string label = product.action(c).valid() ? mdp.action_names()[product.action(c).index()] : "";
      for (std::size_t k = 0; k < succ.size(); ++k) {
        if (options.intended_only && k >= n_int) break;
        out += "  p" + std::to_string(pi) + " -> p" + std::to_string(succ[k].value()) + " [label=\"" + label +
               "\"" + (k < n_int ? "" : ", style=dashed") + "];\n";
      }
    }
  }
  out += "}\n";
  return out;
}

}  // namespace twtlkit::mdp
