// The example specifications in specs/ (paper Fig. 2 and Table 2) parse to the formulas of the
// paper, with hand-computed time bounds and their thresholds in a `# threshold:` comment.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "twtlkit/logic/parse.hpp"
#include "twtlkit/logic/print.hpp"

namespace twtlkit::logic {
namespace {

std::string read(const std::string& name) {
  std::ifstream in(std::string(TWTLKIT_SPECS_DIR) + "/" + name);
  EXPECT_TRUE(in) << name;
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Expected {
  const char* file;
  const char* normalized;
  std::uint64_t time_bound;
  const char* threshold;  // "" when none
};

TEST(SpecFiles, PaperSpecifications) {
  for (const Expected& e : {
           Expected{"fig2.twtl", "[H^1 P]^[1,2] * [H^0 D]^[0,2]", 5, ""},
           Expected{"phi1.twtl", "[H^1 W2]^[0,15] * [H^1 P2]^[0,15] * [H^1 O]^[0,15]", 47, "0.9"},
           Expected{"phi2.twtl", "[H^1 W2]^[0,15] * [H^1 P1]^[0,15] * [H^1 O]^[0,15]", 47, "0.9"},
           Expected{"phi3.twtl", "[H^1 W1]^[0,20] * [H^1 P1]^[0,10] * [H^1 O]^[0,15]", 47, "0.7"},
           Expected{"phi4.twtl", "[H^1 W1]^[0,20] * [H^1 P1]^[0,10] * [H^1 O]^[0,15]", 47, "0.7"},
       }) {
    const std::string text = read(e.file);
    const SpecFile spec = parse_spec_file(text, e.file);
    EXPECT_TRUE(spec.diagnostics.empty()) << render(spec.diagnostics);
    ASSERT_EQ(spec.entries.size(), 1u) << e.file;
    EXPECT_EQ(to_string(*spec.entries[0].formula), e.normalized) << e.file;
    EXPECT_EQ(time_bound(*spec.entries[0].formula), e.time_bound) << e.file;
    if (*e.threshold != '\0') {
      EXPECT_NE(text.find(std::string("# threshold: ") + e.threshold + "\n"), std::string::npos)
          << e.file;
    }
  }
}

}  // namespace
}  // namespace twtlkit::logic
