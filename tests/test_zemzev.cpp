#include "sim/zemzev.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "sim/environment.hpp"
#include "sim/monte_carlo.hpp"

using namespace pinpoint;

namespace {
// Energy cost-to-go of the ZEM/ZEV solution for a fixed t_go (1/2 integral |a|^2).
double energy_cost(const Vec3& r, const Vec3& v, const Vec3& g, double t, const ZemZevParams& p) {
  const Vec3 zem = p.r_f_m - (r + v * t + 0.5 * g * t * t);
  const Vec3 zev = p.v_f_mps - (v + g * t);
  return 6 * zem.squaredNorm() / (t * t * t) - 6 * zem.dot(zev) / (t * t) + 2 * zev.squaredNorm() / t;
}
}  // namespace

TEST(ZemZev, TimeToGoIsAStationaryPointOfTheEnergyCost) {
  ZemZevParams p;
  const Vec3 g(0, 0, -1.62);
  const Vec3 cases[][2] = {{Vec3(1800, 100, 2300), Vec3(-90, 10, -25)},
                           {Vec3(1500, -250, 2200), Vec3(-100, 30, -30)},
                           {Vec3(50, 5, 100), Vec3(-5, 0, -8)}};
  for (const auto& c : cases) {
    const double t = zemzev_time_to_go(c[0], c[1], g, p);
    ASSERT_GT(t, 0);
    const double h = 1e-4 * t;
    const double dj = (energy_cost(c[0], c[1], g, t + h, p) - energy_cost(c[0], c[1], g, t - h, p)) / (2 * h);
    const double scale = energy_cost(c[0], c[1], g, t, p) / t;
    EXPECT_LT(std::abs(dj), 1e-6 * scale) << "t_go " << t;
    // And it is a minimum: the cost rises on both sides.
    EXPECT_LT(energy_cost(c[0], c[1], g, t, p), energy_cost(c[0], c[1], g, 0.9 * t, p));
    EXPECT_LT(energy_cost(c[0], c[1], g, t, p), energy_cost(c[0], c[1], g, 1.1 * t, p));
  }
}

TEST(ZemZev, AccelerationCompensatesGravityOnTheTargetPath) {
  // On the target state with the target velocity, a constant-velocity fall needs -g exactly
  // when ZEM and ZEV vanish apart from gravity.
  ZemZevParams p;
  p.v_f_mps = Vec3(0, 0, -1);
  const Vec3 g(0, 0, -1.62);
  const double t = 10;
  const Vec3 r(0, 0, 10), v(0, 0, -1);
  const Vec3 a = zemzev_acceleration(r, v, g, t, p);
  EXPECT_NEAR((a + g).norm(), 0.0, 1e-12);
}

TEST(ZemZev, LandsOneNominalEpisodeOnTarget) {
  Config c;
  Environment env(c, flat_surface(c), default_sensors(c));
  ZemZevGuidance guidance(zemzev_params(c));
  Scenario s;
  s.r0_m = Vec3(1750, 0, 2350);
  s.v0_mps = Vec3(-90, 0, -25);
  const EpisodeRecord r = fly_episode(env, guidance, s, 1);
  EXPECT_TRUE(r.crossed);
  EXPECT_EQ(r.violations, kViolationNone);
  EXPECT_LT(r.pos_err_m, 1.0);
  EXPECT_LT(r.vel_err_mps, 0.5);
  EXPECT_GT(r.fuel_kg, 50);
  EXPECT_LT(r.fuel_kg, 400);
}

namespace {
Scenario hard_vertical_failure() {  // as test_adaptive_guidance: ZEM/ZEV misses it
  Scenario s;
  s.r0_m = Vec3(1900, -200, 2450);
  s.v0_mps = Vec3(-95, 20, -28);
  s.failure_axis = 2;
  s.failure_factor = 0.55;
  return s;
}
}  // namespace

