// The normal and relaxed DFAs against hand-checked words (paper Fig. 2, each operator at steps
// 0, 1, 2) and, over thousands of seeded random (formula, word) pairs, against the direct
// semantics monitor of logic/monitor.hpp, which shares no code with the construction.
#include <gtest/gtest.h>

#include <random>
#include <variant>

#include "support/random_formula.hpp"
#include "test_util.hpp"
#include "twtlkit/automata/algorithms.hpp"
#include "twtlkit/automata/construct.hpp"
#include "twtlkit/automata/relaxation.hpp"
#include "twtlkit/logic/monitor.hpp"

namespace twtlkit::automata {
namespace {

using test::parse_or_die;
using test::word;

/// Accepted: the run ends in an accepting state. Rejected for good: the run falls off the
/// trimmed automaton (no continuation can be accepted). Pending: neither.
enum class Outcome { Accepted, Pending, Dead };
Outcome outcome(const Dfa& d, const logic::Word& w) {
  const DfaState q = d.run(w);
  if (!q.valid()) return Outcome::Dead;
  return d.accepting(q) ? Outcome::Accepted : Outcome::Pending;
}

struct Case {
  const char* formula;
  std::initializer_list<std::initializer_list<const char*>> steps;
  Outcome expected;
};

void check_cases(const std::vector<Case>& cases, DfaKind kind) {
  for (const Case& c : cases) {
    const auto f = parse_or_die(c.formula);
    const auto props = logic::propositions(*f);
    const Dfa d = to_dfa(*f, kind);
    const auto w = word(props, c.steps);
    EXPECT_EQ(outcome(d, w), c.expected) << c.formula << " on a word of length " << w.size();
  }
}

TEST(NormalDfa, PaperFigure2a) {
  // Pick-up P held for one step, starting at step 1 or 2, then delivery D within two steps.
  const auto f = parse_or_die("[H^1 P]^[1,2] * [H^0 D]^[0,2]");
  const Dfa d = to_dfa(*f);
  const auto props = logic::propositions(*f);
  ASSERT_EQ(props, (std::vector<std::string>{"D", "P"}));
  EXPECT_TRUE(d.accepts(word(props, {{"P"}, {"P"}, {"P"}, {"D"}})));  // the paper's word
  EXPECT_FALSE(d.accepts(word(props, {{"P"}, {"P"}, {"P"}})));
  EXPECT_TRUE(d.accepts(word(props, {{}, {"P"}, {"P"}, {"D"}})));
  // P held at 2,3 completes at 3, after the window [1,2] closed.
  EXPECT_EQ(outcome(d, word(props, {{"P"}, {}, {"P"}, {"P"}, {"D"}})), Outcome::Dead);
  EXPECT_TRUE(d.accepts(word(props, {{}, {"P"}, {"P"}, {}, {}, {"D"}})));      // D at 5 = 2+1+2
  EXPECT_EQ(outcome(d, word(props, {{}, {"P"}, {"P"}, {}, {}, {}})), Outcome::Dead);  // D too late
  EXPECT_EQ(outcome(d, word(props, {{"P"}, {}, {}, {"P"}})), Outcome::Dead);  // no start fits
  EXPECT_EQ(outcome(d, word(props, {{"P"}, {"P"}, {"D"}})), Outcome::Dead);
  EXPECT_EQ(d.kind(), DfaKind::Normal);
  EXPECT_EQ(d.formula(), "[H^1 P]^[1,2] * [H^0 D]^[0,2]");
}

TEST(RelaxedDfa, PaperFigure2b) {
  const auto f = parse_or_die("[H^1 P]^[1,2] * [H^0 D]^[0,2]");
  const Dfa r = to_relaxed_dfa(*f);
  const Dfa d = to_dfa(*f);
  const auto props = logic::propositions(*f);
  const auto late = word(props, {{}, {}, {}, {}, {"P"}, {"P"}, {}, {}, {}, {}, {"D"}});
  EXPECT_TRUE(r.accepts(late));
  EXPECT_EQ(outcome(d, late), Outcome::Dead);
  // The window start a = 1 is not relaxed: P held at 0,1 only does not count.
  EXPECT_EQ(outcome(r, word(props, {{"P"}, {"P"}, {"D"}})), Outcome::Pending);
  EXPECT_TRUE(r.accepts(word(props, {{"P"}, {"P"}, {"P"}, {"D"}})));
  EXPECT_EQ(r.kind(), DfaKind::Relaxed);
  // The relaxed DFA never rejects for good: it can always wait for a late P and D.
  EXPECT_EQ(outcome(r, word(props, {{"D"}, {"D"}, {"D"}, {"D"}})), Outcome::Pending);
}

TEST(NormalDfa, EveryStartCounts) {
  // Issue 2: PyTWTL rejects a,a,b; the attempt started at 1 completes at 2.
  check_cases({{"[H^0 a * H^0 b]^[0,3]", {{"a"}, {"a"}, {"b"}}, Outcome::Accepted},
               {"[H^0 a * H^0 b]^[0,3]", {{"a"}, {"a"}, {"a"}, {"b"}}, Outcome::Accepted},
               {"[H^0 a * H^0 b]^[0,3]", {{"a"}, {"a"}, {"a"}, {"a"}}, Outcome::Dead},
               {"[H^0 a * H^0 b]^[0,3]", {{}, {}, {"a"}, {"b"}}, Outcome::Accepted},
               {"[H^0 a * H^0 b]^[0,3]", {{}, {}, {}, {"a"}}, Outcome::Dead}},
              DfaKind::Normal);
}

TEST(NormalDfa, HoldAtSteps012) {
  check_cases({{"H^0 a", {}, Outcome::Pending},
               {"H^0 a", {{"a"}}, Outcome::Accepted},
               {"H^0 a", {{}}, Outcome::Dead},
               {"H^1 a", {{"a"}}, Outcome::Pending},
               {"H^1 a", {{"a"}, {"a"}}, Outcome::Accepted},
               {"H^1 a & H^0 b", {{"a", "b"}, {"a", "b"}}, Outcome::Accepted},
               {"H^2 a", {{"a"}, {"a"}}, Outcome::Pending},
               {"H^2 a", {{"a"}, {"a"}, {"a"}}, Outcome::Accepted},
               {"H^2 a", {{"a"}, {}, {"a"}}, Outcome::Dead},
               {"H^1 !a & H^0 b", {{"b"}, {}}, Outcome::Accepted},
               {"H^1 !a & H^0 b", {{"b"}, {"a"}}, Outcome::Dead},
               {"true & b", {{"b"}}, Outcome::Accepted},
               {"H^2 true & b", {{"b"}, {}}, Outcome::Pending},
               {"H^2 true & b", {{"b"}, {}, {}}, Outcome::Accepted},
               {"false | b", {{}}, Outcome::Dead},
               {"false | b", {{"b"}}, Outcome::Accepted}},
              DfaKind::Normal);
  const Dfa never = to_dfa(*logic::make_false());
  EXPECT_EQ(never.num_states(), 1u);
  EXPECT_FALSE(never.accepting(never.initial()));
  EXPECT_EQ(never.num_transitions(), 0u);
  const Dfa always = to_dfa(*logic::make_true());
  EXPECT_FALSE(always.accepts({}));
  EXPECT_TRUE(always.accepts({0}));
}

TEST(NormalDfa, WithinAtSteps012) {
  check_cases({{"[H^0 a]^[0,0]", {{"a"}}, Outcome::Accepted},
               {"[H^0 a]^[0,0]", {{}}, Outcome::Dead},
               {"[H^0 a]^[2,2] & b", {{"a", "b"}, {"a"}, {"a"}}, Outcome::Accepted},
               {"[H^0 a]^[2,2] & b", {{"a", "b"}, {"a"}, {}}, Outcome::Dead},
               {"[H^0 a]^[1,2]", {{"a"}}, Outcome::Pending},
               {"[H^0 a]^[1,2]", {{"a"}, {}, {"a"}}, Outcome::Accepted},
               {"[H^0 a]^[1,2]", {{"a"}, {}, {}}, Outcome::Dead},
               {"[H^1 a]^[0,2]", {{"a"}, {}, {"a"}}, Outcome::Dead},
               {"[H^1 a]^[0,2]", {{}, {"a"}, {"a"}}, Outcome::Accepted},
               // Nested windows: the inner window restarts at every outer step.
               {"[[H^0 a]^[1,1]]^[0,2]", {{}, {}, {"a"}}, Outcome::Accepted},
               // Started at 2 the inner window completes at 3, after the outer one closed.
               {"[[H^0 a]^[1,1]]^[0,2]", {{}, {}, {}, {"a"}}, Outcome::Dead},
               {"[[H^0 a]^[1,1]]^[0,2]", {{"a"}, {}, {}, {}}, Outcome::Dead}},
              DfaKind::Normal);
}

TEST(NormalDfa, ConcatAndOrAtSteps012) {
  check_cases({{"H^0 a * H^0 b", {{"a"}, {"b"}}, Outcome::Accepted},
               {"H^0 a * H^0 b", {{"a", "b"}, {"a"}}, Outcome::Dead},
               {"H^1 a * H^0 b", {{"a"}, {"a"}, {"b"}}, Outcome::Accepted},
               {"H^1 a * H^0 b", {{"a"}, {"a", "b"}, {"a"}}, Outcome::Dead},
               // φ2 starts right after φ1's EARLIEST completion, not a later one.
               {"[H^0 a]^[0,2] * H^0 b", {{"a"}, {"a"}, {"b"}}, Outcome::Dead},
               {"[H^0 a]^[0,2] * H^0 b", {{}, {"a"}, {"b"}}, Outcome::Accepted},
               {"H^1 a & H^0 b", {{"a", "b"}, {"a"}}, Outcome::Accepted},
               {"H^1 a & H^0 b", {{"a"}, {"a"}}, Outcome::Dead},
               {"H^1 a & H^0 b", {{"a", "b"}}, Outcome::Pending},
               {"H^2 a | H^0 b", {{"b"}}, Outcome::Accepted},
               {"H^2 a | H^0 b", {{"a"}, {"a"}, {"a"}}, Outcome::Accepted},
               {"H^2 a | H^0 b", {{"a"}, {"b"}}, Outcome::Dead},
               // ∨ completes at the earlier side, so the concatenation continues from there.
               {"(H^0 a | H^1 b) * H^0 c", {{"a", "b"}, {"c"}}, Outcome::Accepted},
               {"(H^0 a | H^1 b) * H^0 c", {{"a", "b"}, {"b"}, {"c"}}, Outcome::Dead}},
              DfaKind::Normal);
}

TEST(NormalDfa, RejectsGeneralNegation) {
  const auto f = logic::make_not(logic::make_and(logic::make_hold(0, "a"), logic::make_hold(0, "b")));
  EXPECT_THROW((void)to_dfa(*f), std::invalid_argument);
  EXPECT_THROW((void)to_relaxed_dfa(*f), std::invalid_argument);
}

TEST(NormalDfa, SizeLimitIsReported) {
  const auto f = parse_or_die("[H^1 a]^[0,50] * [H^1 b]^[0,50]");
  try {
    (void)to_dfa(*f, DfaOptions{.max_states = 10});
    FAIL() << "no exception";
  } catch (const SizeLimitExceeded& e) {
    EXPECT_GT(e.count(), 10u);
    EXPECT_NE(std::string(e.what()).find("max_states"), std::string::npos);
  }
  EXPECT_THROW((void)to_dfa(*f, DfaOptions{.max_monitor_states = 20}), SizeLimitExceeded);
  EXPECT_THROW((void)to_dfa(*f, DfaOptions{.max_table_entries = 100}), SizeLimitExceeded);
  EXPECT_NO_THROW((void)to_dfa(*f, DfaOptions{.max_states = 500}));
}

TEST(NormalDfa, LargeAndDeepInputs) {
  // A chain of 2000 concatenated windows: linear in size, no quadratic lookups.
  logic::FormulaRef chain = logic::make_within(logic::make_hold(0, "a"), 0, 1);
  for (int i = 1; i < 2000; ++i)
    chain = logic::make_concat(chain, logic::make_within(logic::make_hold(0, i % 2 ? "b" : "a"), 0, 1));
  const Dfa d = to_dfa(*chain);
  EXPECT_EQ(minimize(d).num_states(), 4001u);  // per window: "at its first step", "at its second"
  logic::Word w;
  for (int i = 0; i < 2000; ++i) w.push_back(i % 2 ? 2u : 1u);
  EXPECT_TRUE(d.accepts(w));
  // Nesting deeper than the construction's recursion limit is rejected, not a stack overflow.
  logic::FormulaRef deep = logic::make_hold(0, "a");
  for (int i = 0; i < 6000; ++i) deep = logic::make_and(deep, logic::make_hold(0, "a"));
  EXPECT_THROW((void)to_dfa(*deep), std::invalid_argument);
  logic::FormulaRef ok = logic::make_hold(0, "a");
  for (int i = 0; i < 4000; ++i) ok = logic::make_and(ok, logic::make_hold(0, "a"));
  EXPECT_EQ(to_dfa(*ok).num_states(), 2u);
  // 16 propositions (the dense-table limit): 2^16 letters per state.
  logic::FormulaRef wide = logic::make_hold(0, "p0");
  for (int i = 1; i < 16; ++i) {
    std::string name = "p";
    name += std::to_string(i);  // (not "p" + …: GCC 12 warns falsely, -Wrestrict)
    wide = logic::make_concat(wide, logic::make_hold(0, name));
  }
  const Dfa dw = to_dfa(*wide);
  EXPECT_EQ(dw.num_letters(), 65536u);
  EXPECT_EQ(dw.num_states(), 17u);
  wide = logic::make_and(wide, logic::make_hold(0, "p16"));
  EXPECT_THROW((void)to_dfa(*wide), std::invalid_argument);
}

/// Family (a) of issue 2: PyTWTL's DFA has 6n+1 states, and so has ours before minimization. The
/// minimal DFA has 6n−2: in each window [H^1 x]^[0,n], "x seen at relative step n−1" and "x seen
/// at step n" are equivalent (both need x on the next letter, else the window fails), one merge per
/// window that PyTWTL does not make.
TEST(NormalDfa, FamilySizes) {
  for (const int n : {2, 3, 5, 15, 40}) {
    const std::string s = std::to_string(n);
    const auto f = parse_or_die("[H^1 a]^[0," + s + "] * [H^1 b]^[0," + s + "] * [H^1 c]^[0," + s + "]");
    const Dfa d = to_dfa(*f);
    EXPECT_EQ(d.num_states(), static_cast<std::uint32_t>(6 * n + 1)) << n;
    EXPECT_EQ(minimize(d).num_states(), static_cast<std::uint32_t>(6 * n - 2)) << n;
    // Relaxed: per window "start", "one x seen", then the next window; plus acceptance.
    EXPECT_EQ(minimize(to_relaxed_dfa(*f)).num_states(), 7u) << n;
  }
}

// ---- property tests against the monitor

struct Stats {
  int formulas = 0, words = 0, prefixes = 0, accepted = 0;
};

void compare_with_monitor(std::uint64_t seed, int num_formulas, test::RandomFormulaOptions opts,
                          Stats& stats) {
  std::mt19937_64 rng(seed);
  for (int i = 0; i < num_formulas; ++i) {
    const auto f = test::random_formula(rng, opts);
    const auto props = logic::propositions(*f);
    const Dfa normal = to_dfa(*f);
    const Dfa relaxed = to_relaxed_dfa(*f);
    const Dfa normal_min = minimize(normal);
    const Dfa relaxed_min = minimize(relaxed);
    ++stats.formulas;
    const std::size_t horizon = static_cast<std::size_t>(logic::time_bound(*f));
    for (int j = 0; j < 8; ++j) {
      const std::size_t len = std::uniform_int_distribution<std::size_t>(0, horizon + 4)(rng);
      const logic::Word w = test::random_word(rng, props.size(), len);
      ++stats.words;
      DfaState qn = normal.initial(), qr = relaxed.initial(), qm = normal_min.initial(),
               qrm = relaxed_min.initial();
      for (std::size_t k = 0; k <= w.size(); ++k) {
        const std::span<const logic::Letter> prefix(w.data(), k);
        const bool want = logic::satisfies(*f, props, prefix);
        const bool want_relaxed =
            logic::earliest_completion(*f, props, prefix, 0, {.relaxation = 0, .unbounded = true})
                .has_value();
        auto acc = [](const Dfa& d, DfaState q) { return q.valid() && d.accepting(q); };
        ASSERT_EQ(acc(normal, qn), want) << logic::to_string(*f) << " prefix " << k << " seed " << seed;
        ASSERT_EQ(acc(normal_min, qm), want) << logic::to_string(*f) << " (minimized)";
        ASSERT_EQ(acc(relaxed, qr), want_relaxed) << logic::to_string(*f) << " relaxed prefix " << k;
        ASSERT_EQ(acc(relaxed_min, qrm), want_relaxed) << logic::to_string(*f) << " (relaxed, min)";
        ++stats.prefixes;
        stats.accepted += want ? 1 : 0;
        if (k == w.size()) break;
        auto step = [&](const Dfa& d, DfaState q) { return q.valid() ? d.next(q, w[k]) : q; };
        qn = step(normal, qn);
        qr = step(relaxed, qr);
        qm = step(normal_min, qm);
        qrm = step(relaxed_min, qrm);
      }
    }
  }
}

TEST(Property, DfasMatchTheMonitorOnEveryPrefix) {
  Stats stats;
  test::RandomFormulaOptions small;
  small.max_depth = 3;
  compare_with_monitor(1, 600, small, stats);
  test::RandomFormulaOptions deep;
  deep.max_depth = 5;
  deep.propositions = {"a", "b", "c"};
  compare_with_monitor(2, 400, deep, stats);
  test::RandomFormulaOptions holds;
  holds.max_depth = 4;
  holds.max_duration = 3;
  holds.max_window = 2;
  holds.allow_constants = false;
  compare_with_monitor(3, 400, holds, stats);
  EXPECT_EQ(stats.formulas, 1400);
  // Guard against vacuous runs: a fair share of prefixes must be accepted.
  EXPECT_GT(stats.accepted, stats.prefixes / 50);
  RecordProperty("prefixes", stats.prefixes);
}

/// Where satisfaction of φ(t) is upward closed in t (logic::relaxation_monotone, a wider fragment
/// than relaxation.hpp's relaxation-stable one), the relaxed DFA accepts exactly the words
/// satisfying φ(t) for some uniform t, found here by scanning t with the monitor.
TEST(Property, RelaxedDfaAcceptsExactlyTheWordsSomeRelaxationSatisfies) {
  std::mt19937_64 rng(7);
  test::RandomFormulaOptions opts;
  opts.max_depth = 4;
  int checked = 0, relaxed_only = 0;
  while (checked < 500) {
    const auto f = test::random_formula(rng, opts);
    if (!logic::relaxation_monotone(*f)) continue;
    const auto props = logic::propositions(*f);
    const Dfa relaxed = to_relaxed_dfa(*f);
    const std::int64_t t0 = logic::min_relaxation(*f);
    for (int j = 0; j < 6; ++j) {
      const std::size_t len = std::uniform_int_distribution<std::size_t>(0, logic::time_bound(*f) + 6)(rng);
      const logic::Word w = test::random_word(rng, props.size(), len);
      bool some = false;
      for (std::int64_t t = t0; t <= static_cast<std::int64_t>(len) && !some; ++t)
        some = logic::earliest_completion(*f, props, w, 0, {.relaxation = t}).has_value();
      ASSERT_EQ(relaxed.accepts(w), some) << logic::to_string(*f);
      relaxed_only += (some && !logic::satisfies(*f, props, w)) ? 1 : 0;
    }
    ++checked;
  }
  EXPECT_GT(relaxed_only, 20);  // the relaxation really matters on some words
}

}  // namespace
}  // namespace twtlkit::automata

