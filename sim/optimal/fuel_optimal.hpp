// The fuel-optimal powered descent of one scenario: the reference every guidance's fuel is
// measured against, and the planner of the adaptive guidance (adaptive_guidance.hpp).
//
// Problem (spec §1, §9.1, §9.2): 3-DOF point mass, r'' = g + T/m, m' = -||T|| / ve, from
// (r0, v0, m0) to (r_f, v_f) at a free final time tf <= max_time, maximising the final
// mass, subject to ||T|| <= Tmax (and >= Tmin), |T_i| <= cap_i per axis (the engine
// failure), the glide slope z >= tan(gamma) ||r_xy|| and m >= m_dry.
//
// Lossless convexification (Acikmese & Ploen 2007; Blackmore, Acikmese & Scharf 2010):
// with u = T/m, sigma >= ||u|| (the slack of the thrust norm) and z = ln m the dynamics are
// linear, r'' = g + u, z' = -sigma / ve; with Tmin = 0 the relaxation ||u|| <= sigma is
// exact at the optimum (a smaller sigma is always feasible and better). The thrust bounds
// Tmax e^-z (and the per-axis caps) are replaced by their tangent at a reference z-hat,
// which lies below e^-z, so every solution is feasible for the true bound; the first pass
// takes z-hat from the lowest possible mass, each further pass from the previous solution,
// at which the tangent touches the true bound (the fixed point satisfies the exact
// problem's conditions). Tmin > 0 takes the quadratic lower bound of the same papers.
//
// Discretisation: N equal intervals of h = tf / N, u and sigma held over each (zero-order
// hold, as the simulator holds a guidance command), r and v integrated exactly for it, z
// exactly. The glide slope is imposed at every interior node (the simulator checks it
// only above 20 m: a slightly stricter problem). Free final
// time: the terminal state is elastic (an exact L1 penalty on the miss, so every final
// time has an answer and the search sees a continuous function); a scan of tf over
// [tf_min, max_time] with search_nodes intervals, a golden section on the best bracket,
// a golden section with `nodes` intervals within one coarse interval of it, and the final
// solve there. A miss above 1 mm (or 1 mm/s) at the best tf means infeasible.
//
// Solved as a linear program by GLPK's simplex (Debian's libglpk-dev): the two cones
// (||u|| <= sigma and the glide slope) by cutting planes, added where the solution
// violates them until the thrust norm exceeds sigma by under 2e-4 (relative) and the glide
// slope is kept to 1 mm, so the cone problem is solved to that accuracy (the fuel to
// 0.02 %). (An interior-point NLP solver, Ipopt,
// was tried first: on this LP-like, degenerate problem it needed hundreds of iterations
// near the feasibility boundary of tf.)
#pragma once
#include <string>
#include <vector>

#include "sim/config.hpp"
#include "sim/scenario.hpp"
#include "sim/vec.hpp"

namespace pinpoint {

struct DescentProblem {
  Vec3 r0_m = Vec3::Zero();
  Vec3 v0_mps = Vec3::Zero();
  double m0_kg = 1500.0;
  Vec3 rf_m = Vec3::Zero();
  Vec3 vf_mps{0.0, 0.0, -1.0};
  Vec3 gravity_mps2{0.0, 0.0, -1.62};
  double tmax_n = 6000.0;
  double tmin_n = 0.0;
  double exhaust_velocity_mps = 225.0 * 9.80665;
  double dry_mass_kg = 1000.0;
  Vec3 axis_cap_n{1e30, 1e30, 1e30};  // |T_i| <= axis_cap_n[i] (>= tmax_n: no cap)
  double glide_slope_deg = 10.0;      // <= 0: none
  double max_time_s = 200.0;
};

// The scenario's problem: its initial state, gravity, mass and failure (the true ones:
// this is the reference that knows the failure), the configuration's vehicle and target.
DescentProblem descent_problem(const Config& config, const Scenario& scenario);

struct OptimalOptions {
  int nodes = 50;             // intervals of the final solve
  int search_nodes = 20;      // intervals of the final-time search
  double tf_min_s = 5.0;      // lower end of the tf scan
  double scan_step_s = 20.0;  // tf scan spacing
  double tf_tol_s = 0.1;      // golden-section bracket width at the end
  bool refine_tf = true;      // the last golden section on the final grid (else the coarse tf)
  int passes = 2;             // linearisations of the thrust bound (>= 1)
};

enum class OptimalStatus { kOptimal, kInfeasible, kSolverFailure };
const char* optimal_status_name(OptimalStatus s);

struct OptimalTrajectory {
  OptimalStatus status = OptimalStatus::kSolverFailure;
  std::string message;  // why not optimal (empty when optimal)
  double tf_s = 0.0;
  double h_s = 0.0;      // interval length
  double fuel_kg = 0.0;  // m0 - m(tf)
  int nodes = 0;         // N intervals
  int solves = 0;        // linear programs solved (with their cut rounds)
  // The terminal miss of the trajectory (0 to 1 mm when optimal; the closest approach
  // when infeasible: the terminal state is elastic with an exact penalty), and the
  // penalised objective -ln m(tf) + 0.1 (|r_N - r_f|_1 + |v_N - v_f|_1) the tf search ranks.
  double miss_pos_m = 0.0, miss_vel_mps = 0.0, objective = 0.0;
  std::vector<Vec3> r_m, v_mps;  // N + 1 nodes
  std::vector<double> m_kg;      // N + 1 nodes
  std::vector<Vec3> accel_mps2;  // N intervals: u = T / m held over the interval
  std::vector<double> sigma_mps2;
  bool ok() const { return status == OptimalStatus::kOptimal; }
  // The thrust to hold over interval k for the simulator (constant T over the interval):
  // u_k times the mass at the interval's middle.
  Vec3 thrust_n(int k, double exhaust_velocity_mps) const;
};

// The optimum for a fixed final time with N intervals.
OptimalTrajectory solve_fixed_time(const DescentProblem& p, double tf_s, int nodes, const OptimalOptions& o = {});
// The optimum over the final time (free tf).
OptimalTrajectory solve_fuel_optimal(const DescentProblem& p, const OptimalOptions& o = {});

}  // namespace pinpoint
