#include "sim/results_io.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <unistd.h>

#include "common/error.hpp"

using namespace pinpoint;
namespace fs = std::filesystem;

TEST(ResultsIo, AtomicWriteReplacesWholeAndLeavesNoTemporary) {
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

TEST(ResultsIo, UnwritableFolderIsAClearError) {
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

TEST(ResultsIo, EpisodesCsvHasTheDocumentedColumns) {
  EpisodeRecord r;
  r.scenario.id = 7;
  r.pos_err_m = 0.5;
  r.vel_err_mps = 0.25;
  r.fuel_kg = 150;
  r.tf_s = 40;
  r.success = true;
  const std::string csv = episodes_csv({r});
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "id,x,y,z,vx,vy,vz,g_scale,m0_scale,failure_axis,failure_factor,pos_err_m,vel_err_ms,fuel_kg,tf_s,success,"
            "violations,"
            "fuel_opt_kg,fuel_ratio,optimal");
  // Without an optimum its three columns are empty; with one, fuel / optimum.
  EXPECT_NE(csv.find("\n7,0,0,0,0,0,0,1,1,-1,1,0.5,0.25,150,40,1,none,,,\n"), std::string::npos) << csv;
  r.fuel_opt_kg = 120;
  r.optimal_status = "optimal";
  const std::string with = episodes_csv({r});
  EXPECT_NE(with.find(",150,40,1,none,120,1.25,optimal\n"), std::string::npos) << with;
}

// A guidance flying a navigation estimate appends its error at touchdown.
TEST(ResultsIo, EpisodesCsvAppendsTheNavigationErrorWhenThereIsOne) {
  EpisodeRecord r;
  r.scenario.id = 3;
  r.nav_pos_err_m = 1.5;
  r.nav_vel_err_mps = 0.125;
  const std::string csv = episodes_csv({r});
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "id,x,y,z,vx,vy,vz,g_scale,m0_scale,failure_axis,failure_factor,pos_err_m,vel_err_ms,fuel_kg,tf_s,success,"
            "violations,"
            "fuel_opt_kg,fuel_ratio,optimal,nav_pos_err_m,nav_vel_err_mps");
  EXPECT_NE(csv.find(",none,,,,1.5,0.125\n"), std::string::npos) << csv;
}

TEST(ResultsIo, SummaryJsonCarriesTheStatistics) {
  Summary s;
  s.episodes = 3;
  s.pos_err_m = {1.0, 0.5, 2.0};
  s.success_rate = 2.0 / 3.0;
  const auto j = nlohmann::json::parse(summary_json(s, "zemzev", 5));
  EXPECT_EQ(j["episodes"], 3);
  EXPECT_EQ(j["pos_err_m"]["max"], 2.0);
  EXPECT_EQ(j["seed"], 5);
  EXPECT_DOUBLE_EQ(j["success_rate"].get<double>(), 2.0 / 3.0);
}

TEST(ResultsIo, TrajectoryCsvRoundTripsAndBadRowsAreNamed) {
  const fs::path dir = fs::temp_directory_path() / "pinpoint_traj_io";
  fs::remove_all(dir);
  ensure_writable_dir(dir.string());
  std::vector<TrajectoryRow> rows = {{0.0, Vec3(1800, -20.5, 2300), Vec3(-90, 1, -25), 1500, Vec3(10, 20, 30),
                                      Vec3(10, 20, 30), -0.5, 3300.25, -25.125},
                                     {0.2, Vec3(1782, -20.3, 2295), Vec3(-89.5, 1, -25.2), 1499.8, Vec3::Zero(),
                                      Vec3::Zero(), 0.0, std::nan(""), std::nan("")}};
  const std::string path = (dir / "t.csv").string();
  write_file_atomic(path, trajectory_csv(rows));
  const auto back = read_trajectory_csv(path);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].r_m, rows[0].r_m);
  EXPECT_EQ(back[0].vz_meas_mps, -25.125);
  EXPECT_EQ(back[1].m_kg, 1499.8);
  EXPECT_TRUE(std::isnan(back[1].alt_meas_m));
  write_file_atomic(path, std::string(kTrajectoryHeader) + "\n0,1,2,3,4,5,6,7,8,9,10,11,12,13,14,15,oops\n");
  try {
    read_trajectory_csv(path);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("t.csv:2: column 'vz_meas_mps' value 'oops' is not a number"),
              std::string::npos)
        << e.what();
  }
  write_file_atomic(path, "a,b\n1,2\n");
  EXPECT_THROW(read_trajectory_csv(path), InputError);
  fs::remove_all(dir);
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

TEST(ResultsIo, ReplacingARunFolderRefusesWhatTheUserPutThere) {
  const fs::path top = fs::temp_directory_path() / "pinpoint_user_files";
  fs::remove_all(top);
  const fs::path out = top / "run";
  // An earlier run, replaced: its own files (and their temporaries) go.
  for (const char* f : {"episodes.csv", "summary.json", "config.toml", "run.json", "episodes.csv.tmp.999999999",
                        "trajectories/episode_3.csv", "frames/episode_0/frame_12.png", "cells/4/episodes.csv"}) {
    put(out / f, "run");
  }
  EXPECT_EQ(refusal(out), "");
  EXPECT_FALSE(fs::exists(out / "episodes.csv"));
  EXPECT_FALSE(fs::exists(out / "cells"));
  // Anything else in it is refused, and stays.
  const char* const user[] = {".git/HEAD",
                              ".env",
                              "notes.txt",
                              "trajectories/notes.txt",
                              "frames/episode_0/mine.png",
                              "cells/4/README",
                              "campaign_1/notes.md",
                              "episodes.csv.bak",
                              "episode_3.csv"};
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

TEST(ResultsIo, ThePartOfTheParentThatLooksLikeOursIsLeftAlone) {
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

TEST(ResultsIo, StaleTemporariesAreRemovedOnlyForTheNamesGiven) {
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
