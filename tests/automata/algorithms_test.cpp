// trim / complete / minimize / equivalent on hand-built DFAs, and minimize against Moore's
// partition refinement (an independent, naive oracle) on random formulas' DFAs.
#include <gtest/gtest.h>

#include <map>
#include <random>

#include "support/random_formula.hpp"
#include "test_util.hpp"
#include "twtlkit/automata/algorithms.hpp"
#include "twtlkit/automata/construct.hpp"

namespace twtlkit::automata {
namespace {

const DfaState X = DfaState::invalid();

/// Over one proposition p (letters 0 = {}, 1 = {p}).
Dfa make(std::uint32_t n, std::vector<bool> acc, std::vector<DfaState> next, std::uint32_t init = 0) {
  return Dfa(DfaKind::Normal, "", {"p"}, n, DfaState(init), std::move(acc), std::move(next));
}
DfaState S(std::uint32_t q) { return DfaState(q); }

TEST(Trim, RemovesDeadAndUnreachableStates) {
  // 0 -p-> 1 (accepting, absorbing); 0 -{}-> 2 (dead loop); 3 unreachable.
  const Dfa d = make(4, {false, true, false, true}, {S(2), S(1), S(1), S(1), S(2), S(2), S(3), S(3)});
  const Dfa t = trim(d);
  EXPECT_EQ(t.num_states(), 2u);
  EXPECT_FALSE(t.next(t.initial(), 0).valid());
  EXPECT_TRUE(t.accepts({1, 0, 1}));
  EXPECT_TRUE(equivalent(t, d));
}

TEST(Trim, KeepsTheInitialStateOfAnEmptyLanguage) {
  const Dfa d = make(2, {false, false}, {S(1), S(0), S(1), S(1)});
  const Dfa t = trim(d);
  EXPECT_EQ(t.num_states(), 1u);
  EXPECT_EQ(t.num_transitions(), 0u);
  EXPECT_TRUE(equivalent(t, d));
}

TEST(Complete, AddsATrapOnlyWhenNeeded) {
  const Dfa d = make(2, {false, true}, {X, S(1), S(1), S(1)});
  const Dfa c = complete(d);
  EXPECT_EQ(c.num_states(), 3u);
  EXPECT_EQ(c.num_transitions(), 6u);
  EXPECT_FALSE(c.accepting(S(2)));
  EXPECT_EQ(c.next(S(0), 0), S(2));
  EXPECT_TRUE(equivalent(c, d));
  EXPECT_EQ(complete(c).num_states(), 3u);
}

TEST(Minimize, MergesEquivalentStates) {
  // Accepts words containing p; states 1 and 2 are both "seen p".
  const Dfa d = make(3, {false, true, true}, {S(0), S(1), S(2), S(2), S(1), S(1)});
  const Dfa m = minimize(d);
  EXPECT_EQ(m.num_states(), 2u);
  EXPECT_TRUE(equivalent(m, d));
  EXPECT_EQ(m.initial(), S(0));  // BFS numbering
}

TEST(Minimize, EmptyLanguageIsOneRejectingState) {
  const Dfa d = make(2, {false, false}, {S(1), S(0), S(1), S(1)});
  const Dfa m = minimize(d);
  EXPECT_EQ(m.num_states(), 1u);
  EXPECT_EQ(m.num_transitions(), 0u);
}

TEST(Equivalent, DistinguishesLanguages) {
  const Dfa a = make(2, {false, true}, {S(0), S(1), S(1), S(1)});  // contains p
  const Dfa b = make(2, {false, true}, {X, S(1), S(1), S(1)});     // starts with p
  EXPECT_FALSE(equivalent(a, b));
  EXPECT_TRUE(equivalent(a, a));
  const Dfa other(DfaKind::Normal, "", {"q"}, 1, S(0), {false}, {X, X});
  EXPECT_THROW((void)equivalent(a, other), std::invalid_argument);
}

/// Moore's algorithm on the completed DFA: refine by (class, classes of successors) until stable;
/// the number of classes that can reach acceptance is the size of the minimal trap-free DFA.
std::uint32_t moore_size(const Dfa& input) {
  const Dfa d = complete(trim(input));
  const std::uint32_t n = d.num_states(), k = d.num_letters();
  std::vector<std::uint32_t> cls(n);
  for (std::uint32_t q = 0; q < n; ++q) cls[q] = d.accepting(S(q)) ? 1 : 0;
  std::uint32_t count = 0;
  for (;;) {
    std::map<std::vector<std::uint32_t>, std::uint32_t> sig;
    std::vector<std::uint32_t> next(n);
    for (std::uint32_t q = 0; q < n; ++q) {
      std::vector<std::uint32_t> s{cls[q]};
      for (Letter l = 0; l < k; ++l) s.push_back(cls[d.next(S(q), l).index()]);
      next[q] = sig.emplace(s, static_cast<std::uint32_t>(sig.size())).first->second;
    }
    cls = next;
    if (sig.size() == count) break;
    count = static_cast<std::uint32_t>(sig.size());
  }
  const bool has_trap = d.num_states() > trim(input).num_states();
  // Every state of the trimmed input reaches acceptance, so only the trap's class is dead
  // (unless the language is empty, which is a single state either way).
  return std::max<std::uint32_t>(1, count - (has_trap ? 1 : 0));
}

TEST(Minimize, AgreesWithMooreAndIsIdempotent) {
  std::mt19937_64 rng(11);
  test::RandomFormulaOptions opts;
  opts.max_depth = 4;
  opts.propositions = {"a", "b", "c"};
  for (int i = 0; i < 400; ++i) {
    const auto f = test::random_formula(rng, opts);
    for (const DfaKind kind : {DfaKind::Normal, DfaKind::Relaxed}) {
      const Dfa d = to_dfa(*f, kind);
      const Dfa m = minimize(d);
      ASSERT_TRUE(equivalent(m, d)) << logic::to_string(*f);
      ASSERT_LE(m.num_states(), d.num_states());
      ASSERT_EQ(m.num_states(), moore_size(d)) << logic::to_string(*f);
      const Dfa mm = minimize(m);
      ASSERT_EQ(mm.num_states(), m.num_states());
      ASSERT_EQ(mm.table(), m.table());  // canonical BFS numbering
      ASSERT_EQ(m.kind(), kind);
      ASSERT_EQ(m.formula(), d.formula());
    }
  }
}

}  // namespace
}  // namespace twtlkit::automata
