// common/mpi_processes: run under mpirun (-np 1, 2, 3; ctest mpi.processes_np*):
// all_gather gives every rank every rank's bytes in rank order, sizes differing per rank
// and empty pieces included, and a barrier returns.
#include <gtest/gtest.h>

#include <string>

#include "common/mpi_processes.hpp"

namespace pinpoint::dist {
namespace {

MpiProcesses& world() {
  static MpiProcesses p(nullptr, nullptr);  // finalised at exit
  return p;
}

TEST(MpiProcesses, LaunchedByMpirun) {
  EXPECT_TRUE(launched_by_mpi());
  EXPECT_GE(world().size(), 1);
  EXPECT_LT(world().rank(), world().size());
}

TEST(MpiProcesses, AllGatherIsInRankOrderOnEveryRank) {
  MpiProcesses& p = world();
  // Rank r gives r + 1 copies of a byte naming it, rank 1 gives nothing, and a zero byte.
  std::string mine =
      p.rank() == 1 ? std::string() : std::string(static_cast<std::size_t>(p.rank() + 1), 'a' + p.rank());
  if (!mine.empty()) mine.push_back('\0');
  const std::vector<std::string> all = p.all_gather(mine);
  ASSERT_EQ(all.size(), static_cast<std::size_t>(p.size()));
  for (int r = 0; r < p.size(); ++r) {
    std::string expect = r == 1 ? std::string() : std::string(static_cast<std::size_t>(r + 1), 'a' + r);
    if (!expect.empty()) expect.push_back('\0');
    EXPECT_EQ(all[static_cast<std::size_t>(r)], expect) << "piece of rank " << r << " on rank " << p.rank();
  }
  p.barrier();
}

TEST(MpiProcesses, LargePiecesArriveWhole) {
  MpiProcesses& p = world();
  std::string mine(3u << 20, '\0');  // 3 MiB: more than one message of the shared-memory transport
  for (std::size_t i = 0; i < mine.size(); ++i)
    mine[i] = static_cast<char>((i * 7 + static_cast<std::size_t>(p.rank())) & 0xFF);
  const std::vector<std::string> all = p.all_gather(mine);
  for (int r = 0; r < p.size(); ++r) {
    const std::string& b = all[static_cast<std::size_t>(r)];
    ASSERT_EQ(b.size(), mine.size());
    for (std::size_t i = 0; i < b.size(); i += 4099) {
      ASSERT_EQ(b[i], static_cast<char>((i * 7 + static_cast<std::size_t>(r)) & 0xFF));
    }
  }
}

}  // namespace
}  // namespace pinpoint::dist
