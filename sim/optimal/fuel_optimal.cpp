#include "sim/optimal/fuel_optimal.hpp"

#include <glpk.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace pinpoint {

namespace {

// A number with `digits` decimals, for messages.
std::string format_fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

constexpr double kInf = 1e30;
// Weight of the terminal miss (per m and per m/s) against the final log-mass: an exact
// penalty (far above the terminal multipliers, ~1e-5 per m), so that a reachable target is
// reached exactly and an unreachable one gives the smallest miss instead of no answer.
constexpr double kMissWeight = 0.1;
constexpr double kReachedM = 1e-3;  // a miss below this (m, m/s per component) is a landing
constexpr double kConeTol = 2e-4;   // (||u|| - sigma) / max(1, ||u||) the cutting planes leave
constexpr double kGlideTol = 1e-3;  // glide-slope violation [m] left by them
constexpr int kMaxCutRounds = 60;
constexpr int kStartDirections = 26;  // thrust cuts before the first solve

// Variable layout: node k (0..N) holds r (3), v (3), z at 7k..7k+6; interval k (0..N-1)
// holds u (3), sigma at U + 4k .. U + 4k + 3 with U = 7 (N + 1); then the six elastic
// slacks of the terminal state, e >= |(r_N, v_N) - (r_f, v_f)| per component.
struct Layout {
  int N;
  int node(int k) const { return 7 * k; }
  int ctrl(int k) const { return 7 * (N + 1) + 4 * k; }
  int slack(int j) const { return 7 * (N + 1) + 4 * N + j; }
  int vars() const { return 7 * (N + 1) + 4 * N + 6; }
};

// The convexified problem as a linear program (GLPK). The two second-order cones, the
// thrust cone ||u|| <= sigma and the glide slope tan(gamma) ||r_xy|| <= r_z, are imposed by
// cutting planes: a few fixed directions at the start, then after each solve the tangent
// plane at every interval (node) that violates its cone, re-solved by the dual simplex
// from the previous basis until no violation above kConeTol / kGlideTol is left. The
// cuts are valid for the cones, so the answer converges to the cone problem's from below.
class DescentLp {
 public:
  // `warm` (may be null): a previous solution with the same N, whose thrust and glide
  // directions seed the cuts (a nearby tf needs nearly the same ones).
  DescentLp(const DescentProblem& p, double tf, int N, const std::vector<double>* warm)
      : p_(p), L_{N}, h_(tf / N), warm_(warm) {
    for (int i = 0; i < 3; ++i) {
      if (p_.axis_cap_n[i] < p_.tmax_n) capped_.push_back(i);
    }
    glide_ = p_.glide_slope_deg > 0.0;
    tan_g_ = std::tan(p_.glide_slope_deg * M_PI / 180.0);
    glp_term_out(GLP_OFF);  // the scaling report goes to stdout otherwise
    lp_ = glp_create_prob();
    build();
  }
  ~DescentLp() { glp_delete_prob(lp_); }
  DescentLp(const DescentLp&) = delete;
  DescentLp& operator=(const DescentLp&) = delete;

  std::vector<double> x;

  // Solves with the thrust bounds linearised at zhat. Returns the GLPK status text on
  // failure (empty on success); `infeasible` tells an infeasible program apart.
  std::string solve(const std::vector<double>& zhat, bool* infeasible) {
    *infeasible = false;
    set_thrust_rows(zhat);
    for (int round = 0; round < kMaxCutRounds; ++round) {
      glp_smcp parm;
      glp_init_smcp(&parm);
      parm.msg_lev = GLP_MSG_OFF;
      parm.meth = solved_ ? GLP_DUALP : GLP_PRIMAL;
      if (!solved_) {
        glp_scale_prob(lp_, GLP_SF_AUTO);
        glp_adv_basis(lp_, 0);
      }
      const int rc = glp_simplex(lp_, &parm);
      if (rc != 0) {
        solved_ = false;
        return "GLPK simplex returned " + std::to_string(rc);
      }
      const int st = glp_get_status(lp_);
      if (st == GLP_NOFEAS) {
        *infeasible = true;
        return "the glide slope or the ground cannot be kept";
      }
      if (st != GLP_OPT) return "GLPK status " + std::to_string(st);
      solved_ = true;
      x.resize(static_cast<size_t>(L_.vars()));
      for (int j = 0; j < L_.vars(); ++j) x[static_cast<size_t>(j)] = glp_get_col_prim(lp_, j + 1);
      const int added = add_violated_cuts();
      if (added == 0) return {};
    }
    return "cutting planes did not converge in " + std::to_string(kMaxCutRounds) + " rounds";
  }

