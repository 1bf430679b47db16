// sim/record_wire: episode records survive the bytes between ranks bit for bit, and a
// gather over one process is the identity.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "sim/record_wire.hpp"
#include "sim/results_io.hpp"

namespace pinpoint {
namespace {

EpisodeRecord sample(int64_t id) {
  EpisodeRecord r;
  r.scenario.id = id;
  r.scenario.r0_m = Vec3(1.5, -2.25, 1500.0 + static_cast<double>(id));
  r.scenario.v0_mps = Vec3(0.1, 0.2, -30.0);
  r.scenario.g_scale = 1.03;
  r.scenario.m0_scale = 0.97;
  r.scenario.failure_axis = 2;
  r.scenario.failure_factor = 0.6;
  r.crossed = true;
  r.r_f_m = Vec3(0.3, -0.4, 0.0);
  r.v_f_mps = Vec3(0.01, 0.02, -1.9);
  r.pos_err_m = 0.5;
  r.vel_err_mps = 0.1 / 3.0;
  r.fuel_kg = 123.456;
  r.tf_s = 42.125;
  r.success = id % 2 == 0;
  r.violations = kViolationGlideSlope | kViolationTimeout;
  r.total_reward = -17.0 / 7.0;
  r.steps = 421;
  r.fuel_opt_kg = id == 1 ? std::nan("") : 100.0;
  r.optimal_status = id == 1 ? "" : "optimal";
  r.nav_pos_err_m = 2.5;
  r.est_pos_err_m = id == 7 ? std::nan("") : 3.0 / 7.0;
  r.est_vel_err_mps = 0.1 * static_cast<double>(id);
  return r;
}

TEST(RecordWire, RoundTripKeepsEveryBit) {
  const std::vector<EpisodeRecord> in = {sample(0), sample(1), sample(7)};
  std::vector<EpisodeRecord> out;
  unpack_records(pack_records(in), out);
  ASSERT_EQ(out.size(), in.size());
  // episodes.csv writes every field at round-trip precision: same text, same bits.
  EXPECT_EQ(episodes_csv(out), episodes_csv(in));
  for (size_t i = 0; i < in.size(); ++i) {
    EXPECT_EQ(std::memcmp(&out[i].scenario, &in[i].scenario, sizeof(Scenario)), 0);
    EXPECT_EQ(out[i].optimal_status, in[i].optimal_status);
    EXPECT_EQ(std::isnan(out[i].fuel_opt_kg), std::isnan(in[i].fuel_opt_kg));
    EXPECT_TRUE(std::isnan(out[i].nav_vel_err_mps));
    EXPECT_EQ(std::isnan(out[i].est_pos_err_m), std::isnan(in[i].est_pos_err_m));
    EXPECT_EQ(out[i].est_vel_err_mps, in[i].est_vel_err_mps);
    EXPECT_EQ(out[i].steps, in[i].steps);
    EXPECT_EQ(out[i].violations, in[i].violations);
  }
}

TEST(RecordWire, AppendsAndRefusesDamagedBytes) {
  std::vector<EpisodeRecord> out = {sample(3)};
  unpack_records(pack_records({}), out);
  EXPECT_EQ(out.size(), 1u);
  const std::string bytes = pack_records({sample(4)});
  EXPECT_THROW(unpack_records(bytes.substr(0, bytes.size() - 1), out), std::runtime_error);
  EXPECT_THROW(unpack_records(bytes + "x", out), std::runtime_error);
}

TEST(RecordWire, GatherOverOneProcessIsTheIdentity) {
  SingleProcess one;
  const std::vector<EpisodeRecord> in = {sample(0), sample(1)};
  EXPECT_EQ(episodes_csv(gather_records(one, in)), episodes_csv(in));
}

}  // namespace
}  // namespace pinpoint
