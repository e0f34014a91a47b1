// IntervalModel builder validation and the JSON model reader's diagnostics.
#include <gtest/gtest.h>

#include <string>

#include "model_json_fast.hpp"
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

// The single-pass reader (issue 13 §4) must give exactly the general reader's model: same state
// order, choice order (action ids by first appearance), successors and endpoints. A "comment"
// with an escape sends a file to the general reader, so each file is read both ways. Names of
// every length from 1 to 19 bytes cross the 8-byte blocks of the string scanner; bytes next to
// the special ones ('!' 0x21, '[' 0x5B, ']' 0x5D, '~' 0x7E, DEL 0x7F) must pass through it, and a
// name with 'é' (non-ASCII) or a tab (a control byte) must fall back to the general reader.
TEST(ModelJson, SinglePassAndGeneralReaderGiveTheSameModel) {
  auto read_both = [](const std::string& body) {
    const std::string fast = "{" + body + "}";
    const std::string general = "{\"comment\": \"\\u0041\", " + body + "}";
    ModelReadResult a;
    a.file = detail::read_model_json_fast(fast);  // the single-pass reader alone
    auto b = read_model_json(general, "general.json");
    return std::pair{std::move(a), std::move(b)};
  };
  auto same_model = [](const ModelReadResult& a, const ModelReadResult& b) {
    ASSERT_TRUE(a.file) << (a.diagnostics.empty() ? "" : a.diagnostics[0].message);
    ASSERT_TRUE(b.file) << (b.diagnostics.empty() ? "" : b.diagnostics[0].message);
    const IntervalModel& x = a.file->model;
    const IntervalModel& y = b.file->model;
    ASSERT_EQ(x.state_names(), y.state_names());
    EXPECT_EQ(a.file->initial, b.file->initial);
    EXPECT_EQ(a.file->goal, b.file->goal);
    ASSERT_EQ(x.num_choices(), y.num_choices());
    ASSERT_EQ(x.num_transitions(), y.num_transitions());
    for (std::uint32_t s = 0; s < x.num_states(); ++s)
      EXPECT_EQ(x.choice_begin(ModelState(s)), y.choice_begin(ModelState(s)));
    for (std::uint32_t c = 0; c < x.num_choices(); ++c) {
      EXPECT_EQ(x.action_name(c), y.action_name(c));
      EXPECT_EQ(x.row_begin(c), y.row_begin(c));
    }
    for (std::size_t t = 0; t < x.num_transitions(); ++t) {
      EXPECT_EQ(x.target(t), y.target(t));
      EXPECT_EQ(x.lower(t).text, y.lower(t).text);
      EXPECT_EQ(x.upper(t).text, y.upper(t).text);
      EXPECT_EQ(x.lower_down()[t], y.lower_down()[t]);
      EXPECT_EQ(x.upper_up()[t], y.upper_up()[t]);
    }
  };
  // States s_1 … s_19 with names of 1 … 19 bytes; each moves to its two neighbours under the
  // actions "b", "a" and "stay", listed in an order that is not the action ids' order.
  const std::string fill = "!x[~]\x7f!y[~]\x7f!z[~]\x7f!";
  std::vector<std::string> names;
  for (std::size_t len = 1; len <= 19; ++len) names.push_back(fill.substr(0, len - 1) + std::to_string(len % 10));
  auto quoted = [](const std::string& s) { return "\"" + s + "\""; };
  auto body = [&](const std::vector<std::string>& states, bool interleave) {
    std::string b = "\"model_type\": \"imdp\", \"states\": [";
    for (std::size_t i = 0; i < states.size(); ++i) b += (i ? ", " : "") + quoted(states[i]);
    b += "], \"initial\": " + quoted(states[0]) + ", \"goal\": [" + quoted(states.back()) + "], \"transitions\": [";
    std::vector<std::string> rows;
    for (std::size_t i = 0; i < states.size(); ++i) {
      const std::string& next = states[(i + 1) % states.size()];
      const std::string& prev = states[(i + states.size() - 1) % states.size()];
      const char* first = i % 2 ? "a" : "b";
      const char* second = i % 2 ? "b" : "a";
      rows.push_back("{\"from\": " + quoted(states[i]) + ", \"action\": \"" + first + "\", \"to\": " + quoted(next) +
                     ", \"lower\": \"0.25\", \"upper\": \"0.75\"}, {\"from\": " + quoted(states[i]) +
                     ", \"action\": \"" + first + "\", \"to\": " + quoted(prev) +
                     ", \"lower\": 0.25, \"upper\": \"3/4\"}, {\"from\": " + quoted(states[i]) + ", \"action\": \"" +
                     second + "\", \"to\": " + quoted(next) + ", \"lower\": \"1\", \"upper\": \"1\"}, {\"from\": " +
                     quoted(states[i]) + ", \"action\": \"stay\", \"to\": " + quoted(states[i]) +
                     ", \"lower\": \"1e0\", \"upper\": \"1\"}");
    }
    if (interleave) std::swap(rows[1], rows[5]);  // states no longer listed in order: a full sort
    for (std::size_t i = 0; i < rows.size(); ++i) b += (i ? ", " : "") + rows[i];
    return b + "]";
  };
  for (const bool interleave : {false, true}) {
    const auto [fast, general] = read_both(body(names, interleave));
    same_model(fast, general);
  }
  // Non-ASCII and control bytes in a name: the single-pass reader declines, the result is the same.
  for (const std::string odd : {"caf\xc3\xa9", "tab\there-long-name"}) {
    auto states = names;
    states[3] = odd;
    const std::string text = "{" + body(states, false) + "}";
    const auto r = read_model_json(text, "odd.json");
    if (odd.find('\t') != std::string::npos) {
      EXPECT_FALSE(r.file);  // a raw tab inside a JSON string is malformed for every reader
    } else {
      EXPECT_FALSE(detail::read_model_json_fast(text));  // left to the general reader
      ASSERT_TRUE(r.file);
      EXPECT_EQ(r.file->model.state_name(ModelState(3)), odd);
    }
  }
}