 private:
  int col(int j) const { return j + 1; }

  int add_row(int type, double lo, double hi, std::initializer_list<std::pair<int, double>> terms) {
    const int r = glp_add_rows(lp_, 1);
    glp_set_row_bnds(lp_, r, type, lo, hi);
    int ind[8];
    double val[8];
    int n = 0;
    for (const auto& [j, v] : terms) {
      if (std::abs(v) < 1e-12) continue;  // direction components that are zero
      ++n;
      ind[n] = col(j);
      val[n] = v;
    }
    glp_set_mat_row(lp_, r, n, ind, val);
    return r;
  }

  void cone_cut(int k, const Vec3& d) {
    const int u = L_.ctrl(k);
    add_row(GLP_UP, 0.0, 0.0, {{u, d[0]}, {u + 1, d[1]}, {u + 2, d[2]}, {u + 3, -1.0}});
  }
  void glide_cut(int k, double dx, double dy) {
    const int n = L_.node(k);
    add_row(GLP_UP, 0.0, 0.0, {{n, tan_g_ * dx}, {n + 1, tan_g_ * dy}, {n + 2, -1.0}});
  }

  // The rows' order is the simplex's order: keep it (the same optimum, bit for bit).
  void build() {
    set_bounds_and_objective();
    add_dynamics_rows();
    add_terminal_rows();
    reserve_linearised_rows();
    add_start_cuts();
    add_warm_cuts();
  }

  void set_bounds_and_objective() {
    const int N = L_.N;
    glp_set_obj_dir(lp_, GLP_MAX);
    glp_add_cols(lp_, L_.vars());
    const double zmin = std::log(p_.dry_mass_kg), z0 = std::log(p_.m0_kg);
    const double umax = p_.tmax_n / p_.dry_mass_kg;
    for (int k = 0; k <= N; ++k) {
      for (int i = 0; i < 6; ++i) glp_set_col_bnds(lp_, col(L_.node(k) + i), GLP_FR, 0.0, 0.0);
      glp_set_col_bnds(lp_, col(L_.node(k) + 6), GLP_DB, zmin, z0);
    }
    for (int i = 0; i < 3; ++i) {
      glp_set_col_bnds(lp_, col(L_.node(0) + i), GLP_FX, p_.r0_m[i], p_.r0_m[i]);
      glp_set_col_bnds(lp_, col(L_.node(0) + 3 + i), GLP_FX, p_.v0_mps[i], p_.v0_mps[i]);
    }
    glp_set_col_bnds(lp_, col(L_.node(0) + 6), GLP_FX, z0, z0);
    for (int k = 0; k < N; ++k) {
      for (int i = 0; i < 3; ++i) glp_set_col_bnds(lp_, col(L_.ctrl(k) + i), GLP_DB, -umax, umax);
      glp_set_col_bnds(lp_, col(L_.ctrl(k) + 3), GLP_DB, 0.0, umax);
    }
    for (int j = 0; j < 6; ++j) {
      glp_set_col_bnds(lp_, col(L_.slack(j)), GLP_LO, 0.0, 0.0);
      glp_set_obj_coef(lp_, col(L_.slack(j)), -kMissWeight);
    }
    glp_set_obj_coef(lp_, col(L_.node(N) + 6), 1.0);
  }

