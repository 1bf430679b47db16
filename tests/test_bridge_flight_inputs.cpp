// bridge/flight_inputs: a world observation as the flight module's inputs and sensor
// message, a flight command as a world command.
#include "bridge/flight_inputs.hpp"

#include <gtest/gtest.h>

#include "sample_observations.hpp"

using namespace pinpoint;

namespace {
constexpr int kImagePixels = flight::kImagePixels;
using pinpoint::test::observation;
using pinpoint::test::sample_obs;
}  // namespace

TEST(FlightInputs, FlightInputsAreFloatCastsAndRawPixels) {
  const Observation o = sample_obs(true);
  FlightInputs fi;
  flight_inputs(o, fi);
  EXPECT_TRUE(fi.frame_present);
  EXPECT_EQ(fi.altitude_m, static_cast<float>(o.altimeter.altitude_m));
  EXPECT_EQ(fi.vz_mps, static_cast<float>(o.altimeter.vz_mps));
  for (int i = 0; i < kImagePixels; ++i) ASSERT_EQ(fi.pixels[i], o.camera.pixels[i]);
}

// The explicit choice without a camera: an all-zero image, frame_present = false.
TEST(FlightInputs, NoFrameGivesZeroImage) {
  Observation o = sample_obs(false);
  FlightInputs fi;
  for (float& p : fi.pixels) p = 0.5f;
  flight_inputs(o, fi);
  EXPECT_FALSE(fi.frame_present);
  for (float p : fi.pixels) ASSERT_EQ(p, 0.0f);
  // A frame of another size is no frame either .
  o.camera.size = 8;
  o.camera.pixels.assign(64, 0.5f);
  flight_inputs(o, fi);
  EXPECT_FALSE(fi.frame_present);
  EXPECT_EQ(fi.pixels[0], 0.0f);
}

TEST(FlightInputs, ConvertsUnitsTimesAndFrames) {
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

TEST(FlightInputs, WorldCommandIsTheFlightCommand) {
  const float t[3] = {1.5f, -2.25f, 2430.0f};
  EXPECT_EQ(world_command(t), Vec3(1.5, -2.25, 2430.0));
}
