// common/: reading whole files, number formatting.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "common/error.hpp"
#include "common/file.hpp"
#include "common/format.hpp"

using namespace pinpoint;

TEST(Common, ReadFileReturnsEveryByteAndNamesWhatItCouldNotOpen) {
  const std::string path = testing::TempDir() + "common_read_file.bin";
  const std::string bytes("a\0b\r\nc", 6);
  std::ofstream(path, std::ios::binary) << bytes;
  EXPECT_EQ(read_file(path, "the test file"), bytes);
  EXPECT_EQ(read_file_if_present(path).value(), bytes);
  std::remove(path.c_str());
  EXPECT_FALSE(read_file_if_present(path).has_value());
  try {
    read_file(path, "the test file");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), path + ": cannot open the test file");
  }
}

TEST(Common, FormatDoubleRoundTrips) {
  for (double v : {0.1, 2430.0, -1e-300, 6000.0, 1.0 / 3.0}) {
    EXPECT_EQ(std::stod(format_double(v)), v);
  }
  EXPECT_EQ(format_double(2430.0), "2430");
}
