#include "sim/optimal/fuel_optimal.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "sim/environment.hpp"
#include "sim/monte_carlo.hpp"

using namespace pinpoint;

namespace {

DescentProblem nominal_problem() {
  DescentProblem p;
  p.r0_m = Vec3(1750, 100, 2350);
  p.v0_mps = Vec3(-90, -10, -25);
  return p;
}

// Vertical descent, Tmin = 0, free final time: the fuel optimum is a coast followed by a
// full-thrust burn that ends exactly on the target state. Returns the burn's fuel and
// the descent's duration.
std::pair<double, double> vertical_bang_bang(const DescentProblem& p) {
  const double g = -p.gravity_mps2.z(), ve = p.exhaust_velocity_mps, m0 = p.m0_kg;
  const double mdot = p.tmax_n / ve;
  const double z0 = p.r0_m.z(), v0 = p.v0_mps.z(), vf = p.vf_mps.z();
  // Height left at the end of a burn of length tb that starts after the coast that gives
  // it its start velocity; it falls as tb grows.
  auto miss = [&](double tb) {
    const double w1 = m0 - mdot * tb;
    const double dv = -g * tb + ve * std::log(m0 / w1);
    const double vs = vf - dv;        // velocity when the burn starts
    const double tc = (v0 - vs) / g;  // coast time to reach it
    const double zs = z0 + v0 * tc - 0.5 * g * tc * tc;
    const double burn = vs * tb - 0.5 * g * tb * tb + (ve / mdot) * (m0 - w1 - w1 * std::log(m0 / w1));
    return zs + burn;
  };
  double lo = 0.0, hi = 0.5 * (m0 - p.dry_mass_kg) / mdot;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (miss(mid) > 0 ? lo : hi) = mid;
  }
  const double tb = 0.5 * (lo + hi);
  const double vs = vf - (-g * tb + ve * std::log(m0 / (m0 - mdot * tb)));
  return {mdot * tb, (v0 - vs) / g + tb};
}

// Plays a plan open loop: over each guidance step of interval k, the acceleration u_k of
// the plan times the mass the plan has at the step's middle (no feedback of any kind).
class PlanPlayer final : public Guidance {
 public:
  PlanPlayer(const OptimalTrajectory& t, double ve) : t_(t), ve_(ve) {}
  void reset(const Scenario&) override {}
  Vec3 command_n(const Observation& obs) override {
    const int k = std::min(t_.nodes - 1, static_cast<int>(std::floor(obs.t_s / t_.h_s + 1e-6)));
    const auto i = static_cast<size_t>(k);
    const double t_mid = obs.t_s + 0.1 - k * t_.h_s;  // 0.2 s guidance steps
    return t_.accel_mps2[i] * (t_.m_kg[i] * std::exp(-t_.sigma_mps2[i] * t_mid / ve_));
  }

 private:
  const OptimalTrajectory& t_;
  double ve_;
};

}  // namespace

TEST(FuelOptimal, VerticalDescentMatchesTheClosedFormBangBang) {
  DescentProblem p;
  p.r0_m = Vec3(0, 0, 1500);
  p.v0_mps = Vec3(0, 0, -30);
  const auto [exact, exact_tf] = vertical_bang_bang(p);
  const OptimalTrajectory t = solve_fuel_optimal(p);
  ASSERT_TRUE(t.ok()) << t.message;
  // The discrete problem holds the control per interval, so it cannot switch mid-interval:
  // it can only need more fuel than the continuous optimum, and little more.
  EXPECT_GT(t.fuel_kg, exact * (1 - 1e-4));
  EXPECT_LT(t.fuel_kg, exact * 1.005) << "closed form " << exact << " kg";
  // Vertically the fuel grows with tf (gravity loss), so the optimum is the shortest
  // feasible descent: the coast and full-thrust burn of the closed form.
  EXPECT_NEAR(t.tf_s, exact_tf, 0.5);
  const double burn_impulse = t.fuel_kg * p.exhaust_velocity_mps;  // N s
  EXPECT_NEAR(burn_impulse / p.tmax_n, exact / (p.tmax_n / p.exhaust_velocity_mps), 0.5) << "burn time [s]";
}