  void add_dynamics_rows() {
    const int N = L_.N;
    const double h = h_, h2 = 0.5 * h_ * h_;
    const double alpha = 1.0 / p_.exhaust_velocity_mps;
    const Vec3& g = p_.gravity_mps2;
    for (int k = 0; k < N; ++k) {
      const int a = L_.node(k), b = L_.node(k + 1), u = L_.ctrl(k);
      for (int i = 0; i < 3; ++i) {  // v_{k+1} - v_k - h u = h g
        add_row(GLP_FX, h * g[i], h * g[i], {{b + 3 + i, 1.0}, {a + 3 + i, -1.0}, {u + i, -h}});
      }
      for (int i = 0; i < 3; ++i) {  // r_{k+1} - r_k - h v_k - h^2/2 u = h^2/2 g
        add_row(GLP_FX, h2 * g[i], h2 * g[i], {{b + i, 1.0}, {a + i, -1.0}, {a + 3 + i, -h}, {u + i, -h2}});
      }
      add_row(GLP_FX, 0.0, 0.0, {{b + 6, 1.0}, {a + 6, -1.0}, {u + 3, alpha * h}});  // z' = -alpha sigma
    }
  }

  void add_terminal_rows() {
    const int N = L_.N;
    double target[6];
    for (int i = 0; i < 3; ++i) target[i] = p_.rf_m[i], target[3 + i] = p_.vf_mps[i];
    for (int j = 0; j < 6; ++j) {  // |x_N - target| <= e
      add_row(GLP_UP, 0.0, target[j], {{L_.node(N) + j, 1.0}, {L_.slack(j), -1.0}});
      add_row(GLP_LO, target[j], 0.0, {{L_.node(N) + j, 1.0}, {L_.slack(j), 1.0}});
    }
  }

  void reserve_linearised_rows() {
    const int N = L_.N;
    // Thrust-bound rows; their coefficients are set per linearisation (set_thrust_rows).
    for (int k = 0; k < N; ++k) thrust_rows_.push_back(glp_add_rows(lp_, 1));
    for (size_t c = 0; c < capped_.size(); ++c) {
      for (int k = 0; k < 2 * N; ++k) cap_rows_.push_back(glp_add_rows(lp_, 1));
    }
    if (p_.tmin_n > 0.0) {
      for (int k = 0; k < N; ++k) tmin_rows_.push_back(glp_add_rows(lp_, 1));
    }
  }

  void add_start_cuts() {
    const int N = L_.N;
    // Starting cuts: kStartDirections directions spread evenly over the sphere (a
    // Fibonacci lattice, the axes' neighbourhoods included) for the thrust, eight for the
    // glide slope.
    for (int k = 0; k < N; ++k) {
      for (int j = 0; j < kStartDirections; ++j) {
        const double zc = 1.0 - (2.0 * j + 1.0) / kStartDirections;
        const double rc = std::sqrt(std::max(0.0, 1.0 - zc * zc));
        const double ph = j * M_PI * (3.0 - std::sqrt(5.0));
        cone_cut(k, Vec3(rc * std::cos(ph), rc * std::sin(ph), zc));
      }
    }
    if (glide_) {
      for (int k = 1; k < N; ++k) {
        for (int s = 0; s < 8; ++s) glide_cut(k, std::cos(s * M_PI / 4), std::sin(s * M_PI / 4));
      }
    }
  }

  // Cuts at the warm start's own thrust and position directions (the previous solve).
  void add_warm_cuts() {
    const int N = L_.N;
    if (warm_ != nullptr && static_cast<int>(warm_->size()) == L_.vars()) {
      for (int k = 0; k < N; ++k) {
        const double* u = warm_->data() + L_.ctrl(k);
        const Vec3 uv(u[0], u[1], u[2]);
        if (uv.norm() > 1e-9) cone_cut(k, uv / uv.norm());
      }
      for (int k = 1; glide_ && k < N; ++k) {
        const double* r = warm_->data() + L_.node(k);
        const double n = std::hypot(r[0], r[1]);
        if (n > 1e-9) glide_cut(k, r[0] / n, r[1] / n);
      }
    }
  }