namespace twtlkit::automata {
namespace {

// Issue 14 (1): [H^n a · H^n a]^[0,4n] has O(n) attempts per window state. Comparing every pair
// for the antichain cost n⁴, storing and hashing the sets flat n³; now the attempts of the first
// phase (no attempt dominates another there) live in shared lists and the work is linear in the
// (2n+1)² states: a budget of 10·(2n+1)² work units suffices (the flat sets needed about n/4
// times that). The language has an independently derived minimal DFA: the word is accepted iff
// it has 2n+2 consecutive a's starting at some s ≤ 2n−1. After t < 2n letters ending in a run
// of k ≤ t a's the residual is "the run continues 2n+2−k more letters, or a new run starts by
// 2n−1", all (t, k) distinct: n(2n+1) states; after 2n−1 letters (no new start left) only the
// run matters and k = 2n, 2n+1 are new: 2 states; plus the accepting sink: 2n² + n + 3. Relaxed
// ([0, ∞)): "2n+2 consecutive a's anywhere", run lengths 0 … 2n+1 plus the sink: 2n + 3.
TEST(NormalDfa, DoubledHoldInWideWindowCostsAboutItsSize) {
  for (const std::uint32_t n : {40u, 100u}) {
    const std::string text = "[H^" + std::to_string(n) + " a * H^" + std::to_string(n) +
                             " a]^[0," + std::to_string(4 * n) + "]";
    const auto f = parse_or_die(text);
    const std::size_t side = 2 * n + 1;
    const Dfa d = to_dfa(*f, DfaOptions{.max_work = 10 * side * side});
    // Trimmed size: the construction's own count, the same before and after issue 14's change.
    EXPECT_EQ(d.num_states(), side * side) << n;
    const Dfa m = minimize(d);
    EXPECT_EQ(m.num_states(), 2 * n * n + n + 3) << n;
    const Dfa r = to_relaxed_dfa(*f, DfaOptions{.max_work = 10 * side * side});
    EXPECT_EQ(r.num_states(), 2 * n + 3) << n;
    EXPECT_EQ(minimize(r).num_states(), 2 * n + 3) << n;
    const auto props = logic::propositions(*f);
    std::mt19937 rng(14 + n);
    for (int k = 0; k < 300; ++k) {
      logic::Word w(rng() % (5 * n));
      // Long runs of a with rare gaps: the words that keep many attempts alive.
      for (auto& l : w) l = rng() % (k % 2 == 0 ? 40 : 150) == 0 ? 0u : 1u;
      const bool sat = logic::satisfies(*f, props, w);
      EXPECT_EQ(d.accepts(w), sat) << n << " word " << k;
      EXPECT_EQ(m.accepts(w), sat) << n << " word " << k;
    }
  }
}

// The work limit still stops a construction with the sizes reached (n = 400 costs about 5·10⁶
// work units now, no longer 4·10⁸); the state limit stops it as soon as it is crossed, with the
// word lengths explored and an estimate of the total ((2·400+1)² = 641,601 states).
TEST(NormalDfa, RefusesAFormulaWhoseStatesAreTooLargeQuickly) {
  const auto f = parse_or_die("[H^400 a * H^400 a]^[0,1600]");
  try {
    (void)to_dfa(*f, DfaOptions{.max_work = 1'000'000});
    FAIL() << "expected SizeLimitExceeded";
  } catch (const SizeLimitExceeded& e) {
    EXPECT_EQ(e.limit(), SizeLimit::Work);
    EXPECT_NE(std::string(e.what()).find("DfaOptions::max_work"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("DFA states"), std::string::npos) << e.what();
  }
  try {
    (void)to_dfa(*f, DfaOptions{.max_states = 100'000});
    FAIL() << "expected SizeLimitExceeded";
  } catch (const SizeLimitExceeded& e) {
    EXPECT_EQ(e.limit(), SizeLimit::States);
    EXPECT_EQ(e.count(), 100'001u);
    const std::string what = e.what();
    EXPECT_NE(what.find("DfaOptions::max_states"), std::string::npos) << what;
    // Found by words of up to about √(2·10⁵) letters, of the 1601 that can reach new states.
    EXPECT_NE(what.find("words of up to 1600 letters"), std::string::npos) << what;
    const auto at = what.find("roughly ");
    ASSERT_NE(at, std::string::npos) << what;
    const double estimate = std::stod(what.substr(at + 8));
    EXPECT_GT(estimate, 641'601 / 2.0) << what;
    EXPECT_LT(estimate, 641'601 * 2.0) << what;
  }
}

}  // namespace
}  // namespace twtlkit::automata
