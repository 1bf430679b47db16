// Atomic writes, staged output folders and the sweep of dead runs' temporaries: nothing
// half written, nothing of the user's deleted.
#include "common/output_files.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/error.hpp"

using namespace pinpoint;
namespace fs = std::filesystem;

TEST(OutputFiles, AtomicWriteReplacesWholeAndLeavesNoTemporary) {
  const fs::path dir = fs::temp_directory_path() / "pinpoint_results_io";
  fs::remove_all(dir);
  ensure_writable_dir(dir.string());
  const std::string path = (dir / "a.txt").string();
  write_file_atomic(path, "first");
  write_file_atomic(path, "second");
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(ss.str(), "second");
  int files = 0;
  for (auto& e : fs::directory_iterator(dir)) files += e.is_regular_file() ? 1 : 0;
  EXPECT_EQ(files, 1);
  fs::remove_all(dir);
}

TEST(OutputFiles, UnwritableFolderIsAClearError) {
  try {
    ensure_writable_dir("/proc/pinpoint-cannot-be-here");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/proc/pinpoint-cannot-be-here"), std::string::npos);
  }
  try {
    write_file_atomic("/nonexistent-dir/x.csv", "x");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/x.csv"), std::string::npos);
  }
}

// ---- nothing of the user's is ever deleted ----------------------------------------------

namespace {
void put(const fs::path& p, const std::string& text = "user data") {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}
std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
// A pid that cannot be alive (above the kernel's pid_max of 2^22).
const char* const kDeadPid = "999999999";
std::string refusal(const fs::path& out) {
  try {
    StagedOutputDir staged(out.string());
    staged.commit();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(OutputFiles, ReplacingARunFolderRefusesWhatTheUserPutThere) {
  const fs::path top = fs::temp_directory_path() / "pinpoint_user_files";
  fs::remove_all(top);
  const fs::path out = top / "run";
  // An earlier run, replaced: its own files (and their temporaries) go.
  for (const char* f : {"episodes.csv", "summary.json", "config.toml", "run.json", "episodes.csv.tmp.999999999",
                        "trajectories/episode_3.csv", "shadow/episode_3.csv", "frames/episode_0/frame_12.png",
                        "cells/4/episodes.csv"}) {
    put(out / f, "run");
  }
  EXPECT_EQ(refusal(out), "");
  EXPECT_FALSE(fs::exists(out / "episodes.csv"));
  EXPECT_FALSE(fs::exists(out / "cells"));
  // Anything else in it is refused, and stays.
  const char* const user[] = {".git/HEAD",        ".env",
                              "notes.txt",        "trajectories/notes.txt",
                              "shadow/notes.txt", "frames/episode_0/mine.png",
                              "cells/4/README",   "campaign_1/notes.md",
                              "episodes.csv.bak", "episode_3.csv"};
  for (const char* f : user) {
    fs::remove_all(out);
    put(out / "summary.json", "run");
    put(out / "run.json", "run");
    if (std::string(f).rfind("campaign_1/", 0) == 0) put(out / "campaign_1" / "run.json", "run");
    put(out / f);
    const std::string e = refusal(out);
    EXPECT_NE(e.find("which is not a pinpoint run's result"), std::string::npos) << f << ": " << e;
    EXPECT_EQ(slurp(out / f), "user data") << f;
    EXPECT_EQ(slurp(out / "summary.json"), "run") << f;
  }
  fs::remove_all(top);
}

TEST(OutputFiles, ThePartOfTheParentThatLooksLikeOursIsLeftAlone) {
  const fs::path top = fs::temp_directory_path() / "pinpoint_user_parent";
  fs::remove_all(top);
  // Files in the parent folder whose names look like temporaries, and a dead run's
  // staging folder that holds a user's file: all stay.
  const std::string dead = kDeadPid;
  put(top / ("notes.tmp." + dead));
  put(top / ("run.tmp." + dead));
  put(top / (".other.tmp." + dead) / "x.csv");
  put(top / (".run.tmp." + dead) / "mine.txt");
  EXPECT_EQ(refusal(top / "run"), "");
  EXPECT_EQ(slurp(top / ("notes.tmp." + dead)), "user data");
  EXPECT_EQ(slurp(top / ("run.tmp." + dead)), "user data");
  EXPECT_EQ(slurp(top / (".other.tmp." + dead) / "x.csv"), "user data");
  EXPECT_EQ(slurp(top / (".run.tmp." + dead) / "mine.txt"), "user data");
  // A dead run's own staging folder (only run files) is swept.
  fs::remove_all(top / (".run.tmp." + dead));
  put(top / (".run.tmp." + dead) / "episodes.csv", "run");
  EXPECT_EQ(refusal(top / "run"), "");
  EXPECT_FALSE(fs::exists(top / (".run.tmp." + dead)));
  fs::remove_all(top);
}

TEST(OutputFiles, StaleTemporariesAreRemovedOnlyForTheNamesGiven) {
  const fs::path dir = fs::temp_directory_path() / "pinpoint_stale_names";
  fs::remove_all(dir);
  const std::string dead = kDeadPid;
  put(dir / ("train.csv.tmp." + dead), "ours");
  put(dir / ("notes.txt.tmp." + dead));
  put(dir / ("train.csv.tmp." + std::to_string(::getpid())), "a live writer's");
  prepare_output_dir(dir.string(), {"train.csv", "checkpoint.bin"});
  EXPECT_FALSE(fs::exists(dir / ("train.csv.tmp." + dead)));
  EXPECT_EQ(slurp(dir / ("notes.txt.tmp." + dead)), "user data");
  EXPECT_TRUE(fs::exists(dir / ("train.csv.tmp." + std::to_string(::getpid()))));
  fs::remove_all(dir);
}

TEST(OutputFiles, AStaleTemporaryIsOneOfADeadProcess) {
  EXPECT_TRUE(is_stale_temp(std::string("candidate_25.bin.tmp.") + kDeadPid));
  EXPECT_FALSE(is_stale_temp("candidate_25.bin.tmp." + std::to_string(::getpid())));  // a live writer
  EXPECT_FALSE(is_stale_temp("candidate_25.bin"));
  EXPECT_FALSE(is_stale_temp("notes.tmp.x12"));
}

TEST(OutputFiles, ATemporaryNamesTheFileItStandsFor) {
  EXPECT_EQ(temp_file_target("candidate_25.bin.tmp.4711"), "candidate_25.bin");
  EXPECT_EQ(temp_file_target("a.tmp.b.csv.tmp.12"), "a.tmp.b.csv");  // the last marker counts
  EXPECT_EQ(temp_file_target("candidate_25.bin"), "");
  EXPECT_EQ(temp_file_target("notes.tmp.x12"), "");  // not a pid: a user's file
  EXPECT_EQ(temp_file_target("notes.tmp."), "");
}
