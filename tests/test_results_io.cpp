#include "sim/results_io.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <unistd.h>

#include "common/error.hpp"
#include "common/output_files.hpp"

using namespace pinpoint;
namespace fs = std::filesystem;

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

// A guidance reporting a state estimate (the flight network's read-out) appends its error.
TEST(ResultsIo, EpisodesCsvAppendsTheEstimateErrorWhenThereIsOne) {
  EpisodeRecord r;
  r.scenario.id = 3;
  r.est_pos_err_m = 4.5;
  r.est_vel_err_mps = 0.25;
  const std::string csv = episodes_csv({r});
  EXPECT_EQ(csv.substr(csv.find(",optimal"), csv.find('\n') - csv.find(",optimal")),
            ",optimal,est_pos_err_m,est_vel_err_mps");
  EXPECT_NE(csv.find(",none,,,,4.5,0.25\n"), std::string::npos) << csv;
  EpisodeRecord without;  // a record of the same run without an estimate: empty cells
  const std::string two = episodes_csv({r, without});
  EXPECT_NE(two.find(",none,,,,nan,nan\n"), std::string::npos) << two;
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
