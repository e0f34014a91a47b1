// Seeded property tests on random small MDPs × random DFAs:
//  - the product equals a naive set-based construction of Def. 4.2 (reachable pairs, labels read
//    on entering, rejection to one state, acceptance);
//  - the BFS distance equals a Bellman–Ford style fixed point D(p) = 1 + min_a min_{p' intended} D(p');
//  - π^ε equals a brute-force argmin of eq. 8 with lowest-action tie-breaking.
#include <gtest/gtest.h>

#include <map>
#include <random>
#include <set>

#include "twtlkit/mdp/distance.hpp"
#include "twtlkit/mdp/pi_eps.hpp"
#include "twtlkit/mdp/product.hpp"

namespace twtlkit::mdp {
namespace {

using automata::Dfa;

struct RandomCase {
  LabeledMdp mdp;
  Dfa dfa;
};

RandomCase make_case(std::mt19937_64& rng) {
  std::uniform_int_distribution<int> n_states(1, 7), n_q(1, 6), coin(0, 99);
  const int n = n_states(rng);
  const std::uint32_t num_actions = 3;
  MdpBuilder b({"x", "y", "z"}, {"a", "b"}, 0.3);
  for (int s = 0; s < n; ++s) {
    std::vector<PropositionIndex> label;
    if (coin(rng) < 40) label.push_back(0);
    if (coin(rng) < 40) label.push_back(1);
    b.add_state(label);
  }
  for (int s = 0; s < n; ++s) {
    bool any = false;
    for (std::uint32_t a = 0; a < num_actions; ++a) {
      if (coin(rng) < 40 && !(a + 1 == num_actions && !any)) continue;
      any = true;
      std::vector<MdpState> support, intended;
      for (int t = 0; t < n; ++t)
        if (coin(rng) < 35) support.push_back(MdpState(static_cast<std::uint32_t>(t)));
      if (support.empty()) support.push_back(MdpState(static_cast<std::uint32_t>(coin(rng) % n)));
      std::shuffle(support.begin(), support.end(), rng);
      for (MdpState t : support)
        if (coin(rng) < 40) intended.push_back(t);
      if (intended.empty()) intended.push_back(support.front());
      b.add_choice(MdpState(static_cast<std::uint32_t>(s)), Action(a), 0.0, support, intended);
    }
  }
  const int q = n_q(rng);
  std::vector<DfaState> table(static_cast<std::size_t>(q) * 4);
  for (auto& e : table)
    e = coin(rng) < 20 ? DfaState::invalid() : DfaState(static_cast<std::uint32_t>(coin(rng) % q));
  std::vector<bool> acc(static_cast<std::size_t>(q));
  for (std::size_t i = 0; i < acc.size(); ++i) acc[i] = coin(rng) < 25;
  // The DFA's proposition order differs from the MDP's on purpose.
  Dfa dfa(automata::DfaKind::Normal, "", {"b", "a"}, static_cast<std::uint32_t>(q), DfaState(0), acc, table);
  return RandomCase{std::move(b).build(), std::move(dfa)};
}

logic::Letter letter_of(const LabeledMdp& m, MdpState s) {
  // DFA order {b, a}: bit 0 = b (MDP index 1), bit 1 = a (MDP index 0).
  logic::Letter l = 0;
  for (auto p : m.label(s)) l |= p == 1 ? 1u : 2u;
  return l;
}

TEST(ProductProperty, MatchesNaiveConstructionAndFixedPoints) {
  std::mt19937_64 rng(20261213);
  for (int iter = 0; iter < 600; ++iter) {
    const RandomCase rc = make_case(rng);
    const LabeledMdp& m = rc.mdp;
    const Dfa& A = rc.dfa;
    ProductOptions options;
    options.force_sorted_index = iter % 2 == 1;  // cover both find_state indexes
    const ProductMdp p = build_product(m, A, options);

    // Naive Def. 4.2 over reachable pairs; (-1,-1) is the rejected sink.
    using Pair = std::pair<int, int>;
    const Pair kRej{-1, -1};
    auto enter = [&](MdpState s, DfaState q) -> Pair {
      const DfaState n = A.next(q, letter_of(m, s));
      return n.valid() ? Pair{static_cast<int>(s.value()), static_cast<int>(n.value())} : kRej;
    };
    std::set<Pair> seen;
    std::vector<Pair> stack;
    for (std::uint32_t s = 0; s < m.num_states(); ++s) {
      const Pair i = enter(MdpState(s), A.initial());
      if (seen.insert(i).second) stack.push_back(i);
      const ProductState ps = p.initial_state(MdpState(s));
      ASSERT_TRUE(ps.valid());
      if (i == kRej) EXPECT_TRUE(p.rejected(ps));
      else {
        EXPECT_EQ(p.mdp_state(ps).value(), static_cast<std::uint32_t>(i.first));
        EXPECT_EQ(p.dfa_state(ps).value(), static_cast<std::uint32_t>(i.second));
      }
    }
    while (!stack.empty()) {
      const Pair x = stack.back();
      stack.pop_back();
      if (x == kRej || A.accepting(DfaState(static_cast<std::uint32_t>(x.second)))) continue;
      const MdpState s(static_cast<std::uint32_t>(x.first));
      for (Choice c = m.first_choice(s); c < m.end_choice(s); c = Choice(c.value() + 1))
        for (MdpState t : m.successors(c)) {
          const Pair y = enter(t, DfaState(static_cast<std::uint32_t>(x.second)));
          if (seen.insert(y).second) stack.push_back(y);
        }
    }
    ASSERT_EQ(p.num_states(), seen.size()) << "iteration " << iter;
    std::map<Pair, ProductState> id;
    for (std::uint32_t i = 0; i < p.num_states(); ++i) {
      const ProductState ps(i);
      const Pair key = p.rejected(ps) ? kRej
                                      : Pair{static_cast<int>(p.mdp_state(ps).value()),
                                             static_cast<int>(p.dfa_state(ps).value())};
      ASSERT_TRUE(seen.count(key));
      id[key] = ps;
      if (!p.rejected(ps)) {
        EXPECT_EQ(p.find_state(p.mdp_state(ps), p.dfa_state(ps)), ps);
        EXPECT_EQ(p.accepting(ps), A.accepting(p.dfa_state(ps)));
      }
    }
    // Transitions: each live product choice mirrors its MDP choice, successor by successor.
    for (std::uint32_t i = 0; i < p.num_states(); ++i) {
      const ProductState ps(i);
      if (p.absorbing(ps)) {
        EXPECT_EQ(p.state_of(p.first_choice(ps)), ps);
        continue;
      }
      const MdpState s = p.mdp_state(ps);
      ASSERT_EQ(p.end_choice(ps).value() - p.first_choice(ps).value(), m.num_choices(s));
      for (ProductChoice c = p.first_choice(ps); c < p.end_choice(ps); c = ProductChoice(c.value() + 1)) {
        EXPECT_EQ(p.state_of(c), ps);
        const Choice mc = p.mdp_choice(c);
        ASSERT_EQ(m.state_of(mc), s);
        EXPECT_EQ(p.action(c), m.action(mc));
        ASSERT_EQ(p.successors(c).size(), m.successors(mc).size());
        EXPECT_EQ(p.intended(c).size(), m.intended(mc).size());
        for (std::size_t k = 0; k < p.successors(c).size(); ++k)
          EXPECT_EQ(p.successors(c)[k], id.at(enter(m.successors(mc)[k], p.dfa_state(ps))));
      }
    }

    // Distances against a fixed point of D(p) = 0 on F⊗, else 1 + min over choices and intended.
    const auto d = distance_to_accepting(p);
    std::vector<std::uint64_t> fp(p.num_states(), kInfiniteDistance);
    for (std::uint32_t i = 0; i < p.num_states(); ++i)
      if (p.accepting(ProductState(i))) fp[i] = 0;
    for (bool changed = true; changed;) {
      changed = false;
      for (std::uint32_t i = 0; i < p.num_states(); ++i) {
        const ProductState ps(i);
        if (p.absorbing(ps)) continue;
        for (ProductChoice c = p.first_choice(ps); c < p.end_choice(ps); c = ProductChoice(c.value() + 1))
          for (ProductState t : p.intended(c))
            if (fp[t.index()] != kInfiniteDistance && fp[t.index()] + 1 < fp[i]) {
              fp[i] = fp[t.index()] + 1;
              changed = true;
            }
      }
    }
    for (std::uint32_t i = 0; i < p.num_states(); ++i) ASSERT_EQ(d[i], fp[i]) << "iteration " << iter << " state " << i;

    // π^ε against a brute-force argmin with lowest action index on ties.
    const Policy pi = pi_eps_policy(p, d);
    for (std::uint32_t i = 0; i < p.num_states(); ++i) {
      const ProductState ps(i);
      ProductChoice best = ProductChoice::invalid();
      std::uint64_t best_d = ~std::uint64_t{0};
      for (ProductChoice c = p.first_choice(ps); c < p.end_choice(ps); c = ProductChoice(c.value() + 1)) {
        std::uint64_t dm = kInfiniteDistance;
        for (ProductState t : p.intended(c)) dm = std::min<std::uint64_t>(dm, d[t.index()]);
        if (dm < best_d || (dm == best_d && p.action(c) < p.action(best))) {
          best = c;
          best_d = dm;
        }
      }
      EXPECT_EQ(pi.at(ps), best) << "iteration " << iter << " state " << i;
      // Consistency of eq. 7/8: a live state at finite distance is one step above its choice.
      if (!p.absorbing(ps) && d[i] != kInfiniteDistance) {
        EXPECT_EQ(d[i], best_d + 1);
      }
    }
  }
}

}  // namespace
}  // namespace twtlkit::mdp
