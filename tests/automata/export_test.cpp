// JSON (exact schema of issue 2, round trip, strict reader) and DOT exports.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <random>

#include "support/random_formula.hpp"
#include "test_util.hpp"
#include "twtlkit/automata/algorithms.hpp"
#include "twtlkit/automata/construct.hpp"
#include "twtlkit/automata/export.hpp"

namespace twtlkit::automata {
namespace {

TEST(Json, ExactSchemaForATinyDfa) {
  const auto f = test::parse_or_die("H^0 a * H^0 b");
  const Dfa d = to_dfa(*f);
  const auto j = nlohmann::json::parse(to_json(d));
  // props a (bit 0), b (bit 1): 0 -{a},{a,b}-> 1 -{b},{a,b}-> 2 (accepting, all letters)
  const auto expected = nlohmann::json::parse(R"({
    "formula": "H^0 a * H^0 b", "kind": "normal", "propositions": ["a", "b"],
    "num_states": 3, "initial": 0, "accepting": [2],
    "transitions": [{"from": 0, "to": 1, "letters": [1, 3]},
                    {"from": 1, "to": 2, "letters": [2, 3]},
                    {"from": 2, "to": 2, "letters": [0, 1, 2, 3]}]})");
  EXPECT_EQ(j, expected);
  // Key order as in the issue.
  std::vector<std::string> keys;
  const auto ordered = nlohmann::ordered_json::parse(to_json(d));
  for (const auto& [k, v] : ordered.items()) keys.push_back(k);
  EXPECT_EQ(keys, (std::vector<std::string>{"formula", "kind", "propositions", "num_states",
                                            "initial", "accepting", "transitions"}));
  EXPECT_EQ(nlohmann::json::parse(to_json(to_relaxed_dfa(*f)))["kind"], "relaxed");
}

TEST(Json, RoundTripIsDeterministicAndExact) {
  std::mt19937_64 rng(5);
  test::RandomFormulaOptions opts;
  opts.propositions = {"a", "b", "c"};
  for (int i = 0; i < 200; ++i) {
    const auto f = test::random_formula(rng, opts);
    const Dfa d = i % 2 ? to_dfa(*f) : to_relaxed_dfa(*f);
    const std::string text = to_json(d);
    const Dfa back = from_json(text);
    ASSERT_EQ(back.table(), d.table());
    ASSERT_EQ(back.accepting_states(), d.accepting_states());
    ASSERT_EQ(back.kind(), d.kind());
    ASSERT_EQ(back.formula(), d.formula());
    ASSERT_EQ(to_json(back), text);
    // Every (state, letter) appears at most once (the reader rejects duplicates) and the groups
    // are sorted by (from, to).
    const auto j = nlohmann::json::parse(text);
    std::pair<int, int> last{-1, -1};
    for (const auto& t : j["transitions"]) {
      const std::pair<int, int> cur{t["from"].get<int>(), t["to"].get<int>()};
      ASSERT_LT(last, cur);
      last = cur;
    }
  }
}

TEST(Json, ReaderRejectsMalformedInput) {
  const std::string ok = to_json(to_dfa(*test::parse_or_die("H^0 a")));
  EXPECT_NO_THROW((void)from_json(ok));
  auto j = nlohmann::json::parse(ok);
  auto bad = [&](auto edit) {
    auto copy = j;
    edit(copy);
    return copy.dump();
  };
  EXPECT_THROW((void)from_json("{"), std::invalid_argument);
  EXPECT_THROW((void)from_json(bad([](auto& x) { x["extra"] = 1; })), std::invalid_argument);
  EXPECT_THROW((void)from_json(bad([](auto& x) { x.erase("initial"); })), std::invalid_argument);
  EXPECT_THROW((void)from_json(bad([](auto& x) { x["initial"] = 9; })), std::invalid_argument);
  EXPECT_THROW((void)from_json(bad([](auto& x) { x["kind"] = "weird"; })), std::invalid_argument);
  EXPECT_THROW((void)from_json(bad([](auto& x) {
                 x["transitions"].push_back({{"from", 0}, {"to", 0}, {"letters", {1}}});
               })),
               std::invalid_argument);  // state 0 would have two transitions on letter 1
  EXPECT_THROW((void)from_json(bad([](auto& x) {
                 x["transitions"].push_back({{"from", 0}, {"to", 0}, {"letters", {2}}});
               })),
               std::invalid_argument);  // letter out of range
}

TEST(Dot, SmokeTest) {
  const auto f = test::parse_or_die("[H^1 P]^[1,2] * [H^0 D]^[0,2]");
  const Dfa d = minimize(to_dfa(*f));
  const std::string dot = to_dot(d);
  EXPECT_EQ(dot.rfind("digraph", 0), 0u) << dot;
  EXPECT_NE(dot.find("doublecircle"), std::string::npos);
  EXPECT_NE(dot.find("{P}"), std::string::npos);
  EXPECT_NE(dot.find("{D,P}"), std::string::npos);
  EXPECT_NE(dot.find("label=\"*\""), std::string::npos);  // the absorbing accepting state
  EXPECT_EQ(letter_to_string(d, 0), "{}");
  // One edge line per (from, to) group.
  std::size_t edges = 0;
  for (std::size_t p = dot.find("->"); p != std::string::npos; p = dot.find("->", p + 1)) ++edges;
  std::size_t groups = 0;
  const auto j = nlohmann::json::parse(to_json(d));
  for (const auto& t : j["transitions"]) groups += t.is_object() ? 1 : 0;
  EXPECT_EQ(edges, groups);
}

}  // namespace
}  // namespace twtlkit::automata
