// ground/train/candidates: which evaluations keep their checkpoints, the file names, and
// that pruning touches nothing but candidate files.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "ground/train/candidates.hpp"
#include "train_tiny.hpp"

using namespace pinpoint::train;

namespace {
void touch(const std::filesystem::path& p) { std::ofstream(p) << "x"; }
}  // namespace

TEST(Candidates, TopKAreTheLowestScoresInUpdateOrder) {
  const std::vector<ScoredUpdate> s{{25, 900.0}, {50, 3.0}, {75, 1.5}, {100, 40.0}, {125, 3.0}};
  EXPECT_EQ(top_candidates(s, 2), (std::vector<std::int64_t>{50, 75}));  // tie at 3.0: the earlier
  EXPECT_EQ(top_candidates(s, 3), (std::vector<std::int64_t>{50, 75, 125}));
  EXPECT_EQ(top_candidates(s, 10).size(), 5u);
  EXPECT_TRUE(top_candidates(s, 0).empty());
  EXPECT_TRUE(top_candidates({}, 4).empty());
}

TEST(Candidates, NamesRoundTripAndForeignNamesAreNotCandidates) {
  EXPECT_EQ(candidate_name(1700), "candidate_1700.bin");
  EXPECT_EQ(candidate_update("candidate_1700.bin"), 1700);
  EXPECT_EQ(candidate_update(candidate_name(0)), 0);
  for (const char* foreign : {"candidate_.bin", "candidate_12.bin.bak", "candidate_1a.bin", "xcandidate_1.bin",
                              "candidate_-1.bin", "best.bin", "candidate_1.bin.tmp.123"}) {
    EXPECT_EQ(candidate_update(foreign), -1) << foreign;
  }
}

TEST(Candidates, PruneRemovesOnlyCandidatesOutsideTheKeepSet) {
  const std::filesystem::path d = pinpoint::train::test::tmpdir("candidates_prune");
  std::filesystem::create_directories(d);
  // 999999999: above the kernel's pid_max, a writer that cannot be alive.
  const std::string live = "candidate_25.bin.tmp." + std::to_string(::getpid());
  for (const std::string f :
       {"candidate_25.bin", "candidate_50.bin", "candidate_75.bin", "candidate_75.bin.tmp.999999999",
        "candidate_50.bin.tmp.x", "candidate_notes.txt", "best.bin", "mine.bin", live.c_str()}) {
    touch(d / f);
  }
  EXPECT_EQ(candidate_updates(d.string()), (std::vector<std::int64_t>{25, 50, 75}));
  prune_candidates(d.string(), {50, 75});
  EXPECT_EQ(candidate_updates(d.string()), (std::vector<std::int64_t>{50, 75}));
  EXPECT_FALSE(std::filesystem::exists(d / "candidate_75.bin.tmp.999999999"));  // a dead writer's
  EXPECT_TRUE(std::filesystem::exists(d / live));                               // a live writer's stays
  for (const char* kept : {"candidate_50.bin.tmp.x", "candidate_notes.txt", "best.bin", "mine.bin"}) {
    EXPECT_TRUE(std::filesystem::exists(d / kept)) << kept;  // not of candidate_name's form
  }
  prune_candidates(d.string(), {});
  EXPECT_TRUE(candidate_updates(d.string()).empty());
  EXPECT_TRUE(std::filesystem::exists(d / "mine.bin"));
}