TEST(FuelOptimal, ConvergesInTheNumberOfNodes) {
  const DescentProblem p = nominal_problem();
  OptimalOptions o;
  double fuel[3];
  const int nodes[3] = {25, 50, 100};
  for (int i = 0; i < 3; ++i) {
    o.nodes = nodes[i];
    const OptimalTrajectory t = solve_fuel_optimal(p, o);
    ASSERT_TRUE(t.ok()) << t.message;
    fuel[i] = t.fuel_kg;
  }
  // The default (50) agrees with twice the nodes to 0.5 %, and the error shrinks.
  EXPECT_LT(std::abs(fuel[1] - fuel[2]), 0.005 * fuel[2]) << fuel[1] << " vs " << fuel[2];
  EXPECT_LT(std::abs(fuel[1] - fuel[2]), std::abs(fuel[0] - fuel[2]));
}

TEST(FuelOptimal, RespectsTheFailedAxisCapAndCostsMoreFuel) {
  DescentProblem p = nominal_problem();
  const OptimalTrajectory free = solve_fuel_optimal(p);
  p.axis_cap_n[2] = 0.55 * p.tmax_n;
  const OptimalTrajectory capped = solve_fuel_optimal(p);
  ASSERT_TRUE(free.ok() && capped.ok()) << free.message << capped.message;
  EXPECT_GT(capped.fuel_kg, free.fuel_kg);
  for (int k = 0; k < capped.nodes; ++k) {
    const Vec3 t = capped.thrust_n(k, p.exhaust_velocity_mps);
    EXPECT_LE(std::abs(t.z()), p.axis_cap_n[2] * (1 + 1e-6)) << "interval " << k;
    EXPECT_LE(t.norm(), p.tmax_n * (1 + 1e-6)) << "interval " << k;
  }
}

TEST(FuelOptimal, ReportsAnInfeasibleScenario) {
  DescentProblem p;
  p.r0_m = Vec3(0, 0, 200);
  p.v0_mps = Vec3(0, 0, -80);  // stopping needs ~1300 m at full thrust
  const OptimalTrajectory t = solve_fuel_optimal(p);
  EXPECT_EQ(t.status, OptimalStatus::kInfeasible);
  EXPECT_NE(t.message.find("no feasible descent"), std::string::npos) << t.message;
  const OptimalTrajectory bad = solve_fixed_time(p, -1.0, 10);
  EXPECT_FALSE(bad.ok());
  EXPECT_NE(bad.message.find("must be positive"), std::string::npos) << bad.message;
}

TEST(FuelOptimal, ItsTrajectoryFlownOpenLoopReachesTheTarget) {
  Config c;
  Scenario s;
  s.r0_m = Vec3(1750, 100, 2350);
  s.v0_mps = Vec3(-90, -10, -25);
  s.failure_axis = 2;
  s.failure_factor = 0.6;
  const DescentProblem p = descent_problem(c, s);
  EXPECT_DOUBLE_EQ(p.axis_cap_n[2], 0.6 * c.vehicle.tmax_n);
  const OptimalTrajectory opt = solve_fuel_optimal(p);
  ASSERT_TRUE(opt.ok()) << opt.message;
  // 1 s intervals, five guidance steps each.
  const int n = static_cast<int>(std::round(opt.tf_s));
  const OptimalTrajectory t = solve_fixed_time(p, n, n);
  ASSERT_TRUE(t.ok()) << t.message;
  Environment env(c, flat_surface(c), default_sensors(c));
  PlanPlayer player(t, p.exhaust_velocity_mps);
  const EpisodeRecord r = fly_episode(env, player, s, 1);
  ASSERT_TRUE(r.crossed);
  EXPECT_EQ(r.violations, kViolationNone);
  // Open loop the only differences are the thrust held over 0.2 s where the plan holds
  // T / m, and the cutting planes' 2e-4 on the thrust norm: decimetres and cm/s.
  EXPECT_LT(r.pos_err_m, 0.5);
  EXPECT_LT(r.vel_err_mps, 0.05);
  EXPECT_NEAR(r.fuel_kg, t.fuel_kg, 0.01 * t.fuel_kg);
  EXPECT_NEAR(r.tf_s, t.tf_s, 0.5);
}
