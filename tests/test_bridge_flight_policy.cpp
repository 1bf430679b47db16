// bridge/flight_policy: the shipped policy flown in-process, weight blob files.
#include "bridge/flight_policy.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <string>

#include "bridge/flight_config.hpp"
#include "generated/shipped_weights.hpp"
#include "sample_observations.hpp"
#include "common/error.hpp"

using namespace pinpoint;

using pinpoint::test::observation;

TEST(FlightBridge, PolicyIsDeterministicAndResetClearsItsMemory) {
  for (FlightArith a : {FlightArith::kFloat, FlightArith::kFixed}) {
    FlightPolicyGuidance g(a);
    Scenario s;
    std::vector<Vec3> first, second;
    g.reset(s);
    for (int k = 0; k < 30; ++k) first.push_back(g.command_n(observation(0.2 * k, true)));
    g.reset(s);
    for (int k = 0; k < 30; ++k) second.push_back(g.command_n(observation(0.2 * k, true)));
    for (int k = 0; k < 30; ++k) {
      EXPECT_EQ(first[k], second[k]) << "step " << k;
      EXPECT_LE(first[k].norm(), 6000.0 + 1e-3);
    }
    EXPECT_TRUE(g.last_status() & flight::kStatusInferred);
  }
}

TEST(FlightBridge, MissingFrameGivesTheSafeResponse) {
  FlightPolicyGuidance g(FlightArith::kFloat);
  g.reset(Scenario{});
  const Vec3 c = g.command_n(observation(0.0, false));
  EXPECT_TRUE(g.last_status() & flight::kFaultFrameMissing);
  EXPECT_FALSE(g.last_status() & flight::kStatusInferred);
  EXPECT_TRUE(c.allFinite());
}

TEST(FlightBridge, UnknownArithmeticIsAClearError) {
  EXPECT_THROW(parse_flight_arith("double"), InputError);
  EXPECT_EQ(parse_flight_arith("fixed"), FlightArith::kFixed);
}

namespace {
std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

// A weight blob file (pinpoint export --blob) flies like the header it came from, in float
// and (quantised by the flight module's quantise_blob) in fixed point.
TEST(FlightBridge, WeightBlobBytesRoundTripAndFlyLikeTheHeader) {
  const std::string bytes = weight_blob_bytes(flight::shipped::kWeightsF32);
  ASSERT_EQ(bytes.size(), sizeof(flight::WeightBlobF32));
  const auto w = parse_weight_blob(bytes, "blob");
  EXPECT_EQ(w->f32->content_hash, flight::shipped::kWeightsF32.content_hash);
  EXPECT_EQ(w->q15->content_hash, flight::shipped::kWeightsQ15.content_hash);
  for (FlightArith a : {FlightArith::kFloat, FlightArith::kFixed}) {
    FlightPolicyGuidance shipped(a), loaded(a, w);
    shipped.reset(Scenario{});
    loaded.reset(Scenario{});
    for (int k = 0; k < 10; ++k) {
      EXPECT_EQ(shipped.command_n(observation(0.2 * k, true)), loaded.command_n(observation(0.2 * k, true)));
    }
  }
}

TEST(FlightBridge, BadWeightBlobsAreClearErrors) {
  const std::string good = weight_blob_bytes(flight::shipped::kWeightsF32);
  EXPECT_NE(error_of([&] { parse_weight_blob(good.substr(0, 100), "w.blob"); }).find("w.blob: not a float weight blob: 100 bytes"),
            std::string::npos);
  std::string edited = good;
  edited[offsetof(flight::WeightBlobF32, fc3) + 4] ^= 0x01;  // one weight bit
  EXPECT_NE(error_of([&] { parse_weight_blob(edited, "w.blob"); }).find("w.blob: weights rejected by the flight module's init(): content hash"),
            std::string::npos);
  std::string version = good;
  version[0] = 7;
  EXPECT_NE(error_of([&] { parse_weight_blob(version, "w.blob"); }).find("format version (7, expected 2)"), std::string::npos);
  EXPECT_NE(error_of([] { read_weight_blob("/nonexistent/w.blob"); }).find("/nonexistent/w.blob: cannot open"), std::string::npos);
}

// The executive flies the world's configuration: a 3000 N vehicle gets at most 3000 N
// (before, the default 6000 N was commanded and the simulator clipped it).
TEST(FlightBridge, FliesTheWorldsThrustLimit) {
  Config world;
  world.vehicle.tmax_n = 3000.0;
  for (FlightArith a : {FlightArith::kFloat, FlightArith::kFixed}) {
    FlightPolicyGuidance g(a, nullptr, flight_config(world));
    g.reset(Scenario{});
    double largest = 0.0;
    for (int k = 0; k < 30; ++k) largest = std::max(largest, g.command_n(observation(0.2 * k, true)).norm());
    EXPECT_LE(largest, 3000.0);
    EXPECT_GT(largest, 0.0);
  }
}
