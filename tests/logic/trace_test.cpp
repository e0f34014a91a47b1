#include "twtlkit/logic/trace.hpp"

#include <gtest/gtest.h>

namespace twtlkit::logic {
namespace {

const std::vector<std::string> kProps{"a", "b"};

TEST(Trace, StepsPerLineWithSeparatorsCommentsAndEmptySteps) {
  const TraceResult r = parse_trace(
      "a b\n\nb,a\n# a comment line is not a step\n   # nor an indented one\na # trailing\n ,\n",
      "t.txt", kProps);
  EXPECT_TRUE(r.diagnostics.empty()) << render(r.diagnostics);
  EXPECT_EQ(r.word, (Word{3, 0, 3, 1, 0}));
}

TEST(Trace, LineEndings) {
  EXPECT_EQ(parse_trace("a\nb", "t", kProps).word, (Word{1, 2}));
  EXPECT_EQ(parse_trace("a\r\nb\r\n", "t", kProps).word, (Word{1, 2}));
  EXPECT_EQ(parse_trace("", "t", kProps).word, Word{});
  EXPECT_EQ(parse_trace("\n", "t", kProps).word, Word{0});
  EXPECT_EQ(parse_trace("a,,b,a", "t", kProps).word, Word{3});
}

// Found by the trace fuzzer (issue 14): every bad name's diagnostic held a copy of its line, so a
// 40 KB line of 20,000 bad names took 0.8 GB and 1.8 s. Now the first kMaxTraceErrors are listed
// and one more error counts the rest, located at the first unlisted name.
TEST(Trace, ALongLineOfBadNamesListsTheFirstOnes) {
  std::string line;
  for (int i = 0; i < 20'000; ++i) line += i % 2 == 0 ? "x " : "a ";
  const TraceResult r = parse_trace(line + "\nb y\n", "t.txt", kProps);
  ASSERT_EQ(r.diagnostics.size(), kMaxTraceErrors + 1);
  EXPECT_TRUE(has_errors(r.diagnostics));
  EXPECT_EQ(r.diagnostics[0].where.column, 1u);
  EXPECT_EQ(r.diagnostics[kMaxTraceErrors - 1].where.column, 4 * kMaxTraceErrors - 3);
  const Diagnostic& rest = r.diagnostics.back();
  EXPECT_EQ(rest.message, "9901 more unknown or malformed proposition names from here on (only "
                          "the first 100 are listed)");
  EXPECT_EQ(rest.where.line, 1u);
  EXPECT_EQ(rest.where.column, 4 * kMaxTraceErrors + 1);
  EXPECT_EQ(r.word.size(), 2u);
  // Exactly kMaxTraceErrors bad names: no summary.
  std::string hundred;
  for (std::size_t i = 0; i < kMaxTraceErrors; ++i) hundred += "x\n";
  EXPECT_EQ(parse_trace(hundred, "t.txt", kProps).diagnostics.size(), kMaxTraceErrors);
}

TEST(Trace, UnknownAndMalformedNamesAreLocated) {
  const TraceResult r = parse_trace("a\nb  c\n1x, a\n", "t.txt", kProps);
  ASSERT_EQ(r.diagnostics.size(), 2u);
  EXPECT_EQ(r.diagnostics[0].message, "unknown proposition 'c'");
  EXPECT_EQ(r.diagnostics[0].expected, "one of the formula's propositions: a, b");
  EXPECT_EQ(r.diagnostics[0].where.line, 2u);
  EXPECT_EQ(r.diagnostics[0].where.column, 4u);
  EXPECT_EQ(r.diagnostics[1].message, "'1x' is not a proposition name");
  EXPECT_EQ(r.diagnostics[1].where.line, 3u);
  EXPECT_EQ(r.diagnostics[1].where.column, 1u);
  EXPECT_EQ(r.diagnostics[1].length, 2u);
  EXPECT_EQ(render(r.diagnostics[0]),
            "t.txt:2:4: error: unknown proposition 'c' (expected one of the formula's "
            "propositions: a, b)\n    b  c\n       ^\n");
}

TEST(Trace, NoPropositions) {
  const TraceResult r = parse_trace("a\n", "t", {});
  ASSERT_EQ(r.diagnostics.size(), 1u);
  EXPECT_EQ(r.diagnostics[0].expected, "one of the formula's propositions: none");
}

}  // namespace
}  // namespace twtlkit::logic
