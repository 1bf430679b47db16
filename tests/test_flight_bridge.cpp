// Observation -> flight inputs, and the shipped policy flown in-process.
#include "flight_bridge.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "sim/error.hpp"

using namespace pinpoint;

namespace {
Observation observation(double t, bool with_frame) {
  Observation o;
  o.t_s = t;
  o.altimeter = {3300.123456789, -25.5, true};
  if (with_frame) {
    o.camera.size = flight::kImageSize;
    o.camera.t_s = t;
    o.camera.pixels.resize(flight::kImagePixels);
    for (int i = 0; i < flight::kImagePixels; ++i) o.camera.pixels[static_cast<size_t>(i)] = 0.2f + 0.5f * static_cast<float>(i % 7) / 7.0f;
  }
  return o;
}
}  // namespace

TEST(FlightBridge, ConvertsUnitsTimesAndFrames) {
  flight::link::SensorMsg m{};
  int64_t t_us = 0;
  observation_to_sensor(observation(12.4, true), m, &t_us);
  EXPECT_EQ(t_us, 12400000);
  EXPECT_EQ(m.frame_t_us, 12400000);
  EXPECT_TRUE(m.frame_present);
  EXPECT_EQ(m.altitude_m, static_cast<float>(3300.123456789));
  EXPECT_EQ(m.vertical_velocity_mps, -25.5f);
  EXPECT_EQ(m.pixels[8], 0.2f + 0.5f * 1.0f / 7.0f);
  observation_to_sensor(observation(12.4, false), m, &t_us);
  EXPECT_FALSE(m.frame_present);
  // A frame of another size is not the flight module's frame.
  Observation o = observation(1.0, true);
  o.camera.size = 2 * flight::kImageSize;
  observation_to_sensor(o, m, &t_us);
  EXPECT_FALSE(m.frame_present);
}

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
