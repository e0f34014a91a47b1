#include "twtlkit/logic/parse.hpp"

#include <gtest/gtest.h>

#include <random>
#include <string>

#include "support/random_formula.hpp"
#include "twtlkit/logic/print.hpp"

namespace twtlkit::logic {
namespace {

FormulaRef parse_ok(std::string_view text) {
  ParseResult r = parse_formula(text);
  EXPECT_TRUE(r.diagnostics.empty()) << text << "\n" << render(r.diagnostics);
  EXPECT_TRUE(r.formula != nullptr) << text;
  return r.formula;
}

FormulaRef hold(Duration d, const char* p, bool negated = false) {
  return make_hold(d, std::string(p), negated);
}

void expect_same(std::string_view text, const FormulaRef& expected) {
  const FormulaRef f = parse_ok(text);
  ASSERT_TRUE(f);
  EXPECT_EQ(*f, *expected) << text << " parsed as " << to_string(*f) << ", expected "
                           << to_string(*expected);
}

TEST(Parse, Atoms) {
  expect_same("H^3 p", hold(3, "p"));
  expect_same("H^0 !p", hold(0, "p", true));
  expect_same("H^2 !p", hold(2, "p", true));
  expect_same("p", hold(0, "p"));
  expect_same("(p)", hold(0, "p"));
  expect_same("!p", hold(0, "p", true));
  expect_same("!!p", hold(0, "p"));
  expect_same("!H^0 p", hold(0, "p", true));
  expect_same("!(H^0 !p)", hold(0, "p"));
  expect_same("true", make_true());
  expect_same("false", make_false());
  expect_same("!true", make_false());
  expect_same("!false", make_true());
  expect_same("H^4 true", make_hold(4, std::nullopt, false));
  expect_same("H^4 false", make_hold(4, std::nullopt, true));
  expect_same("H^4 !true", make_hold(4, std::nullopt, true));
  expect_same("H^1 !!q", hold(1, "q"));
  // PyTWTL's spellings of the constants.
  expect_same("True", make_true());
  expect_same("!False", make_true());
  expect_same("H^2 False", make_hold(2, std::nullopt, true));
}

TEST(Parse, NamesWithUpperCaseDigitsUnderscoresAndH) {
  // PyTWTL's lexer breaks on an upper-case H or W inside a name; here H is the hold operator only
  // when '^' follows.
  expect_same("H^1 W1", hold(1, "W1"));
  expect_same("H^1 WH2", hold(1, "WH2"));
  expect_same("H2o", hold(0, "H2o"));
  expect_same("Hx", hold(0, "Hx"));
  expect_same("H", hold(0, "H"));
  expect_same("H^2 H", hold(2, "H"));
  expect_same("aHb & _x_9", make_and(hold(0, "aHb"), hold(0, "_x_9")));
  expect_same("H ^ 2 P_2", hold(2, "P_2"));
  expect_same("trueish", hold(0, "trueish"));
  expect_same("Falsey", hold(0, "Falsey"));
}

TEST(Parse, EveryOperator) {
  expect_same("a & b", make_and(hold(0, "a"), hold(0, "b")));
  expect_same("a | b", make_or(hold(0, "a"), hold(0, "b")));
  expect_same("a * b", make_concat(hold(0, "a"), hold(0, "b")));
  expect_same("[H^1 a]^[2,5]", make_within(hold(1, "a"), 2, 5));
  expect_same("[ H^1 a ] ^ [ 2 , 5 ]", make_within(hold(1, "a"), 2, 5));
  expect_same("[[a]^[0,1]]^[0,1]", make_within(make_within(hold(0, "a"), 0, 1), 0, 1));
}

TEST(Parse, PrecedenceAndAssociativity) {
  const auto a = hold(0, "a"), b = hold(0, "b"), c = hold(0, "c");
  expect_same("a | b & c", make_or(a, make_and(b, c)));
  expect_same("a & b | c", make_or(make_and(a, b), c));
  expect_same("a & b * c", make_and(a, make_concat(b, c)));
  expect_same("a * b & c", make_and(make_concat(a, b), c));
  expect_same("a * b | c * a", make_or(make_concat(a, b), make_concat(c, a)));
  expect_same("a | b | c", make_or(make_or(a, b), c));
  expect_same("a & b & c", make_and(make_and(a, b), c));
  expect_same("a * b * c", make_concat(make_concat(a, b), c));
  expect_same("a * (b * c)", make_concat(a, make_concat(b, c)));
  expect_same("(a | b) & c", make_and(make_or(a, b), c));
  expect_same("!a * b", make_concat(hold(0, "a", true), b));
  expect_same("[a]^[0,1] * b", make_concat(make_within(a, 0, 1), b));
  expect_same("H^1 a * H^2 b", make_concat(hold(1, "a"), hold(2, "b")));
}

TEST(Parse, WhitespaceAndCommentsAnywhere) {
  expect_same("  \t[\nH^1\tP ]^[1,\r\n2]*[H^0 D]^[0,2]  ",
              make_concat(make_within(hold(1, "P"), 1, 2), make_within(hold(0, "D"), 0, 2)));
  expect_same("a & # a comment\n b", make_and(hold(0, "a"), hold(0, "b")));
  expect_same("a & // PyTWTL's comment\n b // another", make_and(hold(0, "a"), hold(0, "b")));
  EXPECT_FALSE(parse_formula("a / b").formula);
}

TEST(Parse, SpansAreByteRanges) {
  const auto f = parse_ok("a & [H^1 b]^[0,3]");
  ASSERT_TRUE(f);
  EXPECT_EQ(f->span.begin, 0u);
  EXPECT_EQ(f->span.end, 17u);
  const auto& c = std::get<Conjunction>(f->node);
  EXPECT_EQ(c.rhs->span.begin, 4u);
  EXPECT_EQ(c.rhs->span.end, 17u);
  const auto& w = std::get<Within>(c.rhs->node);
  EXPECT_EQ(w.operand->span.begin, 5u);
  EXPECT_EQ(w.operand->span.end, 10u);
}

TEST(Parse, TimeBoundsOfTable2) {
  // Hand-computed per TCS 2017 Def. 3.3: ‖[H^1 x]^[0,15]‖ = 15, ‖φ1·φ2‖ = ‖φ1‖ + ‖φ2‖ + 1.
  EXPECT_EQ(time_bound(*parse_ok("[H^1 W2]^[0,15] * [H^1 P2]^[0,15] * [H^1 O]^[0,15]")), 47u);
  EXPECT_EQ(time_bound(*parse_ok("[H^1 W2]^[0,15] * [H^1 P1]^[0,15] * [H^1 O]^[0,15]")), 47u);
  EXPECT_EQ(time_bound(*parse_ok("[H^1 W1]^[0,20] * [H^1 P1]^[0,10] * [H^1 O]^[0,15]")), 47u);
  EXPECT_EQ(time_bound(*parse_ok("[H^1 P]^[1,2] * [H^0 D]^[0,2]")), 5u);
  EXPECT_EQ(time_bound(*parse_ok("H^3 a & H^5 b | H^1 c")), 5u);
  EXPECT_EQ(time_bound(*parse_ok("H^3 a * b")), 4u);
  EXPECT_EQ(propositions(*parse_ok("[H^1 W1]^[0,20] * [H^1 P1]^[0,10] * [H^1 O]^[0,15]")),
            (std::vector<std::string>{"O", "P1", "W1"}));
}

TEST(Print, NormalizedText) {
  EXPECT_EQ(to_string(*parse_ok("[H^1 P]^[1,2]*[H^0 D]^[0,2]")), "[H^1 P]^[1,2] * [H^0 D]^[0,2]");
  EXPECT_EQ(to_string(*parse_ok("p")), "H^0 p");
  EXPECT_EQ(to_string(*parse_ok("!p")), "H^0 !p");
  EXPECT_EQ(to_string(*parse_ok("!true")), "false");
  EXPECT_EQ(to_string(*parse_ok("H^2 false")), "H^2 !true");
  EXPECT_EQ(to_string(*parse_ok("((a | b)) & c")), "(H^0 a | H^0 b) & H^0 c");
  EXPECT_EQ(to_string(*parse_ok("a | (b | c)")), "H^0 a | (H^0 b | H^0 c)");
  EXPECT_EQ(to_string(*parse_ok("(a | b) | c")), "H^0 a | H^0 b | H^0 c");
  EXPECT_EQ(to_string(*parse_ok("a * (b * c)")), "H^0 a * (H^0 b * H^0 c)");
  EXPECT_EQ(to_string(*parse_ok("(a & b) * c")), "(H^0 a & H^0 b) * H^0 c");
  EXPECT_EQ(to_string(*parse_ok("a & b * c")), "H^0 a & H^0 b * H^0 c");
}

TEST(Print, RoundTripHandCases) {
  for (const char* text :
       {"H^1 a", "true", "false", "H^3 true", "H^3 !true", "!a", "a & b | c", "a | b & c",
        "(a | b) & c", "a * (b | c) * d", "[a * b]^[0,3] & [H^2 !c]^[1,9]",
        "[[H^1 a]^[0,4] * [H^1 b]^[0,4]]^[0,12]", "a & (b & c)", "(a * b) * c", "a * (b * c)",
        "[H^1 W2]^[0,15] * [H^1 P2]^[0,15] * [H^1 O]^[0,15]"}) {
    const auto f = parse_ok(text);
    ASSERT_TRUE(f) << text;
    const std::string printed = to_string(*f);
    const auto g = parse_ok(printed);
    ASSERT_TRUE(g) << printed;
    EXPECT_EQ(*f, *g) << text << " -> " << printed;
    EXPECT_EQ(to_string(*g), printed);
  }
}

TEST(Print, RoundTripRandomFormulas) {
  std::mt19937_64 rng(20260613);
  test::RandomFormulaOptions options;
  options.max_depth = 5;
  options.propositions = {"a", "b", "W1", "H2o"};
  for (int i = 0; i < 3000; ++i) {
    const auto f = test::random_formula(rng, options);
    const std::string printed = to_string(*f);
    const ParseResult r = parse_formula(printed);
    ASSERT_TRUE(r.formula) << printed << "\n" << render(r.diagnostics);
    ASSERT_EQ(*r.formula, *f) << printed << " reparsed as " << to_string(*r.formula);
  }
}

// ---- errors: message, column, caret length and what was expected, exactly
struct BadInput {
  const char* text;
  const char* message;
  std::uint32_t column;
  std::uint32_t length;
  const char* expected;
};

constexpr const char* kOperand = "a proposition, 'true', 'false', '!', 'H^d', '[' or '('";
constexpr const char* kAfterFormula = "an operator ('&', '|', '*') or the end of the formula";

class ParseErrors : public ::testing::TestWithParam<BadInput> {};

TEST_P(ParseErrors, ReportsLocatedMessage) {
  const BadInput& bad = GetParam();
  const ParseResult r = parse_formula(bad.text, "spec.twtl", 4);
  EXPECT_EQ(r.formula, nullptr);
  ASSERT_EQ(r.diagnostics.size(), 1u) << render(r.diagnostics);
  const Diagnostic& d = r.diagnostics.front();
  EXPECT_EQ(d.severity, Severity::Error);
  EXPECT_EQ(d.where.file, "spec.twtl");
  EXPECT_EQ(d.where.line, 4u);
  EXPECT_EQ(d.message, bad.message) << bad.text;
  EXPECT_EQ(d.where.column, bad.column) << bad.text;
  EXPECT_EQ(d.length, bad.length) << bad.text;
  EXPECT_EQ(d.expected, bad.expected) << bad.text;
  EXPECT_EQ(d.source_line, bad.text);
}

INSTANTIATE_TEST_SUITE_P(
    Table, ParseErrors,
    ::testing::Values(
        // PyTWTL silently ignores these trailing tokens.
        BadInput{"H^1 a b", "unexpected 'b' after a complete formula", 7, 1, kAfterFormula},
        BadInput{"H^1 a )", "unmatched ')'", 7, 1, kAfterFormula},
        BadInput{"a ]", "unmatched ']'", 3, 1, kAfterFormula},
        BadInput{"", "unexpected end of formula", 1, 1, kOperand},
        BadInput{"a &", "unexpected end of formula", 4, 1, kOperand},
        BadInput{"a & | b", "unexpected '|'", 5, 1, kOperand},
        BadInput{"(a & b", "unexpected end of formula", 7, 1,
                 "an operator ('&', '|', '*') or ')' to close the '(' at column 1"},
        BadInput{"[a & b^[0,1]", "unexpected '^'", 7, 1,
                 "an operator ('&', '|', '*') or ']' to close the '[' at column 1"},
        BadInput{"[a]", "unexpected end of formula", 4, 1,
                 "'^' and a time window '[a,b]' after ']'"},
        BadInput{"[a]^(0,1)", "unexpected '('", 5, 1, "'[' starting a time window '[a,b]'"},
        BadInput{"[a]^[x,1]", "unexpected 'x'", 6, 1,
                 "the window's lower bound (a non-negative integer)"},
        BadInput{"[a]^[0 1]", "unexpected number 1", 8, 1, "',' between the window's bounds"},
        BadInput{"[a]^[0,]", "unexpected ']'", 8, 1,
                 "the window's upper bound (a non-negative integer)"},
        BadInput{"[a]^[0,1", "unexpected end of formula", 9, 1, "']' closing the time window"},
        BadInput{"[a]^[-1,1]", "unexpected character '-'", 6, 1,
                 "the window's lower bound (a non-negative integer)"},
        BadInput{"H^ p", "unexpected 'p'", 4, 1, "a duration (a non-negative integer) after 'H^'"},
        BadInput{"H^2", "unexpected end of formula", 4, 1, "a proposition, 'true', 'false' or '!'"},
        BadInput{"H^2 (p)", "unexpected '('", 5, 1, "a proposition, 'true', 'false' or '!'"},
        BadInput{"H^1 a % b", "unexpected character '%' after a complete formula", 7, 1,
                 kAfterFormula},
        BadInput{"a & é", "unexpected character 'é'", 5, 2, kOperand},
        BadInput{"3", "unexpected number 3", 1, 1, kOperand},
        BadInput{"a ^ b", "unexpected '^' after a complete formula", 3, 1, kAfterFormula},
        // Semantic checks.
        BadInput{"[a]^[3,2]", "window [3,2] is empty: its lower bound exceeds its upper bound", 5,
                 5, ""},
        BadInput{"[H^2 a]^[0,1]",
                 "window [0,1] is shorter than the time bound 2 of its operand, so it can never be "
                 "satisfied (need b - a >= 2)",
                 9, 5, ""},
        BadInput{"[H^1 a * b]^[4,5]",
                 "window [4,5] is shorter than the time bound 2 of its operand, so it can never be "
                 "satisfied (need b - a >= 2)",
                 13, 5, ""},
        BadInput{"H^1000001 a",
                 "number 1000001 is too large (the largest duration or window bound is 1000000)", 3,
                 7, ""},
        BadInput{"[a]^[0,99999999999999999999999999]",
                 "number 999999999999999999999999... is too large (the largest duration or window "
                 "bound is 1000000)",
                 8, 26, ""},
        BadInput{"H^1000000 a * H^0 b", "time bound 1000001 exceeds the maximum 1000000", 13, 1,
                 ""},
        BadInput{"!(a & b)",
                 "'!' applies only to atoms ('!p', '!true', 'H^d !p'); negation of a non-atomic "
                 "formula is not supported",
                 1, 8, ""},
        BadInput{"!H^1 a",
                 "'!' applies only to atoms ('!p', '!true', 'H^d !p'); negation of a non-atomic "
                 "formula is not supported",
                 1, 6, ""},
        BadInput{"a * ![a]^[0,2]",
                 "'!' applies only to atoms ('!p', '!true', 'H^d !p'); negation of a non-atomic "
                 "formula is not supported",
                 5, 10, ""},
        BadInput{"p0 | p1 | p2 | p3 | p4 | p5 | p6 | p7 | p8 | p9 | p10 | p11 | p12 | p13 | p14 "
                 "| p15 | p16",
                 "too many propositions: 'p16' would be number 17; at most 16 distinct "
                 "propositions are supported (automata are dense over 2^AP)",
                 87, 3, ""}));

TEST(ParseErrorsMore, SeveralSemanticErrorsAreAllReported) {
  const ParseResult r = parse_formula("[a]^[3,2] & [H^3 b]^[0,1]");
  EXPECT_EQ(r.formula, nullptr);
  ASSERT_EQ(r.diagnostics.size(), 2u);
  EXPECT_EQ(r.diagnostics[0].where.column, 5u);
  EXPECT_EQ(r.diagnostics[1].where.column, 21u);
}

TEST(ParseErrorsMore, MultiLineFormulaLocatesLineAndColumn) {
  const ParseResult r = parse_formula("a &\n  b c", "f.twtl", 10);
  ASSERT_EQ(r.diagnostics.size(), 1u);
  EXPECT_EQ(r.diagnostics[0].where.line, 11u);
  EXPECT_EQ(r.diagnostics[0].where.column, 5u);
  EXPECT_EQ(r.diagnostics[0].source_line, "  b c");
  EXPECT_EQ(render(r.diagnostics[0]),
            "f.twtl:11:5: error: unexpected 'c' after a complete formula (expected an operator "
            "('&', '|', '*') or the end of the formula)\n      b c\n        ^\n");
}

TEST(ParseLimitsTest, NestingDepthIsLimited) {
  std::string deep;
  for (int i = 0; i < 2000; ++i) deep += '(';
  deep += 'a';
  for (int i = 0; i < 2000; ++i) deep += ')';
  const ParseResult r = parse_formula(deep);
  ASSERT_EQ(r.diagnostics.size(), 1u);
  EXPECT_EQ(r.diagnostics[0].message, "formula nested too deeply (limit 1000 levels)");
  EXPECT_EQ(r.diagnostics[0].where.column, 1001u);

  ParseLimits small;
  small.max_depth = 3;
  EXPECT_TRUE(parse_formula("a & b & c", "<f>", 1, small).formula);
  const ParseResult chain = parse_formula("a & b & c & d", "<f>", 1, small);
  ASSERT_EQ(chain.diagnostics.size(), 1u);
  EXPECT_EQ(chain.diagnostics[0].message, "formula nested too deeply (limit 3 levels)");
  EXPECT_EQ(chain.diagnostics[0].where.column, 11u);

  std::string bangs(5000, '!');
  bangs += 'a';
  EXPECT_EQ(parse_formula(bangs).diagnostics.at(0).message,
            "formula nested too deeply (limit 1000 levels)");
  // A long chain within the depth limit is fine (left-nested, depth = number of operators + 1).
  std::string chain999 = "a";
  for (int i = 0; i < 998; ++i) chain999 += " | a";
  EXPECT_TRUE(parse_formula(chain999).formula);
}

TEST(ParseLimitsTest, NodeCountIsLimited) {
  ParseLimits limits;
  limits.max_nodes = 6;
  EXPECT_TRUE(parse_formula("[a & b]^[0,1] | c", "<f>", 1, limits).formula);  // 6 nodes
  const ParseResult r = parse_formula("[a & b]^[0,1] | c | d", "<f>", 1, limits);
  ASSERT_EQ(r.diagnostics.size(), 1u);
  EXPECT_EQ(r.diagnostics[0].message, "formula too large (limit 6 nodes)");
}

TEST(ParseLimitsTest, HugeInputsDoNotOverflowOrHang) {
  // Durations summed over a concatenation chain are bounded by kMaxDuration.
  std::string chain = "H^600000 a";
  chain += " * H^600000 a";
  const ParseResult r = parse_formula(chain);
  ASSERT_EQ(r.diagnostics.size(), 1u);
  EXPECT_EQ(r.diagnostics[0].message, "time bound 1200001 exceeds the maximum 1000000");
  // 16 distinct propositions are accepted.
  std::string sixteen = "p0";
  for (int i = 1; i < 16; ++i) sixteen += " & p" + std::to_string(i);
  EXPECT_TRUE(parse_formula(sixteen).formula);
}

// ---- spec files
TEST(SpecFile, OneFormulaPerLineWithComments) {
  const std::string text =
      "# Table 2, phi1 (threshold 0.9)\n"
      "\n"
      "[H^1 a]^[0,2]   # trailing comment\n"
      "   \t\n"
      "a & b\r\n"
      "H^1 a b   # bad\n"
      "[a]^[2,1]\n"
      "c // PyTWTL comment\n"
      "// whole-line PyTWTL comment\n";
  const SpecFile spec = parse_spec_file(text, "x.twtl");
  ASSERT_EQ(spec.entries.size(), 3u);
  EXPECT_EQ(spec.entries[0].line, 3u);
  EXPECT_EQ(spec.entries[0].text, "[H^1 a]^[0,2]");
  EXPECT_EQ(*spec.entries[0].formula, *make_within(hold(1, "a"), 0, 2));
  EXPECT_EQ(spec.entries[1].line, 5u);
  EXPECT_EQ(spec.entries[1].text, "a & b");
  EXPECT_EQ(spec.entries[2].line, 8u);
  EXPECT_EQ(spec.entries[2].text, "c");
  ASSERT_EQ(spec.diagnostics.size(), 2u);
  EXPECT_EQ(spec.diagnostics[0].where.line, 6u);
  EXPECT_EQ(spec.diagnostics[0].where.column, 7u);
  EXPECT_EQ(spec.diagnostics[0].source_line, "H^1 a b   # bad");
  EXPECT_EQ(spec.diagnostics[1].where.line, 7u);
  EXPECT_EQ(spec.diagnostics[1].where.column, 5u);
  EXPECT_EQ(render(spec.diagnostics[1]),
            "x.twtl:7:5: error: window [2,1] is empty: its lower bound exceeds its upper bound\n"
            "    [a]^[2,1]\n"
            "        ^~~~~\n");
}

TEST(SpecFile, EmptyAndCommentOnlyFilesHaveNoEntries) {
  EXPECT_TRUE(parse_spec_file("", "e.twtl").entries.empty());
  EXPECT_TRUE(parse_spec_file("# nothing\n\n", "e.twtl").entries.empty());
  EXPECT_TRUE(parse_spec_file("# nothing\n\n", "e.twtl").diagnostics.empty());
}

}  // namespace
}  // namespace twtlkit::logic