  // sigma + Tmax mu z <= Tmax mu (1 + zhat), mu = exp(-zhat): the tangent of Tmax e^-z;
  // likewise +-u_i for a capped axis, and the tangent lower bound for Tmin.
  void set_thrust_rows(const std::vector<double>& zhat) {
    const int N = L_.N;
    for (int k = 0; k < N; ++k) {
      const double zk = zhat[static_cast<size_t>(k)], mu = std::exp(-zk);
      const int zc = col(L_.node(k) + 6);
      {
        const double c = p_.tmax_n * mu;
        int ind[3] = {0, col(L_.ctrl(k) + 3), zc};
        double val[3] = {0.0, 1.0, c};
        glp_set_mat_row(lp_, thrust_rows_[static_cast<size_t>(k)], 2, ind, val);
        glp_set_row_bnds(lp_, thrust_rows_[static_cast<size_t>(k)], GLP_UP, 0.0, c * (1.0 + zk));
      }
      for (size_t a = 0; a < capped_.size(); ++a) {
        const double c = p_.axis_cap_n[capped_[a]] * mu;
        for (int sgn = 0; sgn < 2; ++sgn) {
          const int r =
              cap_rows_[a * 2 * static_cast<size_t>(N) + 2 * static_cast<size_t>(k) + static_cast<size_t>(sgn)];
          int ind[3] = {0, col(L_.ctrl(k) + capped_[a]), zc};
          double val[3] = {0.0, sgn == 0 ? 1.0 : -1.0, c};
          glp_set_mat_row(lp_, r, 2, ind, val);
          glp_set_row_bnds(lp_, r, GLP_UP, 0.0, c * (1.0 + zk));
        }
      }
      if (p_.tmin_n > 0.0) {
        const double c = p_.tmin_n * mu;
        int ind[3] = {0, col(L_.ctrl(k) + 3), zc};
        double val[3] = {0.0, 1.0, c};
        glp_set_mat_row(lp_, tmin_rows_[static_cast<size_t>(k)], 2, ind, val);
        glp_set_row_bnds(lp_, tmin_rows_[static_cast<size_t>(k)], GLP_LO, c * (1.0 + zk), 0.0);
      }
    }
  }

  int add_violated_cuts() {
    int added = 0;
    const int N = L_.N;
    for (int k = 0; k < N; ++k) {
      const double* u = x.data() + L_.ctrl(k);
      const Vec3 uv(u[0], u[1], u[2]);
      const double n = uv.norm();
      if (n - u[3] > kConeTol * std::max(1.0, n) && n > 0.0) {
        cone_cut(k, uv / n);
        ++added;
      }
    }
    if (glide_) {
      for (int k = 1; k < N; ++k) {
        const double* r = x.data() + L_.node(k);
        const double n = std::hypot(r[0], r[1]);
        if (tan_g_ * n - r[2] > kGlideTol && n > 0.0) {
          glide_cut(k, r[0] / n, r[1] / n);
          ++added;
        }
      }
    }
    return added;
  }

  DescentProblem p_;
  Layout L_;
  double h_;
  const std::vector<double>* warm_;
  std::vector<int> capped_;
  bool glide_ = false;
  double tan_g_ = 0.0;
  glp_prob* lp_ = nullptr;
  bool solved_ = false;
  std::vector<int> thrust_rows_, cap_rows_, tmin_rows_;
};

}  // namespace

const char* optimal_status_name(OptimalStatus s) {
  switch (s) {
    case OptimalStatus::kOptimal:
      return "optimal";
    case OptimalStatus::kInfeasible:
      return "infeasible";
    case OptimalStatus::kSolverFailure:
      return "solver_failure";
  }
  return "?";
}

DescentProblem descent_problem(const Config& config, const Scenario& s) {
  DescentProblem p;
  p.r0_m = s.r0_m;
  p.v0_mps = s.v0_mps;
  p.m0_kg = s.m0_scale * config.vehicle.wet_mass_kg;
  p.vf_mps = config.target.v_mps;
  p.gravity_mps2 = Vec3(0.0, 0.0, -s.g_scale * config.world.gravity_mps2);
  p.tmax_n = config.vehicle.tmax_n;
  p.tmin_n = config.vehicle.tmin_n;
  p.exhaust_velocity_mps = config.vehicle.isp_s * config.vehicle.g0_mps2;
  p.dry_mass_kg = config.vehicle.dry_mass_kg;
  if (s.failure_axis >= 0) p.axis_cap_n[s.failure_axis] = s.failure_factor * config.vehicle.tmax_n;
  p.glide_slope_deg = config.episode.glide_slope_deg;
  p.max_time_s = config.episode.max_time_s;
  return p;
}