// Informed and revealed ZEM/ZEV: without a failure each is ZEM/ZEV bit for bit; told a
// vertical failure, informed lands the case ZEM/ZEV misses, and every command it gives
// stays within the cap.
TEST(ZemZev, InformedAndRevealedAreZemZevWithoutAFailure) {
  Config c;
  Environment env(c, flat_surface(c), default_sensors(c));
  Scenario s = hard_vertical_failure();
  s.failure_axis = -1;
  s.failure_factor = 1.0;
  ZemZevGuidance plain(zemzev_params(c));
  const EpisodeRecord a = fly_episode(env, plain, s, 1);
  for (const ZemZevParams& p : {zemzev_params(c, true), zemzev_law_params(c, "zemzev-revealed")}) {
    ZemZevGuidance law(p);
    const EpisodeRecord b = fly_episode(env, law, s, 1);
    EXPECT_EQ(a.pos_err_m, b.pos_err_m) << (p.revealed ? "revealed" : "informed");
    EXPECT_EQ(a.vel_err_mps, b.vel_err_mps) << (p.revealed ? "revealed" : "informed");
    EXPECT_EQ(a.fuel_kg, b.fuel_kg) << (p.revealed ? "revealed" : "informed");
  }
}

TEST(ZemZev, InformedLandsAVerticalFailureWithinTheCap) {
  Config c;
  Environment env(c, flat_surface(c), default_sensors(c));
  const Scenario s = hard_vertical_failure();
  ZemZevGuidance plain(zemzev_params(c));
  EXPECT_FALSE(fly_episode(env, plain, s, 1).success) << "ZEM/ZEV landed it: not a hard case";
  ZemZevGuidance g(zemzev_params(c, true));
  g.reset(s);
  const Observation* o = &env.reset(s, 1);
  const double cap = 0.55 * c.vehicle.tmax_n;
  int over = 0, steps = 0;
  while (!env.done()) {
    const Vec3 t = g.command_n(*o);
    over += std::abs(t.z()) > cap * (1.0 + 1e-9) ? 1 : 0;
    ++steps;
    env.step(t);
    o = &env.observation();
  }
  EXPECT_TRUE(env.record().success) << env.record().pos_err_m << " m " << env.record().vel_err_mps << " m/s";
  EXPECT_LE(over, steps / 20) << "the profile should keep the failed axis within its cap";
}

// The capped time to go keeps the nominal root when its profile is within the cap, and
// otherwise gives a profile that is.
TEST(ZemZev, CappedTimeToGoKeepsTheRootWhenItFits) {
  const ZemZevParams p;
  const Vec3 g(0, 0, -1.62);
  const Vec3 r(1500, 0, 2000), v(-80, 0, -30);
  const double root = zemzev_time_to_go(r, v, g, p);
  EXPECT_EQ(zemzev_capped_time_to_go(r, v, g, 1400.0, 2, 1e9, p), root);
  EXPECT_EQ(zemzev_capped_time_to_go(r, v, g, 1400.0, -1, 0.0, p), root);
  const double capped = zemzev_capped_time_to_go(r, v, g, 1400.0, 2, 0.5 * 6000.0, p);
  const Vec3 zem = p.r_f_m - (r + v * capped + 0.5 * g * capped * capped);
  const Vec3 zev = p.v_f_mps - (v + g * capped);
  const double u0 = (6.0 * zem / (capped * capped) - 2.0 * zev / capped).z();
  const double u1 = (-6.0 * zem / (capped * capped) + 4.0 * zev / capped).z();
  const double limit = p.cap_margin * 0.5 * 6000.0 / 1400.0;
  ASSERT_NE(capped, root) << "the nominal profile fits the cap: not a test of the search";
  EXPECT_LE(std::max(std::abs(u0), std::abs(u1)), limit + 1e-9);
}

// Revealed ZEM/ZEV acts on the failure only once the motion shows the cap: on the hard
// vertical failure it flies ZEM/ZEV's commands bit for bit until the first step after a
// period whose delivered vertical thrust reached the cap, and the informed law's after.
TEST(ZemZev, RevealedIsBlindUntilTheMotionShowsTheCap) {
  Config c;
  Environment env(c, flat_surface(c), default_sensors(c));
  const Scenario s = hard_vertical_failure();
  ZemZevGuidance plain(zemzev_params(c)), informed(zemzev_params(c, true)),
      revealed(zemzev_law_params(c, "zemzev-revealed"));
  plain.reset(s), informed.reset(s), revealed.reset(s);
  const Observation* o = &env.reset(s, 1);
  const double cap = s.failure_factor * c.vehicle.tmax_n;
  bool saturated_before = false;  // the previous period's delivered thrust sat on the cap
  int step = 0, first_informed = -1, blind_steps = 0;
  while (!env.done() && step < 2000) {
    const Vec3 a = plain.command_n(*o), b = informed.command_n(*o), t = revealed.command_n(*o);
    if (first_informed < 0 && !saturated_before) {
      EXPECT_EQ(t, a) << "step " << step << ": acted before the cap showed";
      ++blind_steps;
    }
    if (first_informed < 0 && saturated_before) first_informed = step;
    if (first_informed >= 0) {
      EXPECT_EQ(t, b) << "step " << step << ": the informed law's command once revealed";
    }
    // The delivered vertical thrust (the cap clips the command) at the reveal's share of the cap.
    saturated_before = saturated_before || std::min(std::abs(t.z()), cap) >= ZemZevParams{}.reveal_share * cap;
    env.step(t);
    o = &env.observation();
    ++step;
  }
  ASSERT_GT(first_informed, 0) << "the cap never showed: not a test of the reveal";
  EXPECT_EQ(blind_steps, first_informed);
}

