// IntervalModel builder validation and the JSON model reader's diagnostics.
#include <gtest/gtest.h>

#include <string>

#include "twtlkit/verify/interval_model.hpp"
#include "twtlkit/verify/model_json.hpp"

using namespace twtlkit::verify;

namespace {

ExactNumber q(const char* text) { return *parse_exact(text); }

std::string first_error(const std::string& json) {
  const auto r = read_model_json(json, "m.json");
  if (r.diagnostics.empty()) return "";
  const auto& d = r.diagnostics.front();
  return d.message + " @" + std::to_string(d.where.line) + ":" + std::to_string(d.where.column);
}

}  // namespace

TEST(IntervalModelBuilder, BuildsRowGroupedCsr) {
  IntervalModelBuilder b(ModelType::Imdp);
  const auto s0 = b.add_state("s0");
  const auto s1 = b.add_state("s1");
  b.add_transition(s0, "b", s1, q("1"), q("1"));
  b.add_transition(s0, "a", s1, q("0"), q("1/2"));
  b.add_transition(s0, "a", s0, q("1/2"), q("1"));
  auto r = b.build();
  ASSERT_TRUE(r.model) << r.problems.front().message;
  const IntervalModel& m = *r.model;
  EXPECT_EQ(m.num_states(), 2u);
  EXPECT_EQ(m.num_choices(), 2u);
  EXPECT_EQ(m.num_transitions(), 3u);
  EXPECT_EQ(m.choice_begin(s0), 0u);
  EXPECT_EQ(m.choice_end(s0), 2u);
  EXPECT_EQ(m.choice_end(s1), 2u);  // s1 has no choice: a deadlock
  // Choices in action-interning order ("b" first), successors sorted by target.
  EXPECT_EQ(m.action_name(0), "b");
  EXPECT_EQ(m.action_name(1), "a");
  EXPECT_EQ(m.target(m.row_begin(1)), s0);
  EXPECT_EQ(m.lower(m.row_begin(1)).text, "1/2");
  EXPECT_EQ(m.upper(m.row_begin(1) + 1).text, "1/2");
  EXPECT_EQ(m.find_state("s1"), s1);
  EXPECT_FALSE(m.find_state("zz"));
}

TEST(IntervalModelBuilder, NamesTheWrongRow) {
  IntervalModelBuilder b(ModelType::Imdp);
  const auto s0 = b.add_state("s0");
  const auto s1 = b.add_state("s1");
  b.add_transition(s0, "go", s1, q("0.6"), q("0.7"));
  b.add_transition(s0, "go", s0, q("0.5"), q("0.6"));  // Σ lo = 1.1
  b.add_transition(s1, "stay", s1, q("0.2"), q("0.9"));  // Σ hi = 0.9
  auto r = b.build();
  ASSERT_FALSE(r.model);
  ASSERT_EQ(r.problems.size(), 2u);
  EXPECT_EQ(r.problems[0].state, s0);
  EXPECT_EQ(r.problems[0].action, "go");
  EXPECT_EQ(r.problems[0].message, "sum of lower bounds 11/10 exceeds 1");
  EXPECT_EQ(r.problems[1].state, s1);
  EXPECT_EQ(r.problems[1].message, "sum of upper bounds 9/10 is below 1");
}

TEST(IntervalModelBuilder, ExactBoundaryRowsAreAccepted) {
  // 1/10 + 2/10 + 7/10 = 1 exactly, although 0.1 + 0.2 + 0.7 ≠ 1 in doubles: never renormalize,
  // never reject on rounding.
  IntervalModelBuilder b(ModelType::Idtmc);
  const auto s0 = b.add_state("s0");
  const auto s1 = b.add_state("s1");
  const auto s2 = b.add_state("s2");
  b.add_transition(s0, "", s0, q("0.1"), q("0.1"));
  b.add_transition(s0, "", s1, q("0.2"), q("0.2"));
  b.add_transition(s0, "", s2, q("0.7"), q("0.7"));
  b.add_transition(s1, "", s1, q("0"), q("1"));  // lower bound 0 is ordinary
  EXPECT_TRUE(b.build().model);
}

TEST(IntervalModelBuilder, RejectsBadEndpoints) {
  IntervalModelBuilder b(ModelType::Idtmc);
  const auto s0 = b.add_state("s0");
  const auto s1 = b.add_state("s1");
  b.add_transition(s0, "", s1, q("0.6"), q("0.5"));
  b.add_transition(s0, "", s0, q("0"), q("1"));
  b.add_transition(s1, "", s1, q("-1/10"), q("1"));
  b.add_transition(s1, "", s0, q("0"), q("3/2"));
  auto r = b.build();
  ASSERT_FALSE(r.model);
  ASSERT_GE(r.problems.size(), 3u);
  EXPECT_EQ(r.problems[0].message, "lower bound 3/5 exceeds upper bound 1/2 for successor 's1'");
  EXPECT_EQ(r.problems[1].message, "probability 3/2 of successor 's0' is outside [0, 1]");
  EXPECT_EQ(r.problems[2].message, "probability -1/10 of successor 's1' is outside [0, 1]");
}

