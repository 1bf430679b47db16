#include "sim/results_io.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "sim/error.hpp"

using namespace pinpoint;
namespace fs = std::filesystem;

TEST(ResultsIo, AtomicWriteReplacesWholeAndLeavesNoTemporary) {
  const fs::path dir = fs::temp_directory_path() / "pinpoint_results_io";
  fs::remove_all(dir);
  prepare_output_dir(dir.string());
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
    prepare_output_dir("/proc/pinpoint-cannot-be-here");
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
            "id,x,y,z,vx,vy,vz,g_scale,m0_scale,failure_axis,failure_factor,pos_err_m,vel_err_ms,fuel_kg,tf_s,success,violations");
  EXPECT_NE(csv.find("\n7,0,0,0,0,0,0,1,1,-1,1,0.5,0.25,150,40,1,none\n"), std::string::npos) << csv;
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
