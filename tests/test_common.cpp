// common/: reading whole files, number formatting, the processes of a run (one process; the
// ranks are tested with threads in test_ppo_shard_exchange and under MPI in test_mpi_processes).
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "common/file.hpp"
#include "common/format.hpp"
#include "common/processes.hpp"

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

TEST(Common, RankSharesAreContiguousAndCoverEveryItem) {
  for (int size = 1; size <= 5; ++size) {
    for (size_t n : {0u, 1u, 2u, 7u, 100u}) {
      size_t next = 0;
      for (int r = 0; r < size; ++r) {
        const auto [lo, hi] = rank_share(n, r, size);
        EXPECT_EQ(lo, next);
        EXPECT_LE(hi - lo, n / static_cast<size_t>(size) + 1);
        next = hi;
      }
      EXPECT_EQ(next, n);
    }
  }
}

TEST(Common, SingleProcessGathersItsOwnPiece) {
  SingleProcess one;
  EXPECT_EQ(one.size(), 1);
  EXPECT_TRUE(one.writer());
  EXPECT_EQ(one.all_gather("abc"), std::vector<std::string>{"abc"});
  one.barrier();
}
