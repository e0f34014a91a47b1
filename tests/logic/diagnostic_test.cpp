#include "twtlkit/logic/diagnostic.hpp"

#include <gtest/gtest.h>

namespace twtlkit::logic {
namespace {

TEST(Diagnostic, RendersLocationMessageAndCaret) {
  Diagnostic d;
  d.where = {"spec.twtl", 3, 5};
  d.message = "unexpected ')'";
  d.expected = "a proposition or '('";
  d.source_line = "H^1 )";
  EXPECT_EQ(render(d),
            "spec.twtl:3:5: error: unexpected ')' (expected a proposition or '(')\n"
            "    H^1 )\n"
            "        ^\n");
}

TEST(Diagnostic, LineOfHandlesCrLfAndOutOfRange) {
  EXPECT_EQ(line_of("a\r\nbc\n", 2), "bc");
  EXPECT_EQ(line_of("a\r\nbc\n", 1), "a");
  EXPECT_EQ(line_of("a", 5), "");
  EXPECT_EQ(line_of("a", 0), "");
}

TEST(Diagnostic, HasErrorsIgnoresWarnings) {
  Diagnostics ds(1);
  ds[0].severity = Severity::Warning;
  EXPECT_FALSE(has_errors(ds));
  ds.push_back(Diagnostic{});
  EXPECT_TRUE(has_errors(ds));
}

}  // namespace
}  // namespace twtlkit::logic
