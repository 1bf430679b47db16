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
    FlightPolicyGuidance g(a, nullptr, flight_config(Config{}));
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
  FlightPolicyGuidance g(FlightArith::kFloat, nullptr, flight_config(Config{}));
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
    FlightPolicyGuidance shipped(a, nullptr, flight_config(Config{})), loaded(a, w, flight_config(Config{}));
    shipped.reset(Scenario{});
    loaded.reset(Scenario{});
    for (int k = 0; k < 10; ++k) {
      EXPECT_EQ(shipped.command_n(observation(0.2 * k, true)), loaded.command_n(observation(0.2 * k, true)));
    }
  }
}

TEST(FlightBridge, BadWeightBlobsAreClearErrors) {
  const std::string good = weight_blob_bytes(flight::shipped::kWeightsF32);
  EXPECT_NE(error_of([&] {
              parse_weight_blob(good.substr(0, 100), "w.blob");
            }).find("w.blob: not a float weight blob: 100 bytes"),
            std::string::npos);
  std::string edited = good;
  edited[offsetof(flight::WeightBlobF32, fc3) + 4] ^= 0x01;  // one weight bit
  EXPECT_NE(error_of([&] {
              parse_weight_blob(edited, "w.blob");
            }).find("w.blob: weights rejected by the flight module's init(): content hash"),
            std::string::npos);
  std::string version = good;
  version[0] = static_cast<char>(flight::kWeightFormatVersion + 1);
  EXPECT_NE(error_of([&] { parse_weight_blob(version, "w.blob"); })
                .find("format version (" + std::to_string(flight::kWeightFormatVersion + 1) + ", expected " +
                      std::to_string(flight::kWeightFormatVersion) + ")"),
            std::string::npos);
  EXPECT_NE(error_of([] { read_weight_blob("/nonexistent/w.blob"); }).find("/nonexistent/w.blob: cannot open"),
            std::string::npos);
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

// The flown policy sees only its sensors: everything privileged in the observation (the
// true state, mass, gravity) and the scenario (dispersions, the engine failure) changed,
// the commands stay the same bits.
TEST(FlightBridge, FlownPolicyIgnoresEverythingPrivileged) {
  for (FlightArith a : {FlightArith::kFloat, FlightArith::kFixed}) {
    FlightPolicyGuidance plain(a, nullptr, flight_config(Config{})), perturbed(a, nullptr, flight_config(Config{}));
    Scenario s;
    Scenario other;
    other.id = 77;
    other.r0_m = Vec3(1234, -56, 2222);
    other.v0_mps = Vec3(-90, 12, -25);
    other.g_scale = 1.04;
    other.m0_scale = 0.96;
    other.failure_axis = 2;
    other.failure_factor = 0.55;
    plain.reset(s);
    perturbed.reset(other);
    for (int k = 0; k < 40; ++k) {
      const Observation o = observation(0.2 * k, true);
      Observation p = o;
      p.truth.r_m = Vec3(-500.0 + k, 300.0, 1800.0 - 10.0 * k);
      p.truth.v_mps = Vec3(7, -8, 9);
      p.truth.m_kg = 1111.0;
      p.truth.gravity_mps2 = Vec3(0, 0, -1.9);
      EXPECT_EQ(plain.command_n(o), perturbed.command_n(p)) << "step " << k;
      EXPECT_EQ(plain.last_status(), perturbed.last_status()) << "step " << k;
    }
  }
}

// The network's state estimate (the shipped blob has its read-out) is reported as
// telemetry: its error against the truth at the last step the executive flagged it.
TEST(FlightBridge, ReportsTheErrorOfTheNetworksStateEstimate) {
  for (FlightArith a : {FlightArith::kFloat, FlightArith::kFixed}) {
    FlightPolicyGuidance g(a, nullptr, flight_config(Config{}));
    g.reset(Scenario{});
    EXPECT_FALSE(g.estimate_error().valid);
    Observation o = observation(0.0, true);
    for (int k = 0; k < 10; ++k) {
      o = observation(0.2 * k, true);
      g.command_n(o);
    }
    ASSERT_TRUE(g.last_status() & flight::kStatusEstimate);
    const NavigationError near = g.estimate_error();
    ASSERT_TRUE(near.valid);
    EXPECT_TRUE(std::isfinite(near.pos_m) && std::isfinite(near.vel_mps));
    // The same flight with the truth 100 km away: the estimate (within a few km of the
    // target) is then at least 90 km off, and the commands do not change.
    FlightPolicyGuidance far(a, nullptr, flight_config(Config{}));
    far.reset(Scenario{});
    for (int k = 0; k < 10; ++k) {
      Observation p = observation(0.2 * k, true);
      p.truth.r_m += Vec3(1e5, 0.0, 0.0);
      far.command_n(p);
    }
    EXPECT_GT(far.estimate_error().pos_m, 9e4);
    EXPECT_EQ(far.estimate_error().vel_mps, near.vel_mps);
    g.reset(Scenario{});
    EXPECT_FALSE(g.estimate_error().valid);
  }
}

// With the monitor on and no fault the policy flies the same commands as without; a
// stuck-thrust fault (the weights changed in the instance's own copy) is found by the
// scrub and the fallback takes over, recorded as the switch; reset() restores the weights.
TEST(FlightBridge, TheMonitorLeavesCleanFlightsAloneAndCatchesAnInjectedFault) {
  for (FlightArith a : {FlightArith::kFloat, FlightArith::kFixed}) {
    flight::FlightConfig on = flight_config(Config{});
    on.monitor.enabled = true;
    on.monitor.frozen_steps = 1000;  // the sample observations repeat one frame
    FlightPolicyGuidance plain(a, nullptr, flight_config(Config{}));
    FlightPolicyGuidance watched(a, nullptr, on);
    FlightPolicyGuidance faulted(a, nullptr, on, parse_flight_fault("stuck-thrust@2"));
    for (Guidance* g :
         {static_cast<Guidance*>(&plain), static_cast<Guidance*>(&watched), static_cast<Guidance*>(&faulted)})
      g->reset(Scenario{});
    for (int k = 0; k < 10; ++k) {
      const Observation o = observation(0.2 * k, true);
      const Vec3 c = plain.command_n(o);
      EXPECT_EQ(c, watched.command_n(o)) << k;
      EXPECT_EQ(c, faulted.command_n(o)) << k;  // before the onset
    }
    EXPECT_FALSE(plain.assurance_switch().monitored);
    EXPECT_TRUE(watched.assurance_switch().monitored);
    for (int k = 10; k < 200; ++k) (void)faulted.command_n(observation(0.2 * k, true));
    const AssuranceSwitch sw = faulted.assurance_switch();
    EXPECT_GT(sw.step, 10);
    EXPECT_EQ(sw.reason, "weights");
    EXPECT_TRUE(faulted.last_status() & flight::kStatusAssured);
    faulted.reset(Scenario{});
    EXPECT_EQ(faulted.assurance_switch().step, -1);
    (void)faulted.command_n(observation(0.0, true));
    EXPECT_FALSE(faulted.last_status() & flight::kFaultWeights);
  }
}