// Probing: a 1 s full-thrust vertical burn opens the descent (5 steps at 5 Hz), which
// shows the vertical failure at once; it then lands the case that revealed-only misses.
TEST(ZemZev, ProbingBurnsFirstThenLandsTheHardVerticalFailure) {
  Config c;
  Environment env(c, flat_surface(c), default_sensors(c));
  const Scenario s = hard_vertical_failure();
  ZemZevGuidance revealed(zemzev_law_params(c, "zemzev-revealed"));
  EXPECT_FALSE(fly_episode(env, revealed, s, 1).success) << "revealed-only landed it: the probe is not needed";
  ZemZevGuidance g(zemzev_law_params(c, "zemzev-probing"));
  g.reset(s);
  const Observation* o = &env.reset(s, 1);
  int step = 0;
  while (!env.done()) {
    const Vec3 t = g.command_n(*o);
    if (step < 5) {
      EXPECT_EQ(t, Vec3(0.0, 0.0, c.vehicle.tmax_n)) << "step " << step;
    } else if (step == 5) {
      EXPECT_NE(t, Vec3(0.0, 0.0, c.vehicle.tmax_n));
    }
    env.step(t);
    o = &env.observation();
    ++step;
  }
  EXPECT_TRUE(env.record().success) << env.record().pos_err_m << " m " << env.record().vel_err_mps << " m/s";
}

// Lean: shorter than the energy root, within its thrust share, and cheaper over a whole
// descent; told nothing of a failure, it is the same law for a failure it cannot see.
TEST(ZemZev, LeanTimeToGoSpendsLessWithinItsThrustShare) {
  Config c;
  ZemZevParams p = zemzev_law_params(c, "zemzev-lean");
  ASSERT_GT(p.lean_share, 0.0);
  const Vec3 r(1750.0, 0.0, 2350.0), v(-90.0, 0.0, -25.0), g(0.0, 0.0, -1.62);
  const double m = 1500.0;
  const double root = zemzev_time_to_go(r, v, g, p);
  const double lean = zemzev_lean_time_to_go(r, v, g, m, -1, 0.0, p);
  EXPECT_LT(lean, 0.95 * root);
  const Vec3 u0 = zemzev_acceleration(r, v, g, lean, p);
  EXPECT_LE(u0.norm(), p.lean_share * p.tmax_n / m * (1.0 + 1e-9));
  // A failed vertical axis at half thrust bounds it: the time to go grows back.
  const double capped = zemzev_lean_time_to_go(r, v, g, m, 2, 0.5 * p.tmax_n, p);
  EXPECT_GT(capped, lean);
  Environment env(c, flat_surface(c), default_sensors(c));
  Scenario s;
  s.r0_m = r;
  s.v0_mps = v;
  ZemZevGuidance energy(zemzev_params(c)), lean_law(p);
  const EpisodeRecord a = fly_episode(env, energy, s, 1);
  const EpisodeRecord b = fly_episode(env, lean_law, s, 1);
  ASSERT_TRUE(a.success);
  EXPECT_TRUE(b.success) << b.pos_err_m << " m " << b.vel_err_mps << " m/s";
  EXPECT_LT(b.fuel_kg, a.fuel_kg - 2.0);
}

