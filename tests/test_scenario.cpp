#include "sim/scenario.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>

#include "common/error.hpp"

using namespace pinpoint;

namespace {
std::string write_temp(const std::string& text) {
  char name[] = "/tmp/pinpoint_scn_XXXXXX";
  const int fd = mkstemp(name);
  EXPECT_GE(fd, 0);
  close(fd);
  std::ofstream(name) << text;
  return name;
}
std::string error_of(const std::string& text) {
  const std::string path = write_temp(text);
  std::string msg;
  try {
    read_scenarios_csv(path);
  } catch (const InputError& e) {
    msg = e.what();
  }
  std::remove(path.c_str());
  return msg;
}
const std::string kHeader = std::string(kScenarioHeader) + "\n";
}  // namespace

TEST(Scenario, DrawsStayInsideTheSpecBoxAndFillIt) {
  const Config c;
  const auto s = sample_scenarios(c, 5, 4000);
  Vec3 rlo = Vec3::Constant(1e9), rhi = Vec3::Constant(-1e9), vlo = rlo, vhi = rhi;
  double glo = 9, ghi = 0, mlo = 9, mhi = 0;
  int failures = 0, axis_count[3] = {0, 0, 0};
  for (const auto& x : s) {
    rlo = rlo.cwiseMin(x.r0_m);
    rhi = rhi.cwiseMax(x.r0_m);
    vlo = vlo.cwiseMin(x.v0_mps);
    vhi = vhi.cwiseMax(x.v0_mps);
    glo = std::min(glo, x.g_scale);
    ghi = std::max(ghi, x.g_scale);
    mlo = std::min(mlo, x.m0_scale);
    mhi = std::max(mhi, x.m0_scale);
    if (x.failure_axis >= 0) {
      ++failures;
      ++axis_count[x.failure_axis];
      EXPECT_GE(x.failure_factor, 0.5);
      EXPECT_LT(x.failure_factor, 0.9);
    } else {
      EXPECT_EQ(x.failure_factor, 1.0);
    }
  }
  for (int i = 0; i < 3; ++i) {
    EXPECT_GE(rlo[i], c.initial.r_min_m[i]);
    EXPECT_LT(rhi[i], c.initial.r_max_m[i]);
    EXPECT_GE(vlo[i], c.initial.v_min_mps[i]);
    EXPECT_LT(vhi[i], c.initial.v_max_mps[i]);
    // filled: within 2 % of the box edges
    const double rw = c.initial.r_max_m[i] - c.initial.r_min_m[i];
    EXPECT_LT(rlo[i] - c.initial.r_min_m[i], 0.02 * rw);
    EXPECT_LT(c.initial.r_max_m[i] - rhi[i], 0.02 * rw);
    EXPECT_NEAR(axis_count[i], failures / 3.0, 0.1 * failures);
  }
  EXPECT_GE(glo, 0.95);
  EXPECT_LT(ghi, 1.05);
  EXPECT_LT(glo, 0.955);
  EXPECT_GT(ghi, 1.045);
  EXPECT_GE(mlo, 0.95);
  EXPECT_LT(mhi, 1.05);
  EXPECT_NEAR(failures, 2000, 150);
}

TEST(Scenario, SameSeedSameScenarios) {
  const Config c;
  const auto a = sample_scenarios(c, 3, 50), b = sample_scenarios(c, 3, 50), d = sample_scenarios(c, 4, 50);
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(scenario_csv_fields(a[i]), scenario_csv_fields(b[i]));
  }
  EXPECT_NE(scenario_csv_fields(a[0]), scenario_csv_fields(d[0]));
  // A prefix of a longer batch is the shorter batch.
  EXPECT_EQ(scenario_csv_fields(sample_scenarios(c, 3, 10)[9]), scenario_csv_fields(a[9]));
}

TEST(Scenario, CsvRoundTrip) {
  const Config c;
  const auto a = sample_scenarios(c, 8, 20);
  std::string text = kHeader;
  for (const auto& s : a) text += scenario_csv_fields(s) + "\n";
  const std::string path = write_temp(text);
  const auto b = read_scenarios_csv(path);
  std::remove(path.c_str());
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].r0_m, b[i].r0_m);
    EXPECT_EQ(a[i].v0_mps, b[i].v0_mps);
    EXPECT_EQ(a[i].failure_axis, b[i].failure_axis);
    EXPECT_EQ(a[i].failure_factor, b[i].failure_factor);
  }
}

TEST(Scenario, CsvErrorsNameLineColumnAndValue) {
  EXPECT_NE(error_of("id,x,y\n1,2,3\n").find(":1: header"), std::string::npos);
  EXPECT_NE(error_of(kHeader + "0,1500,0,2300,-90,0,-25,1,1,-1\n").find(":2: 10 columns, expected 11"),
            std::string::npos);
  const std::string e = error_of(kHeader + "0,1500,0,2300,-90,0,-25,1,1,-1,1\n1,1500,zero,2300,-90,0,-25,1,1,-1,1\n");
  EXPECT_NE(e.find(":3: column 'y' value 'zero' is not a number"), std::string::npos) << e;
  EXPECT_NE(error_of(kHeader + "0,1500,0,2300,-90,0,-25,1,1,3,1\n").find("failure_axis"), std::string::npos);
  EXPECT_NE(error_of(kHeader + "0,1500,0,2300,-90,0,-25,-1,1,-1,1\n").find("g_scale"), std::string::npos);
  EXPECT_NE(error_of(kHeader + "0,1500,0,-5,-90,0,-25,1,1,-1,1\n").find("'z' = -5"), std::string::npos);
  EXPECT_NE(error_of(kHeader + "0,1500,0,2300,-90,0,-25,1,1,-1,1.5\n").find("failure_factor"), std::string::npos);
  EXPECT_NE(error_of(kHeader).find("no scenario rows"), std::string::npos);
  EXPECT_NE(error_of("").find("empty file"), std::string::npos);
  try {
    read_scenarios_csv("/nonexistent.csv");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent.csv"), std::string::npos);
  }
}
