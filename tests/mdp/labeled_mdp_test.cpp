// LabeledMdp builder/CSR and TrueDynamics validation on tiny hand-built models.
#include <gtest/gtest.h>

#include <stdexcept>

#include "twtlkit/mdp/labeled_mdp.hpp"

namespace twtlkit::mdp {
namespace {

// Paper Fig. 2c: S = {s0, s1}, A = {a0, a1}, AP = {P, D}, l(s0) = {P}, l(s1) = {D}.
LabeledMdp fig2c(double eps_i = 0.2) {
  MdpBuilder b({"a0", "a1"}, {"D", "P"}, eps_i);
  const MdpState s0 = b.add_state({1}, "s0");
  const MdpState s1 = b.add_state({0}, "s1");
  // Added out of order on purpose: build() sorts by (state, action).
  b.add_choice(s1, Action(1), 0.0, {s1, s0}, {s0});
  b.add_choice(s0, Action(1), 2.0, {s0, s1}, {s1});
  b.add_choice(s0, Action(0), 1.0, {s0}, {s0});
  b.add_choice(s1, Action(0), 0.0, {s1}, {s1});
  return std::move(b).build();
}

TEST(LabeledMdp, CsrLayoutOfFig2c) {
  const LabeledMdp m = fig2c();
  EXPECT_EQ(m.num_states(), 2u);
  EXPECT_EQ(m.num_choices(), 4u);
  EXPECT_EQ(m.num_transitions(), 6u);
  const MdpState s0(0), s1(1);
  EXPECT_EQ(m.num_choices(s0), 2u);
  const Choice c01 = m.find_choice(s0, Action(1));
  ASSERT_TRUE(c01.valid());
  EXPECT_EQ(m.state_of(c01), s0);
  EXPECT_EQ(m.action(c01), Action(1));
  EXPECT_DOUBLE_EQ(m.reward(c01), 2.0);
  // Intended successors come first.
  ASSERT_EQ(m.successors(c01).size(), 2u);
  EXPECT_EQ(m.successors(c01)[0], s1);
  EXPECT_EQ(m.successors(c01)[1], s0);
  ASSERT_EQ(m.intended(c01).size(), 1u);
  EXPECT_EQ(m.intended(c01)[0], s1);
  const Choice c11 = m.find_choice(s1, Action(1));
  EXPECT_EQ(m.successors(c11)[0], s0);
  EXPECT_EQ(m.first_choice(s1), Choice(2));
  EXPECT_EQ(m.end_choice(s1), Choice(4));
  ASSERT_EQ(m.label(s0).size(), 1u);
  EXPECT_EQ(m.propositions()[m.label(s0)[0]], "P");
  EXPECT_EQ(m.state_name(s1), "s1");
}

TEST(LabeledMdp, FindChoiceOfDisabledAction) {
  MdpBuilder b({"a0", "a1", "a2"}, {}, 0.1);
  const MdpState s = b.add_state({});
  b.add_choice(s, Action(2), 0.0, {s}, {s});
  const LabeledMdp m = std::move(b).build();
  EXPECT_FALSE(m.find_choice(s, Action(0)).valid());
  EXPECT_FALSE(m.find_choice(s, Action(1)).valid());
  EXPECT_TRUE(m.find_choice(s, Action(2)).valid());
}

TEST(LabeledMdp, LettersInAnyPropositionOrder) {
  const LabeledMdp m = fig2c();
  // DFA order {P, D}: bit 0 = P, bit 1 = D.
  const auto l = letters_for(m, {"P", "D"});
  EXPECT_EQ(l[0], 1u);
  EXPECT_EQ(l[1], 2u);
  // A DFA over a subset of the MDP's propositions.
  const auto only_d = letters_for(m, {"D"});
  EXPECT_EQ(only_d[0], 0u);
  EXPECT_EQ(only_d[1], 1u);
  EXPECT_THROW((void)letters_for(m, {"X"}), std::invalid_argument);
}

TEST(LabeledMdp, BuilderRejectsInvalidModels) {
  const auto expect_throw = [](auto&& f, const std::string& fragment) {
    try {
      f();
      ADD_FAILURE() << "expected an exception mentioning " << fragment;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  expect_throw([] { MdpBuilder b({"a"}, {}, 1.0); }, "epsilon");
  expect_throw([] { MdpBuilder b({"a"}, {}, -0.1); }, "epsilon");
  expect_throw([] { MdpBuilder b({"a"}, {"P"}, 0.1); (void)b.add_state({3}); }, "unknown proposition");
  expect_throw([] {
    MdpBuilder b({"a"}, {}, 0.1);
    const MdpState s = b.add_state({}, "x");
    b.add_choice(s, Action(0), 0.0, {}, {s});
  }, "empty support");
  expect_throw([] {
    MdpBuilder b({"a"}, {}, 0.1);
    const MdpState s = b.add_state({});
    b.add_choice(s, Action(0), 0.0, {s}, {});
  }, "no intended");
  expect_throw([] {
    MdpBuilder b({"a"}, {}, 0.1);
    const MdpState s = b.add_state({});
    const MdpState t = b.add_state({});
    b.add_choice(s, Action(0), 0.0, {s}, {t});
  }, "not in the support");
  expect_throw([] {
    MdpBuilder b({"a"}, {}, 0.1);
    const MdpState s = b.add_state({});
    b.add_choice(s, Action(0), 0.0, {s, s}, {s});
  }, "duplicate successor");
  expect_throw([] {
    MdpBuilder b({"a"}, {}, 0.1);
    const MdpState s = b.add_state({});
    b.add_choice(s, Action(0), 0.0, {MdpState(7)}, {MdpState(7)});
  }, "unknown successor");
  expect_throw([] {
    MdpBuilder b({"a"}, {}, 0.1);
    const MdpState s = b.add_state({});
    b.add_choice(s, Action(3), 0.0, {s}, {s});
  }, "unknown action");
  expect_throw([] {
    MdpBuilder b({"a"}, {}, 0.1);
    const MdpState s = b.add_state({});
    b.add_choice(s, Action(0), 0.0, {s}, {s});
    b.add_choice(s, Action(0), 0.0, {s}, {s});
    (void)std::move(b).build();
  }, "enabled twice");
  expect_throw([] {
    MdpBuilder b({"a"}, {}, 0.1);
    const MdpState s = b.add_state({}, "lonely");
    (void)b.add_state({}, "dead");
    b.add_choice(s, Action(0), 0.0, {s}, {s});
    (void)std::move(b).build();
  }, "state 1 dead has no enabled action");
}

TEST(TrueDynamics, ValidatesAgainstAssumption1) {
  const LabeledMdp m = fig2c(0.2);
  // Transition order: (s0,a0): s0 | (s0,a1): s1, s0 | (s1,a0): s1 | (s1,a1): s0, s1.
  EXPECT_NO_THROW(TrueDynamics(m, {1.0, 0.9, 0.1, 1.0, 0.8, 0.2}));
  // Intended successor below 1 − ε_i = 0.8.
  EXPECT_THROW(TrueDynamics(m, {1.0, 0.7, 0.3, 1.0, 0.8, 0.2}), std::invalid_argument);
  // Row does not sum to 1.
  EXPECT_THROW(TrueDynamics(m, {1.0, 0.9, 0.2, 1.0, 0.8, 0.2}), std::invalid_argument);
  // A support state with probability 0.
  EXPECT_THROW(TrueDynamics(m, {1.0, 1.0, 0.0, 1.0, 0.8, 0.2}), std::invalid_argument);
  // Wrong size.
  EXPECT_THROW(TrueDynamics(m, {1.0}), std::invalid_argument);
}

TEST(TrueDynamics, SamplesByInverseCdf) {
  const LabeledMdp m = fig2c(0.2);
  const TrueDynamics t(m, {1.0, 0.9, 0.1, 1.0, 0.8, 0.2});
  const Choice c = m.find_choice(MdpState(0), Action(1));
  EXPECT_EQ(t.sample(m, c, 0.0), 0u);
  EXPECT_EQ(t.sample(m, c, 0.899), 0u);
  EXPECT_EQ(t.sample(m, c, 0.9), 1u);
  EXPECT_EQ(t.sample(m, c, 0.999999), 1u);
  ASSERT_EQ(t.probabilities(m, c).size(), 2u);
  EXPECT_DOUBLE_EQ(t.probabilities(m, c)[1], 0.1);
}

}  // namespace
}  // namespace twtlkit::mdp