// Probing and lean together land the vertical failure that blind lean cannot.
TEST(ZemZev, ProbingLeanLandsTheHardVerticalFailure) {
  Config c;
  Environment env(c, flat_surface(c), default_sensors(c));
  const Scenario s = hard_vertical_failure();
  ZemZevGuidance blind(zemzev_law_params(c, "zemzev-lean"));
  EXPECT_FALSE(fly_episode(env, blind, s, 1).success) << "blind lean landed it: not a test of the probe";
  ZemZevGuidance g(zemzev_law_params(c, "zemzev-probing-lean"));
  const EpisodeRecord r = fly_episode(env, g, s, 1);
  EXPECT_TRUE(r.success) << r.pos_err_m << " m " << r.vel_err_mps << " m/s";
}

// The terminal hold: below 5 m the vertical command holds the target's descent rate
// whatever the height, and the crossing comes at that rate.
TEST(ZemZev, HoldDescendsTheLastMetresAtTheTargetRate) {
  Config c;
  const ZemZevParams p = zemzev_law_params(c, "zemzev-probing-lean-hold");
  ASSERT_EQ(p.hold_m, 5.0);
  const Vec3 g(0.0, 0.0, -1.62);
  const Vec3 on_rate = zemzev_hold_acceleration(Vec3(0.4, -0.2, 3.0), Vec3(0.0, 0.0, -1.0), g, p);
  EXPECT_DOUBLE_EQ(on_rate.z(), 1.62);  // the weight, nothing more
  EXPECT_DOUBLE_EQ(zemzev_hold_acceleration(Vec3(0.4, -0.2, 1.0), Vec3(0.0, 0.0, -1.0), g, p).z(), 1.62);
  EXPECT_GT(zemzev_hold_acceleration(Vec3(0.0, 0.0, 3.0), Vec3(0.0, 0.0, -2.0), g, p).z(), 1.62);  // brakes
  EXPECT_LT(on_rate.x(), 0.0);  // and flies the offset out
  EXPECT_GT(on_rate.y(), 0.0);
  Environment env(c, flat_surface(c), default_sensors(c));
  Scenario s;
  s.r0_m = Vec3(1750.0, 100.0, 2350.0);
  s.v0_mps = Vec3(-90.0, -5.0, -25.0);
  ZemZevGuidance plain(zemzev_law_params(c, "zemzev-probing-lean"));
  ZemZevGuidance hold(p);
  const EpisodeRecord a = fly_episode(env, plain, s, 1);
  const EpisodeRecord b = fly_episode(env, hold, s, 1);
  ASSERT_TRUE(a.success);
  ASSERT_TRUE(b.success);
  EXPECT_LT(b.vel_err_mps, 0.01);
  EXPECT_LT(b.pos_err_m, 0.05);
  EXPECT_GT(b.fuel_kg, a.fuel_kg);  // the hold's price: seconds near the hover thrust
}

TEST(ZemZev, LawsByName) {
  EXPECT_TRUE(is_zemzev_law("zemzev-probing"));
  EXPECT_FALSE(is_zemzev_law("zemzev-typo"));
  const Config c;
  EXPECT_TRUE(zemzev_law_params(c, "zemzev-probing").revealed);
  EXPECT_EQ(zemzev_law_params(c, "zemzev-probing").probe_s, 1.0);
  EXPECT_FALSE(zemzev_law_params(c, "zemzev-informed").revealed);
  EXPECT_TRUE(zemzev_law_params(c, "zemzev-informed").informed);
  EXPECT_TRUE(is_zemzev_law("zemzev-probing-lean"));
  EXPECT_TRUE(zemzev_law_params(c, "zemzev-probing-lean").revealed);
  EXPECT_EQ(zemzev_law_params(c, "zemzev-probing-lean").probe_s, 1.0);
  EXPECT_EQ(zemzev_law_params(c, "zemzev-lean").probe_s, 0.0);
  EXPECT_EQ(zemzev_law_params(c, "zemzev-probing").lean_share, 0.0);
  EXPECT_TRUE(is_zemzev_law("zemzev-hold"));
  EXPECT_TRUE(is_zemzev_law("zemzev-probing-lean-hold"));
  EXPECT_FALSE(is_zemzev_law("zemzev-typo-hold"));
  EXPECT_FALSE(is_zemzev_law("-hold"));
  EXPECT_EQ(zemzev_law_params(c, "zemzev-probing-lean").hold_m, 0.0);
  const ZemZevParams h = zemzev_law_params(c, "zemzev-probing-lean-hold");
  EXPECT_EQ(h.r_f_m.z(), 5.0);
  EXPECT_EQ(h.lean_share, 0.9);
  EXPECT_EQ(h.probe_s, 1.0);
}