Vec3 OptimalTrajectory::thrust_n(int k, double exhaust_velocity_mps) const {
  const double m_mid =
      m_kg[static_cast<size_t>(k)] * std::exp(-0.5 * h_s * sigma_mps2[static_cast<size_t>(k)] / exhaust_velocity_mps);
  return accel_mps2[static_cast<size_t>(k)] * m_mid;
}

namespace {

// The trajectory, its fuel and its miss from the LP's solution vector x.
void unpack_solution(const DescentProblem& p, const Layout& L, const std::vector<double>& x, OptimalTrajectory& t) {
  const int nodes = L.N;
  for (int k = 0; k <= nodes; ++k) {
    const double* a = x.data() + L.node(k);
    t.r_m.emplace_back(a[0], a[1], a[2]);
    t.v_mps.emplace_back(a[3], a[4], a[5]);
    t.m_kg.push_back(std::exp(a[6]));
  }
  for (int k = 0; k < nodes; ++k) {
    const double* u = x.data() + L.ctrl(k);
    t.accel_mps2.emplace_back(u[0], u[1], u[2]);
    t.sigma_mps2.push_back(u[3]);
  }
  t.fuel_kg = p.m0_kg - t.m_kg.back();
  t.miss_pos_m = (t.r_m.back() - p.rf_m).norm();
  t.miss_vel_mps = (t.v_mps.back() - p.vf_mps).norm();
  t.objective = -std::log(t.m_kg.back()) +
                kMissWeight * ((t.r_m.back() - p.rf_m).lpNorm<1>() + (t.v_mps.back() - p.vf_mps).lpNorm<1>());
  if (t.miss_pos_m > kReachedM || t.miss_vel_mps > kReachedM) {
    t.status = OptimalStatus::kInfeasible;
    t.message = "no feasible descent in " + format_fixed(t.tf_s, 2) + " s: the closest misses the target by " +
                format_fixed(t.miss_pos_m, 3) + " m and " + format_fixed(t.miss_vel_mps, 3) + " m/s";
  } else {
    t.status = OptimalStatus::kOptimal;
  }
}

// solve_fixed_time with the cut directions seeded from *warm (a solution with the same
// intervals) and the solution left in *warm.
OptimalTrajectory solve_fixed(const DescentProblem& p, double tf_s, int nodes, const OptimalOptions& o,
                              std::vector<double>* warm) {
  OptimalTrajectory t;
  t.tf_s = tf_s;
  t.nodes = nodes;
  t.h_s = tf_s / nodes;
  if (!(tf_s > 0.0) || nodes < 2) {
    t.message = "final time and node count must be positive (tf " + std::to_string(tf_s) + " s, " +
                std::to_string(nodes) + " intervals)";
    return t;
  }
  const Layout L{nodes};
  std::vector<double> zhat(static_cast<size_t>(nodes));
  const double mdot_max = p.tmax_n / p.exhaust_velocity_mps;
  for (int k = 0; k < nodes; ++k) {
    zhat[static_cast<size_t>(k)] = std::log(std::max(p.dry_mass_kg, p.m0_kg - mdot_max * k * t.h_s));
  }
  std::vector<double> x;
  {
    // Debian's GLPK keeps its environment per thread, so solves run in parallel threads.
    DescentLp lp(p, tf_s, nodes, warm);
    for (int pass = 0; pass < std::max(1, o.passes); ++pass) {
      bool infeasible = false;
      const std::string why = lp.solve(zhat, &infeasible);
      ++t.solves;
      if (!why.empty()) {
        if (pass > 0) break;  // keep the previous (feasible, conservative) pass
        t.status = infeasible ? OptimalStatus::kInfeasible : OptimalStatus::kSolverFailure;
        t.message =
            (infeasible ? "no feasible descent in " : "solver failure in ") + format_fixed(tf_s, 2) + " s: " + why;
        return t;
      }
      x = lp.x;
      for (int k = 0; k < nodes; ++k) zhat[static_cast<size_t>(k)] = x[static_cast<size_t>(L.node(k) + 6)];
    }
  }
  if (warm != nullptr) *warm = x;
  unpack_solution(p, L, x, t);
  return t;
}

// Golden section of the penalised objective over tf in [a, b] (it is unimodal in tf:
// decreasing while the miss shrinks, then the fuel rising with the gravity loss).
struct TfSearch {
  const DescentProblem& p;
  const OptimalOptions& o;
  int solves = 0;
  std::vector<double> warm_coarse, warm_fine;
  double at(double tf, int nodes) {
    OptimalOptions one = o;
    one.passes = 1;
    const OptimalTrajectory t = solve_fixed(p, tf, nodes, one, nodes == o.search_nodes ? &warm_coarse : &warm_fine);
    solves += t.solves;
    return t.status == OptimalStatus::kSolverFailure || t.r_m.empty() ? std::numeric_limits<double>::infinity()
                                                                      : t.objective;
  }
  double golden(double a, double b, int nodes, double tol) {
    const double phi = 0.5 * (std::sqrt(5.0) - 1.0);
    double c = b - phi * (b - a), d = a + phi * (b - a);
    double fc = at(c, nodes), fd = at(d, nodes);
    while (b - a > tol) {
      if (fc < fd) {
        b = d, d = c, fd = fc;
        c = b - phi * (b - a);
        fc = at(c, nodes);
      } else {
        a = c, c = d, fc = fd;
        d = a + phi * (b - a);
        fd = at(d, nodes);
      }
    }
    return fc < fd ? c : d;
  }
};

}  // namespace

