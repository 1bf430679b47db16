#include "sim/optimal/optimal_io.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "common/error.hpp"
#include "sim/results_io.hpp"

using namespace pinpoint;

namespace {
std::string write_temp(const std::string& name, const std::string& text) {
  const auto p = std::filesystem::temp_directory_path() / ("pinpoint_test_optimal_io_" + name);
  std::ofstream(p) << text;
  return p.string();
}
}  // namespace

TEST(OptimalIo, BatchDoesNotDependOnThreadsAndRoundTrips) {
  Config c;
  std::vector<Scenario> sc = sample_scenarios(c, 3, 2);
  sc[1].failure_axis = 2;
  sc[1].failure_factor = 0.6;
  const auto one = solve_scenarios(c, sc, OptimalOptions{}, 1);
  const auto two = solve_scenarios(c, sc, OptimalOptions{}, 2);
  const std::string csv = optimal_csv(sc, one);
  EXPECT_EQ(csv, optimal_csv(sc, two));
  const auto rows = read_optimal_csv(write_temp("ok.csv", csv));
  ASSERT_EQ(rows.size(), 2u);
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(rows[i].id, sc[i].id);
    EXPECT_EQ(rows[i].status, OptimalStatus::kOptimal);
    EXPECT_DOUBLE_EQ(rows[i].fuel_kg, one[i].fuel_kg);
  }
  EXPECT_GT(rows[1].fuel_kg, 0.0);
  // Into the episodes' columns, matched by id whatever the order.
  std::vector<EpisodeRecord> rec(2);
  rec[0].scenario = sc[1];
  rec[1].scenario = sc[0];
  rec[0].fuel_kg = 1.2 * one[1].fuel_kg;
  attach_optimum(rec, rows, "ok.csv");
  EXPECT_DOUBLE_EQ(rec[0].fuel_opt_kg, one[1].fuel_kg);
  EXPECT_EQ(rec[1].optimal_status, "optimal");
  EXPECT_NE(episodes_csv(rec).find(",1.2,optimal"), std::string::npos) << episodes_csv(rec);
}

TEST(OptimalIo, InfeasibleScenarioKeepsItsRowAndAnEmptyFuel) {
  Config c;
  Scenario s;
  s.r0_m = Vec3(0, 0, 200);
  s.v0_mps = Vec3(0, 0, -80);
  const auto opt = solve_scenarios(c, {s}, OptimalOptions{}, 1);
  ASSERT_EQ(opt[0].status, OptimalStatus::kInfeasible);
  const std::string csv = optimal_csv({s}, opt);
  EXPECT_NE(csv.find(",infeasible,,"), std::string::npos) << csv;
  const auto rows = read_optimal_csv(write_temp("inf.csv", csv));
  EXPECT_TRUE(std::isnan(rows[0].fuel_kg));
  std::vector<EpisodeRecord> rec(1);
  rec[0].scenario = s;
  attach_optimum(rec, rows, "inf.csv");
  EXPECT_NE(episodes_csv(rec).find(",,,infeasible"), std::string::npos) << episodes_csv(rec);
}

TEST(OptimalIo, BadFilesAreRefusedWithFileLineAndColumn) {
  const std::string head = std::string(kOptimalHeader) + "\n";
  auto expect_error = [](const std::string& path, const std::string& part) {
    try {
      read_optimal_csv(path);
      ADD_FAILURE() << "accepted " << path;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  expect_error(write_temp("hdr.csv", "id,x\n1,2\n"), "hdr.csv:1: not an optimal.csv");
  expect_error(write_temp("status.csv", head + "0,1,2,3,4,5,6,1,1,-1,1,great,100,50,0,0,3,\n"),
               "status.csv:2: column 'status' value 'great'");
  expect_error(write_temp("fuel.csv", head + "0,1,2,3,4,5,6,1,1,-1,1,optimal,x,50,0,0,3,\n"),
               "fuel.csv:2: column 'fuel_opt_kg' value 'x'");
  expect_error(write_temp("cols.csv", head + "0,1,2\n"), "cols.csv:2: 3 columns");
  std::vector<EpisodeRecord> rec(1);
  rec[0].scenario.id = 7;
  try {
    attach_optimum(rec, std::vector<OptimalRow>{OptimalRow{}}, "x.csv");
    ADD_FAILURE() << "attached an optimum of another scenario";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("x.csv: no optimum for scenario id 7"), std::string::npos) << e.what();
  }
}
