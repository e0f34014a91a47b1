// ExactNumber: exact parsing of decimals and fractions, enclosures, decimal display.
#include <gtest/gtest.h>

#include "twtlkit/verify/exact_number.hpp"

using namespace twtlkit::verify;

TEST(ExactNumber, ParsesDecimalsExactly) {
  EXPECT_EQ(parse_exact("0.1")->text, "1/10");
  EXPECT_EQ(parse_exact("0.25")->text, "1/4");
  EXPECT_EQ(parse_exact("1")->text, "1");
  EXPECT_EQ(parse_exact("0")->text, "0");
  EXPECT_EQ(parse_exact("2.5e-3")->text, "1/400");
  EXPECT_EQ(parse_exact("1E2")->text, "100");
  EXPECT_EQ(parse_exact(".5")->text, "1/2");
  EXPECT_EQ(parse_exact("-1.5")->text, "-3/2");
  EXPECT_EQ(parse_exact(" 3/8 ")->text, "3/8");
  EXPECT_EQ(parse_exact("6/16")->text, "3/8");
  EXPECT_EQ(parse_exact("-6/16")->text, "-3/8");
  EXPECT_EQ(parse_exact("0.33333333333333333333")->text, "33333333333333333333/100000000000000000000");
}

TEST(ExactNumber, RejectsGarbage) {
  std::string why;
  EXPECT_FALSE(parse_exact("", &why));
  EXPECT_FALSE(parse_exact("abc", &why));
  EXPECT_FALSE(parse_exact("1/0", &why));
  EXPECT_EQ(why, "zero denominator");
  EXPECT_FALSE(parse_exact("1.2.3", &why));
  EXPECT_FALSE(parse_exact("1/2.5", &why));
  EXPECT_FALSE(parse_exact("1e", &why));
  EXPECT_FALSE(parse_exact("0x10", &why));
}

TEST(ExactNumber, EnclosureContainsValue) {
  const auto tenth = *parse_exact("1/10");
  EXPECT_LT(tenth.down, tenth.up);  // 1/10 is not a double
  EXPECT_LE(tenth.down, 0.1);
  EXPECT_GE(tenth.up, 0.1);
  const auto half = *parse_exact("0.5");
  EXPECT_EQ(half.down, 0.5);
  EXPECT_EQ(half.up, 0.5);
}

TEST(ExactNumber, FromDoubleIsExact) {
  EXPECT_EQ(exact_from_double(0.5).text, "1/2");
  EXPECT_EQ(exact_from_double(0.1).text, "3602879701896397/36028797018963968");
  EXPECT_EQ(exact_from_double(0.0).text, "0");
}

TEST(ExactNumber, ArithmeticAndCompare) {
  EXPECT_EQ(exact_sub(*parse_exact("1"), *parse_exact("0.2")).text, "4/5");
  EXPECT_EQ(exact_add(*parse_exact("1/3"), *parse_exact("1/6")).text, "1/2");
  EXPECT_LT(compare_exact(*parse_exact("1/3"), *parse_exact("0.3334")), 0);
  EXPECT_EQ(compare_exact(*parse_exact("2/4"), *parse_exact("0.5")), 0);
}

TEST(ExactNumber, DecimalRoundsDown) {
  EXPECT_EQ(exact_to_decimal(*parse_exact("2/3"), 4), "0.6666");
  EXPECT_EQ(exact_to_decimal(*parse_exact("1"), 3), "1.000");
  EXPECT_EQ(exact_to_decimal(*parse_exact("1/400"), 2), "0.00");
  EXPECT_EQ(exact_to_decimal(*parse_exact("-1/3"), 2), "-0.34");
  EXPECT_EQ(exact_to_decimal(*parse_exact("7/2"), 0), "3");
}