namespace twtlkit::logic {
namespace {

// ---- robustness: arbitrary token soup and mutated formulas never crash, and always give either
// a formula that round-trips or located errors.
void check_outcome(const std::string& text) {
  const ParseResult r = parse_formula(text, "fuzz", 1);
  if (r.formula) {
    ASSERT_TRUE(r.diagnostics.empty()) << text;
    const ParseResult again = parse_formula(to_string(*r.formula));
    ASSERT_TRUE(again.formula) << text << " -> " << to_string(*r.formula);
    ASSERT_EQ(*again.formula, *r.formula) << text;
    return;
  }
  ASSERT_FALSE(r.diagnostics.empty()) << text;
  for (const Diagnostic& d : r.diagnostics) {
    ASSERT_FALSE(d.message.empty()) << text;
    ASSERT_GE(d.where.line, 1u) << text;
    ASSERT_GE(d.where.column, 1u) << text;
    ASSERT_GE(d.length, 1u) << text;
  }
}

TEST(ParseFuzz, TokenSoup) {
  std::mt19937_64 rng(5);
  const std::string alphabet = "aHbW1!&|*[]()^,0123 9\n#_truefals";
  for (int i = 0; i < 20000; ++i) {
    std::string text;
    const auto n = std::uniform_int_distribution<int>(0, 24)(rng);
    for (int k = 0; k < n; ++k)
      text += alphabet[std::uniform_int_distribution<std::size_t>(0, alphabet.size() - 1)(rng)];
    check_outcome(text);
  }
}

TEST(ParseFuzz, MutatedValidFormulas) {
  std::mt19937_64 rng(6);
  test::RandomFormulaOptions options;
  options.max_depth = 4;
  const std::string alphabet = "ab!&|*[]()^,019 ";
  int rejected = 0;
  for (int i = 0; i < 5000; ++i) {
    std::string text = to_string(*test::random_formula(rng, options));
    const auto pos = std::uniform_int_distribution<std::size_t>(0, text.size())(rng);
    switch (std::uniform_int_distribution<int>(0, 2)(rng)) {
      case 0:
        if (pos < text.size()) text.erase(pos, 1);
        break;
      case 1:
        text.insert(
            pos, 1,
            alphabet[std::uniform_int_distribution<std::size_t>(0, alphabet.size() - 1)(rng)]);
        break;
      default:
        if (pos < text.size())
          text[pos] =
              alphabet[std::uniform_int_distribution<std::size_t>(0, alphabet.size() - 1)(rng)];
    }
    check_outcome(text);
    if (!parse_formula(text).formula) ++rejected;
  }
  EXPECT_GT(rejected, 1000);
}

}  // namespace
}  // namespace twtlkit::logic