TEST(IntervalModelBuilder, RejectsDuplicates) {
  IntervalModelBuilder b(ModelType::Idtmc);
  const auto s0 = b.add_state("s0");
  b.add_state("s0");
  b.add_transition(s0, "", s0, q("0.5"), q("1"));
  b.add_transition(s0, "", s0, q("0.5"), q("1"));
  auto r = b.build();
  ASSERT_FALSE(r.model);
  EXPECT_EQ(r.problems[0].message, "duplicate state name 's0'");
  EXPECT_EQ(r.problems[1].message, "successor 's0' is listed twice in this row");
}

TEST(ModelJson, ReadsExactly) {
  const std::string text = R"({
  "model_type": "idtmc",
  "states": ["a", "b"],
  "initial": "a",
  "goal": ["b"],
  "transitions": [
    {"from": "a", "to": "b", "lower": 0.1, "upper": "0.3"},
    {"from": "a", "to": "a", "lower": "7/10", "upper": 0.9}
  ]
})";
  const auto r = read_model_json(text, "m.json");
  ASSERT_TRUE(r.file) << (r.diagnostics.empty() ? "" : r.diagnostics[0].message);
  const auto& m = r.file->model;
  EXPECT_EQ(m.state_name(r.file->initial), "a");
  EXPECT_TRUE(r.file->goal[1]);
  EXPECT_FALSE(r.file->goal[0]);
  // Successors sorted by target: a then b.
  EXPECT_EQ(m.lower(0).text, "7/10");
  EXPECT_EQ(m.upper(0).text, "9/10");
  EXPECT_EQ(m.lower(1).text, "1/10");
  EXPECT_EQ(m.upper(1).text, "3/10");
  // Round trip through the writer.
  const std::string again = write_model_json(m, r.file->initial, r.file->goal);
  const auto r2 = read_model_json(again, "again.json");
  ASSERT_TRUE(r2.file);
  EXPECT_EQ(r2.file->model.num_transitions(), 2u);
  EXPECT_EQ(r2.file->model.lower(1).text, "1/10");
}

TEST(ModelJson, BadFilesHaveLocatedMessages) {
  EXPECT_EQ(first_error("{\"model_type\": \"idtmc\",\n \"states\": [\"a\"],,}"),
            "malformed JSON: syntax error while parsing object key - unexpected ','; expected string literal @2:18");
  EXPECT_EQ(first_error(R"({"model_type": "dtmc", "states": ["a"], "initial": "a", "goal": [], "transitions": []})"),
            "unknown model_type @1:16");
  EXPECT_EQ(first_error(R"({"model_type": "idtmc", "states": ["a"], "goal": [], "transitions": []})"),
            "missing field 'initial' @1:1");
  EXPECT_EQ(first_error("{\"model_type\": \"idtmc\", \"states\": [\"a\"], \"initial\": \"a\", \"goal\": [],\n"
                        " \"transitions\": [\n  {\"from\": \"a\", \"to\": \"zz\", \"lower\": 1, \"upper\": 1}]}"),
            "unknown state 'zz' @3:23");
  EXPECT_EQ(first_error("{\"model_type\": \"idtmc\", \"states\": [\"a\"], \"initial\": \"a\", \"goal\": [],\n"
                        " \"transitions\": [\n  {\"from\": \"a\", \"to\": \"a\", \"lower\": \"1/0\", \"upper\": 1}]}"),
            "bad probability '1/0': zero denominator @3:37");
  EXPECT_EQ(first_error("{\"model_type\": \"imdp\", \"states\": [\"a\",\"b\"], \"initial\": \"a\", \"goal\": [],\n"
                        " \"transitions\": [\n  {\"from\": \"a\", \"action\": \"x\", \"to\": \"a\", \"lower\": 0.5, \"upper\": 0.6},\n"
                        "  {\"from\": \"a\", \"action\": \"x\", \"to\": \"b\", \"lower\": 0.6, \"upper\": 0.7}]}"),
            "state 'a', action 'x': sum of lower bounds 11/10 exceeds 1 @3:3");
  EXPECT_EQ(first_error(R"({"model_type": "idtmc", "states": ["a"], "initial": "a", "goal": [], "transitions": [{"from": "a", "to": "a", "lower": 1, "upper": 1, "action": "x"}]})"),
            "an idtmc transition has no 'action' (use model_type \"imdp\") @1:145");
  EXPECT_EQ(first_error(R"({"model_type": "idtmc", "states": ["a", "a"], "initial": "a", "goal": [], "transitions": []})"),
            "duplicate state 'a' @1:41");
}
