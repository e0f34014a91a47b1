// τ read off the relaxed DFA's run against the monitor's temporal_relaxation (a scan over t with
// the direct semantics), and the limits of the relaxed DFA outside the relaxation-stable fragment.
#include <gtest/gtest.h>

#include <random>

#include "support/random_formula.hpp"
#include "test_util.hpp"
#include "twtlkit/automata/construct.hpp"
#include "twtlkit/automata/relaxation.hpp"
#include "twtlkit/logic/monitor.hpp"

namespace twtlkit::automata {
namespace {

using test::parse_or_die;
using test::word;

TEST(Relaxation, PaperFigure2LateWord) {
  const auto f = parse_or_die("[H^1 P]^[1,2] * [H^0 D]^[0,2]");
  const auto props = logic::propositions(*f);
  // P held at 4,5: the first window completes at 5, 3 steps after its deadline 2; D at 10 is
  // 2 steps after the second window's deadline 6 + 2.
  const auto w = word(props, {{}, {}, {}, {}, {"P"}, {"P"}, {}, {}, {}, {}, {"D"}});
  const auto r = relaxation_of_run(*f, w);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->max, 3);
  EXPECT_EQ(r->per_window, (std::vector<std::optional<std::int64_t>>{3, 2}));
  // On time: P held at 1,2 completes at the deadline (0), D at 3 is 2 steps early.
  const auto on_time = relaxation_of_run(*f, word(props, {{}, {"P"}, {"P"}, {"D"}}));
  ASSERT_TRUE(on_time);
  EXPECT_EQ(on_time->max, 0);
  EXPECT_EQ(on_time->per_window, (std::vector<std::optional<std::int64_t>>{0, -2}));
  EXPECT_FALSE(relaxation_of_run(*f, word(props, {{"P"}, {"P"}, {"D"}})));
}

TEST(Relaxation, BelowZeroIsBoundedByTheNarrowestWindow) {
  // Negative relaxations tighten: the a-window completes at 0 (lateness −4), the b-window at 1,
  // one step before its deadline 2 (lateness −1), so τ* = −1 = min_relaxation here.
  const auto f = parse_or_die("[H^0 a]^[0,4] & [H^0 b]^[1,2]");
  const auto props = logic::propositions(*f);
  const auto r = relaxation_of_run(*f, word(props, {{"a"}, {"b"}}));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->max, -1);
  EXPECT_EQ(r->per_window, (std::vector<std::optional<std::int64_t>>{-4, -1}));
  const auto m = logic::temporal_relaxation(*f, props, word(props, {{"a"}, {"b"}}));
  ASSERT_TRUE(m);
  EXPECT_EQ(m->max, r->max);
}

TEST(Relaxation, MatchesTheMonitorOnRandomStableFormulas) {
  std::mt19937_64 rng(13);
  test::RandomFormulaOptions opts;
  opts.max_depth = 4;
  opts.propositions = {"a", "b", "c"};
  int checked = 0, late = 0, words = 0;
  while (checked < 600) {
    const auto f = test::random_formula(rng, opts);
    if (!is_relaxation_stable(*f) || logic::windows(*f).empty()) continue;
    ++checked;
    const auto props = logic::propositions(*f);
    const Dfa relaxed = to_relaxed_dfa(*f);
    for (int j = 0; j < 6; ++j) {
      const std::size_t len =
          std::uniform_int_distribution<std::size_t>(0, logic::time_bound(*f) + 8)(rng);
      const logic::Word w = test::random_word(rng, props.size(), len);
      const auto mine = relaxation_of_run(*f, w);
      const auto oracle = logic::temporal_relaxation(*f, props, w);
      ++words;
      ASSERT_EQ(mine.has_value(), oracle.has_value()) << logic::to_string(*f);
      ASSERT_EQ(mine.has_value(), relaxed.accepts(w)) << logic::to_string(*f);
      if (!mine) continue;
      ASSERT_EQ(mine->max, oracle->max) << logic::to_string(*f);
      ASSERT_EQ(mine->per_window, oracle->per_window) << logic::to_string(*f);
      late += mine->max > 0 ? 1 : 0;
    }
  }
  EXPECT_GT(late, 50);  // not only on-time words
  EXPECT_GE(words, 3600);
}

TEST(Relaxation, OutsideTheStableFragmentTheRelaxedDfaIsOnlyTheUnboundedReading) {
  // Nested window: at t = 0 the attempt started at 3 completes at 4 and y at 5 follows; relaxed,
  // the attempt started at 0 completes already at 2, and y is needed at 3.
  const auto f = parse_or_die("[H^0 x * [H^0 a]^[0,0]]^[0,10] * H^0 y");
  EXPECT_FALSE(is_relaxation_stable(*f));
  const auto props = logic::propositions(*f);  // a x y
  const auto w = word(props, {{"x"}, {}, {"a"}, {"x"}, {"a"}, {"y"}});
  EXPECT_TRUE(logic::satisfies(*f, props, w));
  EXPECT_FALSE(to_relaxed_dfa(*f).accepts(w));
  EXPECT_TRUE(to_dfa(*f).accepts(w));
  EXPECT_THROW((void)relaxation_of_run(*f, w), std::invalid_argument);
  // A window under a disjunction (the monitor's example).
  const auto g = parse_or_die("([H^0 a]^[0,0] | H^3 b) * H^0 c");
  EXPECT_FALSE(is_relaxation_stable(*g));
  EXPECT_TRUE(is_relaxation_stable(*parse_or_die("(H^0 a | H^3 b) * [H^0 c]^[0,3] & [a]^[1,2]")));
}

}  // namespace
}  // namespace twtlkit::automata
