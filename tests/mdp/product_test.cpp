// Product MDP (Def. 4.2), distance-to-F⊗ (Def. 4.4) and π^ε (Def. 4.5) on the hand-checked
// Fig. 2c MDP × hand-built DFAs.
#include <gtest/gtest.h>

#include "twtlkit/mdp/distance.hpp"
#include "twtlkit/mdp/pi_eps.hpp"
#include "twtlkit/mdp/product.hpp"

namespace twtlkit::mdp {
namespace {

using automata::Dfa;
using automata::DfaKind;
constexpr DfaState X = DfaState::invalid();

// Fig. 2c with transitions: a0 stays (deterministic); a1 moves to the other state (intended) or
// stays (slip).
LabeledMdp fig2c() {
  MdpBuilder b({"a0", "a1"}, {"D", "P"}, 0.2);
  const MdpState s0 = b.add_state({1}, "s0");
  const MdpState s1 = b.add_state({0}, "s1");
  b.add_choice(s0, Action(0), 0.0, {s0}, {s0});
  b.add_choice(s0, Action(1), 0.0, {s1, s0}, {s1});
  b.add_choice(s1, Action(0), 0.0, {s1}, {s1});
  b.add_choice(s1, Action(1), 0.0, {s0, s1}, {s0});
  return std::move(b).build();
}

// "P, then (optionally one more P), then D": propositions {D, P}; letters 0 {}, 1 {D}, 2 {P}, 3 {D,P}.
// q0 -P-> q1 -D-> q2 (accepting), q1 -P-> q3 -D-> q2; everything else rejects.
Dfa p_then_d() {
  std::vector<DfaState> t = {
      X, X, DfaState(1), DfaState(1),                    // q0
      X, DfaState(2), DfaState(3), DfaState(2),          // q1
      DfaState(2), DfaState(2), DfaState(2), DfaState(2),  // q2
      X, DfaState(2), X, DfaState(2),                    // q3
  };
  return Dfa(DfaKind::Normal, "hand", {"D", "P"}, 4, DfaState(0), {false, false, true, false}, t);
}

// "P, then D eventually": q0 -P-> q1, q1 -P-> q1, q1 -D-> q2 (accepting).
Dfa p_eventually_d() {
  std::vector<DfaState> t = {
      X, X, DfaState(1), DfaState(1),
      X, DfaState(2), DfaState(1), DfaState(2),
      DfaState(2), DfaState(2), DfaState(2), DfaState(2),
  };
  return Dfa(DfaKind::Relaxed, "hand-relaxed", {"D", "P"}, 3, DfaState(0), {false, false, true}, t);
}

TEST(Product, Fig2cTimesHandDfa) {
  const LabeledMdp m = fig2c();
  const ProductMdp p = build_product(m, p_then_d());
  // Discovery order: (s0,q1)=0, rejected=1 (s1 reads D first), (s0,q3)=2, (s1,q2)=3.
  ASSERT_EQ(p.num_states(), 4u);
  EXPECT_EQ(p.num_accepting(), 1u);
  EXPECT_FALSE(p.has_secondary());
  const ProductState p0 = p.initial_state(MdpState(0));
  EXPECT_EQ(p.mdp_state(p0), MdpState(0));
  EXPECT_EQ(p.dfa_state(p0), DfaState(1));  // δ(q0, l(s0)) = δ(q0, {P})
  const ProductState r = p.initial_state(MdpState(1));  // δ(q0, {D}) is undefined
  EXPECT_TRUE(p.rejected(r));
  EXPECT_EQ(p.rejected_state(), r);
  const ProductState p2 = p.find_state(MdpState(0), DfaState(3));
  const ProductState p3 = p.find_state(MdpState(1), DfaState(2));
  ASSERT_TRUE(p2.valid());
  ASSERT_TRUE(p3.valid());
  EXPECT_FALSE(p.find_state(MdpState(1), DfaState(1)).valid());  // unreachable
  EXPECT_TRUE(p.accepting(p3));
  EXPECT_TRUE(p.absorbing(r));
  // Absorbing states: one self-loop with no MDP choice.
  for (ProductState a : {r, p3}) {
    ASSERT_EQ(p.end_choice(a).value() - p.first_choice(a).value(), 1u);
    const ProductChoice c = p.first_choice(a);
    EXPECT_FALSE(p.mdp_choice(c).valid());
    EXPECT_FALSE(p.action(c).valid());
    ASSERT_EQ(p.successors(c).size(), 1u);
    EXPECT_EQ(p.successors(c)[0], a);
  }
  // (s0,q1): a0 -> (s0,q3); a1 -> intended (s1,q2), slip (s0,q3). The DFA reads the ENTERED state.
  ASSERT_EQ(p.end_choice(p0).value() - p.first_choice(p0).value(), 2u);
  const ProductChoice c00 = p.first_choice(p0);
  const ProductChoice c01(c00.value() + 1);
  EXPECT_EQ(p.action(c00), Action(0));
  EXPECT_EQ(p.mdp_choice(c01), m.find_choice(MdpState(0), Action(1)));
  ASSERT_EQ(p.successors(c00).size(), 1u);
  EXPECT_EQ(p.successors(c00)[0], p2);
  ASSERT_EQ(p.successors(c01).size(), 2u);
  EXPECT_EQ(p.successors(c01)[0], p3);
  EXPECT_EQ(p.successors(c01)[1], p2);
  ASSERT_EQ(p.intended(c01).size(), 1u);
  // (s0,q3): a0 -> rejected (P twice more); a1 -> (s1,q2) or rejected.
  const ProductChoice c20 = p.first_choice(p2);
  EXPECT_EQ(p.successors(c20)[0], r);
  const ProductChoice c21(c20.value() + 1);
  EXPECT_EQ(p.successors(c21)[0], p3);
  EXPECT_EQ(p.successors(c21)[1], r);
  EXPECT_EQ(p.num_transitions(), 1u + 2u + 1u + 2u + 1u + 1u);

  // Distances: accepting 0; both live states reach it by one intended a1 step; rejected ∞.
  const auto d = distance_to_accepting(p);
  EXPECT_EQ(d[p3.index()], 0u);
  EXPECT_EQ(d[p0.index()], 1u);
  EXPECT_EQ(d[p2.index()], 1u);
  EXPECT_EQ(d[r.index()], kInfiniteDistance);
  // π^ε picks a1 at both live states.
  const Policy pi = pi_eps_policy(p, d);
  EXPECT_EQ(p.action(pi.at(p0)), Action(1));
  EXPECT_EQ(p.action(pi.at(p2)), Action(1));
  EXPECT_EQ(pi.at(r), p.first_choice(r));
  EXPECT_EQ(pi.at(p3), p.first_choice(p3));
}

TEST(Product, InitialStatesOptionRestrictsTheSearch) {
  const LabeledMdp m = fig2c();
  ProductOptions opt;
  opt.initial_states = {MdpState(1)};
  const ProductMdp p = build_product(m, p_then_d(), opt);
  EXPECT_EQ(p.num_states(), 1u);  // only the rejected state
  EXPECT_TRUE(p.rejected(p.initial_state(MdpState(1))));
  EXPECT_FALSE(p.initial_state(MdpState(0)).valid());
  opt.initial_states = {MdpState(9)};
  EXPECT_THROW((void)build_product(m, p_then_d(), opt), std::invalid_argument);
}

TEST(Product, LimitsAreEnforced) {
  const LabeledMdp m = fig2c();
  ProductOptions opt;
  opt.max_states = 2;
  EXPECT_THROW((void)build_product(m, p_then_d(), opt), std::length_error);
  opt = {};
  opt.max_index_entries = 3;
  EXPECT_THROW((void)build_product(m, p_then_d(), opt), std::length_error);
}

TEST(Product, UnknownPropositionIsAnError) {
  const LabeledMdp m = fig2c();
  const Dfa d(DfaKind::Normal, "", {"Z"}, 1, DfaState(0), {true}, {DfaState(0), DfaState(0)});
  EXPECT_THROW((void)build_product(m, d), std::invalid_argument);
}

TEST(Product, InitialStateMayAlreadyAccept) {
  const LabeledMdp m = fig2c();
  // Accepts as soon as P is read.
  const Dfa d(DfaKind::Normal, "", {"P"}, 2, DfaState(0), {false, true},
              {DfaState(0), DfaState(1), DfaState(1), DfaState(1)});
  const ProductMdp p = build_product(m, d);
  EXPECT_TRUE(p.accepting(p.initial_state(MdpState(0))));
  const ProductState i1 = p.initial_state(MdpState(1));
  EXPECT_FALSE(p.accepting(i1));
  EXPECT_FALSE(p.rejected_state().valid());
  const auto dist = distance_to_accepting(p);
  EXPECT_EQ(dist[p.initial_state(MdpState(0)).index()], 0u);
  EXPECT_EQ(dist[i1.index()], 1u);
  EXPECT_EQ(p.action(pi_eps_policy(p).at(i1)), Action(1));
}

TEST(Product, PairProductAndPolicyTransfer) {
  const LabeledMdp m = fig2c();
  const Dfa normal = p_then_d();
  const Dfa relaxed = p_eventually_d();
  const ProductMdp pr = build_product(m, relaxed);
  const ProductMdp pair = build_product(m, normal, relaxed);
  EXPECT_TRUE(pair.has_secondary());
  EXPECT_EQ(pair.primary_kind(), DfaKind::Normal);
  // The pair's acceptance is the normal DFA's: same reachable (s, q1) structure as M × A1.
  const ProductMdp pn = build_product(m, normal);
  EXPECT_EQ(pair.num_accepting(), pn.num_accepting());
  const ProductState i0 = pair.initial_state(MdpState(0));
  EXPECT_EQ(pair.dfa_state(i0), DfaState(1));
  EXPECT_EQ(pair.secondary_dfa_state(i0), DfaState(1));
  // (s0, q3, r1): the normal DFA counted two P's, the relaxed one stays in q1.
  const ProductState s03 = pair.find_state(MdpState(0), DfaState(3), DfaState(1));
  ASSERT_TRUE(s03.valid());
  // π^ε on the relaxed product, transferred to the pair, takes a1 where the relaxed policy does.
  const Policy pi_r = pi_eps_policy(pr);
  const Policy pi = policy_from_secondary(pair, pr, pi_r);
  ASSERT_EQ(pi.choice.size(), pair.num_states());
  for (std::uint32_t i = 0; i < pair.num_states(); ++i) {
    const ProductState q(i);
    if (pair.absorbing(q)) {
      EXPECT_EQ(pi.at(q), pair.first_choice(q));
      continue;
    }
    const ProductState ps = pr.find_state(pair.mdp_state(q), pair.secondary_dfa_state(q));
    ASSERT_TRUE(ps.valid());
    EXPECT_EQ(pair.action(pi.at(q)), pr.action(pi_r.at(ps)));
  }
  EXPECT_THROW((void)policy_from_secondary(pn, pr, pi_r), std::invalid_argument);
  EXPECT_THROW((void)policy_from_secondary(pair, pr, Policy{}), std::invalid_argument);
}

// A line s0 - s1 - s2 with G at s2 and "G eventually": distances 2, 1, 0 (the horizon-0/1/2 cases);
// π^ε moves right; an unreachable-goal variant gives ∞ everywhere and the lowest action.
TEST(Product, LineDistancesZeroOneTwo) {
  MdpBuilder b({"left", "right"}, {"G"}, 0.1);
  const MdpState s0 = b.add_state({}), s1 = b.add_state({}), s2 = b.add_state({0});
  b.add_choice(s0, Action(0), 0.0, {s0}, {s0});
  b.add_choice(s0, Action(1), 0.0, {s1, s0}, {s1});
  b.add_choice(s1, Action(0), 0.0, {s0, s1}, {s0});
  b.add_choice(s1, Action(1), 0.0, {s2, s1}, {s2});
  b.add_choice(s2, Action(0), 0.0, {s1}, {s1});
  const LabeledMdp m = std::move(b).build();
  // q0 -G-> q1 (accepting), q0 -¬G-> q0.
  const Dfa eventually(DfaKind::Normal, "", {"G"}, 2, DfaState(0), {false, true},
                       {DfaState(0), DfaState(1), DfaState(1), DfaState(1)});
  const ProductMdp p = build_product(m, eventually);
  const auto d = distance_to_accepting(p);
  EXPECT_EQ(d[p.initial_state(s0).index()], 2u);
  EXPECT_EQ(d[p.initial_state(s1).index()], 1u);
  EXPECT_EQ(d[p.initial_state(s2).index()], 0u);
  const Policy pi = pi_eps_policy(p, d);
  EXPECT_EQ(p.action(pi.at(p.initial_state(s0))), Action(1));
  EXPECT_EQ(p.action(pi.at(p.initial_state(s1))), Action(1));
  // The slip successor of "right" at s0 is s0 itself: only intended edges count, so a state whose
  // only route is through a non-intended successor is at ∞.
  MdpBuilder b2({"a", "b"}, {"G"}, 0.1);
  const MdpState t0 = b2.add_state({}), t1 = b2.add_state({0});
  b2.add_choice(t0, Action(0), 0.0, {t0, t1}, {t0});  // G only by slipping
  b2.add_choice(t0, Action(1), 0.0, {t0}, {t0});
  b2.add_choice(t1, Action(0), 0.0, {t1}, {t1});
  const LabeledMdp m2 = std::move(b2).build();
  const ProductMdp p2 = build_product(m2, eventually, ProductOptions{{t0}});
  const auto d2 = distance_to_accepting(p2);
  const ProductState i0 = p2.initial_state(t0);
  EXPECT_EQ(d2[i0.index()], kInfiniteDistance);
  EXPECT_EQ(p2.action(pi_eps_policy(p2, d2).at(i0)), Action(0));  // all ∞: lowest action
  EXPECT_EQ(p2.num_accepting(), 1u);  // the slip target is still in the product
}

TEST(Product, DotExport) {
  const LabeledMdp m = fig2c();
  const ProductMdp p = build_product(m, p_then_d());
  const std::string dot = to_dot(p, m);
  EXPECT_NE(dot.find("digraph product"), std::string::npos);
  EXPECT_NE(dot.find("s1,q2\", shape=doublecircle"), std::string::npos);
  EXPECT_NE(dot.find("rejected\", shape=box"), std::string::npos);
  EXPECT_NE(dot.find("label=\"a1\", style=dashed"), std::string::npos);
  DotOptions small;
  small.max_states = 3;
  EXPECT_THROW((void)to_dot(p, m, small), std::length_error);
}

}  // namespace
}  // namespace twtlkit::mdp