OptimalTrajectory solve_fixed_time(const DescentProblem& p, double tf_s, int nodes, const OptimalOptions& o) {
  return solve_fixed(p, tf_s, nodes, o, nullptr);
}

OptimalTrajectory solve_fuel_optimal(const DescentProblem& p, const OptimalOptions& o) {
  TfSearch s{p, o, 0, {}, {}};
  const double lo = std::min(o.tf_min_s, p.max_time_s), hi = p.max_time_s;
  // Scan on the coarse grid, golden section around its best point on the coarse grid, then
  // on the final grid within two coarse intervals (the grids' best final times differ by
  // about one interval: a held control cannot switch inside it).
  std::vector<double> grid;
  for (double tf = lo; tf < hi - 1e-9; tf += o.scan_step_s) grid.push_back(tf);
  grid.push_back(hi);
  size_t best = 0;
  double fbest = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < grid.size(); ++i) {
    const double f = s.at(grid[i], o.search_nodes);
    if (f < fbest) fbest = f, best = i;
  }
  const double a = grid[best > 0 ? best - 1 : 0], b = grid[std::min(best + 1, grid.size() - 1)];
  double tf = s.golden(a, b, o.search_nodes, 0.5 * (b - a) / o.search_nodes);
  if (o.refine_tf && o.nodes != o.search_nodes) {
    const double w = tf / o.search_nodes;
    tf = s.golden(std::max(lo, tf - w), std::min(hi, tf + w), o.nodes, o.tf_tol_s);
  }
  OptimalTrajectory t = solve_fixed(p, tf, o.nodes, o, &s.warm_fine);
  t.solves += s.solves;
  if (t.status == OptimalStatus::kInfeasible) {
    t.message = "no feasible descent for any final time in [" + format_fixed(lo, 1) + ", " + format_fixed(hi, 1) +
                "] s: the closest (tf " + format_fixed(tf, 2) + " s) misses the target by " +
                format_fixed(t.miss_pos_m, 3) + " m and " + format_fixed(t.miss_vel_mps, 3) + " m/s";
  }
  return t;
}

}  // namespace pinpoint
