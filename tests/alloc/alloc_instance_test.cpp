// Instance JSON reader: exact number texts, every class of malformed input, round trip.
#include <gtest/gtest.h>

#include "twtlkit/alloc/generate.hpp"
#include "twtlkit/alloc/instance_io.hpp"

namespace {

using namespace twtlkit::alloc;

const char* kGood = R"({
  "name": "tiny",
  "tasks": [{"name": "a", "threshold": 0.9}, {"name": "b", "threshold": "7/10"}],
  "robots": ["r1", "r2"],
  "value": [[0.1, 0.2, 5], [0, 0, 1.0e0]],
  "lower_bound": [[0.95, 0.5], [1, 0.1000000000000000000001]]
})";

TEST(Instance, ReadsExactTexts) {
  const auto r = read_instance(kGood, "tiny.json");
  ASSERT_TRUE(r.problem) << twtlkit::logic::render(r.diagnostics);
  const auto& p = *r.problem;
  EXPECT_EQ(p.num_robots(), 2u);
  EXPECT_EQ(p.num_tasks(), 2u);
  EXPECT_EQ(p.tasks[0].threshold.text, "0.9");
  EXPECT_EQ(p.tasks[1].threshold.text, "7/10");
  EXPECT_DOUBLE_EQ(p.tasks[1].threshold.value, 0.7);
  EXPECT_EQ(p.l_exact(1, 1).text, "0.1000000000000000000001");  // more digits than a double holds
  EXPECT_EQ(p.l_exact(1, 0).text, "1");
  EXPECT_EQ(p.value[5].text, "1.0e0");
  EXPECT_EQ(p.v(0, 2), 5.0);
}

TEST(Instance, RoundTripsExactly) {
  const auto p = case2_instance(2, 3);
  const auto text = write_instance(p);
  const auto r = read_instance(text, "rt.json");
  ASSERT_TRUE(r.problem) << twtlkit::logic::render(r.diagnostics);
  ASSERT_EQ(r.problem->lower_bound.size(), p.lower_bound.size());
  for (std::size_t e = 0; e < p.lower_bound.size(); ++e) EXPECT_EQ(r.problem->lower_bound[e].text, p.lower_bound[e].text);
  EXPECT_EQ(write_instance(*r.problem), text);
}

std::string first_error(const std::string& text) {
  const auto r = read_instance(text, "bad.json");
  EXPECT_FALSE(r.problem) << text;
  return r.diagnostics.empty() ? std::string() : r.diagnostics[0].message;
}

