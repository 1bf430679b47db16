#include "common/csv.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "common/error.hpp"

using namespace pinpoint;

TEST(Csv, SplitsAndTrimsCells) {
  EXPECT_EQ(split_csv_line(" a, b ,c\r"), (std::vector<std::string>{"a", "b", "c"}));
  EXPECT_EQ(split_csv_line("x,,y"), (std::vector<std::string>{"x", "", "y"}));
  EXPECT_EQ(split_csv_line(""), (std::vector<std::string>{""}));
}

TEST(Csv, NumbersAndTheirErrors) {
  EXPECT_EQ(parse_csv_number("-1.5e3", "f.csv:2", "x"), -1500.0);
  EXPECT_TRUE(std::isnan(parse_csv_number("nan", "f.csv:2", "x")));
  try {
    parse_csv_number("12abc", "f.csv:7", "vz");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "f.csv:7: column 'vz' value '12abc' is not a number");
  }
  EXPECT_THROW(parse_csv_number("", "f.csv:7", "vz"), InputError);
  EXPECT_THROW(parse_csv_number("1e999", "f.csv:7", "vz"), InputError);
}