TEST(Instance, RejectsMalformedAndInconsistentInput) {
  const std::string robots = R"("robots": ["r1"], )";
  const auto inst = [&](const std::string& tasks, const std::string& value, const std::string& lb,
                        const std::string& extra = "") {
    return "{\"tasks\": " + tasks + ", " + robots + "\"value\": " + value + ", \"lower_bound\": " + lb + extra + "}";
  };
  const std::string t1 = R"([{"name": "a", "threshold": 0.5}])";
  EXPECT_NE(first_error("{").find("malformed JSON"), std::string::npos);
  EXPECT_NE(first_error("[1, 2]").find("top level"), std::string::npos);
  EXPECT_NE(first_error(inst(t1, "[[1, 2]]", "[[1.5]]")).find("lower_bound[0][0]: 1.5 is outside [0, 1]"), std::string::npos);
  EXPECT_NE(first_error(inst(t1, "[[1, 2]]", "[[-0.1]]")).find("outside [0, 1]"), std::string::npos);
  EXPECT_NE(first_error(inst(R"([{"name": "a", "threshold": 1}])", "[[1, 2]]", "[[0.5]]")).find("outside [0, 1)"), std::string::npos);
  EXPECT_NE(first_error(inst(R"([{"name": "a", "threshold": -0.5}])", "[[1, 2]]", "[[0.5]]")).find("outside [0, 1)"), std::string::npos);
  EXPECT_NE(first_error(inst(t1, "[[1]]", "[[0.5]]")).find("value[0]: has 1 entries, expected 2"), std::string::npos);
  EXPECT_NE(first_error(inst(t1, "[[1, 2], [1, 2]]", "[[0.5]]")).find("has 2 rows"), std::string::npos);
  EXPECT_NE(first_error(inst(t1, "[[1, 2]]", "[[0.5, 0.5]]")).find("expected 1"), std::string::npos);
  EXPECT_NE(first_error(inst(t1, "[[1, 1e999]]", "[[0.5]]")).find("number overflow"), std::string::npos);
  EXPECT_NE(first_error(inst(t1, "[[1, \"NaN\"]]", "[[0.5]]")).find("is not a number"), std::string::npos);
  EXPECT_NE(first_error(inst(t1, "[[1, null]]", "[[0.5]]")).find("expected a number"), std::string::npos);
  EXPECT_NE(first_error(inst("[]", "[[1]]", "[[]]")).find("at least one task"), std::string::npos);
  EXPECT_NE(first_error(inst(R"([{"name": "a", "threshold": 0.5}, {"name": "a", "threshold": 0.5}])", "[[1, 2, 3]]",
                             "[[0.5, 0.5]]")).find("duplicate task name"), std::string::npos);
  EXPECT_NE(first_error(R"({"tasks": [{"name": "a", "threshold": 0.5}], "robots": [], "value": [], "lower_bound": []})")
                .find("at least one robot"), std::string::npos);
  EXPECT_NE(first_error(R"({"tasks": [{"name": "a", "threshold": 0.5}], "robots": ["x", "x"], "value": [[1,2],[1,2]], "lower_bound": [[0.1],[0.1]]})")
                .find("duplicate robot name"), std::string::npos);
  EXPECT_NE(first_error(inst(t1, "[[1, 2]]", "[[0.5]]", ", \"bogus\": 1")).find("unknown key \"bogus\""), std::string::npos);
  EXPECT_NE(first_error(R"({"tasks": 1, "tasks": 2})").find("duplicate key"), std::string::npos);
  EXPECT_NE(first_error(inst(R"([{"name": 3, "threshold": 0.5}])", "[[1, 2]]", "[[0.5]]")).find("expected a string"), std::string::npos);
  EXPECT_NE(first_error(inst(R"([{"name": 0.5, "threshold": 0.5}])", "[[1, 2]]", "[[0.5]]")).find("expected a string"), std::string::npos);
  EXPECT_NE(first_error(inst(t1, "[[1, 2]]", "[[\"1/0\"]]")).find("is not a number"), std::string::npos);
  EXPECT_NE(first_error(inst(t1, "[[1, 2]]", "[[0.5]]", ", \"provenance\": [[{\"kind\": \"adaptive\", \"n\": 3, \"n_success\": 4, \"method\": \"wilson\", \"z\": 2}]]"))
                .find("n_success > n"), std::string::npos);
  EXPECT_NE(first_error(inst(t1, "[[1, 2]]", "[[0.5]]", ", \"provenance\": [[{\"kind\": \"magic\"}]]")).find("expected \"static\" or \"adaptive\""), std::string::npos);
}

TEST(Instance, SyntaxErrorsAreLocated) {
  const auto r = read_instance("{\n  \"tasks\": [,]\n}", "x.json");
  ASSERT_EQ(r.diagnostics.size(), 1u);
  EXPECT_EQ(r.diagnostics[0].where.line, 2u);
  EXPECT_GT(r.diagnostics[0].where.column, 1u);
  EXPECT_EQ(r.diagnostics[0].where.file, "x.json");
}

TEST(Instance, SizeLimitsAreEnforced) {
  std::string robots = "[";
  std::string value = "[", lb = "[";
  const std::size_t n = kMaxRobots + 1;
  for (std::size_t i = 0; i < n; ++i) {
    robots += (i ? ",\"r" : "\"r") + std::to_string(i) + "\"";
  }
  robots += "]";
  const std::string text = "{\"tasks\": [{\"name\": \"a\", \"threshold\": 0.5}], \"robots\": " + robots +
                           ", \"value\": [], \"lower_bound\": []}";
  EXPECT_NE(first_error(text).find("more than"), std::string::npos);
}

}  // namespace
