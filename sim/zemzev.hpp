// ZEM/ZEV feedback guidance (the classical, energy-optimal baseline), flown with the
// true state and the episode's true gravity and mass:
//   ZEM = r_f - (r + v t_go + g t_go^2 / 2),   ZEV = v_f - (v + g t_go)
//   a   = 6 ZEM / t_go^2 - 2 ZEV / t_go        (includes the gravity compensation -g)
//   T   = m a
// Time to go is re-chosen at every step as the smallest positive root of the quartic
// of the free-final-time optimality condition (H(t_f) = 0, equivalently dJ/dt_go = 0 of
// the energy cost J = 1/2 integral |a|^2 dt):
//   |g|^2 t^4 - 4 (v.v + v.v_f + v_f.v_f) t^2 + 24 (r_f - r).(v + v_f) t - 36 |r_f - r|^2 = 0
// and never below tgo_min_s (guards the division). Close to the target on the target
// velocity the smallest root tends to z / |v_f,z|, the time to the crossing, so the
// command stays finite and the lander crosses z = 0 at the target speed.
#pragma once
#include <string>

#include "sim/config.hpp"
#include "sim/guidance.hpp"

namespace pinpoint {

struct ZemZevParams {
  Vec3 r_f_m = Vec3::Zero();
  Vec3 v_f_mps{0.0, 0.0, -1.0};
  double tgo_min_s = 0.05;
  // Informed (`--guidance zemzev-informed`, the trainer's teacher "zemzev-informed"): told
  // the engine failure by the scenario at reset, it picks the time to go whose whole
  // remaining profile keeps the failed axis within its cap (below). A privileged teacher,
  // not a flight law; without a failure it is ZEM/ZEV exactly.
  bool informed = false;
  // Revealed (`zemzev-revealed`): informed, but it acts on the failure only from the step
  // after the motion has shown the failed axis at its cap (the delivered thrust on that
  // axis, from the true velocity change, at reveal_share of the cap or more); until then
  // ZEM/ZEV. A student sees the same event (its command against the motion), so the
  // teacher's switch is one the student can learn to make: an informed teacher brakes
  // early on knowledge no observation carries yet.
  bool revealed = false;
  double reveal_share = 0.999;  // below 1: the estimate of the delivered thrust is not exact
  // Probing (`zemzev-probing`): revealed, and the first probe_s seconds of the descent
  // are a full-thrust vertical burn, which brings a vertical failure to its cap at once
  // (ZEM/ZEV alone reaches it only late in the descent, when braking within it no longer
  // lands). The burn brakes, which the descent needs anyway.
  double probe_s = 0.0;
  // Lean (`zemzev-lean`, `zemzev-probing-lean`): instead of the energy-optimal root, the
  // time to go whose linear profile spends the least propellant (the integral of |u|)
  // while its thrust stays within lean_share of Tmax (and, acting on a failure, the failed
  // axis within its cap). Shorter than the root: less time fighting gravity, a harder late
  // burn. 0: off (the root).
  double lean_share = 0.0;
  // Terminal hold (the laws named with "-hold"): ZEM/ZEV flies to hold_m above the
  // target at the target velocity, and below it holds the target's vertical speed
  // (time constant hold_tau_s) while nulling the horizontal offset with the time to go
  // z / |v_f,z| (at least hold_tgo_min_s). Why: the last metres are where an altimeter
  // cannot tell a student its height to the metre (noise, scale error, the input's
  // range), and a constant descent rate is a label that does not depend on the height,
  // as in Apollo's P66 and the paper's own reward, which switches its field at 5 m.
  double hold_m = 0.0;  // 0: off
  double hold_tau_s = 1.0;
  double hold_tgo_min_s = 1.0;
  double tmax_n = 6000.0;    // the engine's thrust (the failed axis's cap = factor x this)
  double cap_margin = 0.95;  // the profile keeps this share of the cap (the rest: mass, disturbances)
};

// ZEM/ZEV's command is the start of the energy-optimal profile for that time to go,
// linear in time: u(tau) = c1 + c2 tau with u(0) = 6 ZEM/t^2 - 2 ZEV/t and
// u(t) = -6 ZEM/t^2 + 4 ZEV/t, of energy J = t (|c1|^2 + t c1.c2 + t^2 |c2|^2 / 3).
// Told that axis i delivers at most cap_n, the informed law keeps the nominal root when
// its profile stays within margin x cap / m at both ends (a linear profile peaks at an
// end); else it takes the time to go of least energy among those whose profile does, on
// a geometric grid of 0.5 .. 4 x the root (2 % apart), or, if none does, the one of least
// excess. Smooth in the state, like ZEM/ZEV, so a student can copy it; it brakes early
// when the failed axis could not brake late.
double zemzev_capped_time_to_go(const Vec3& r_m, const Vec3& v_mps, const Vec3& g_mps2, double m_kg, int axis,
                                double cap_n, const ZemZevParams& p);

// The lean law's time to go (lean_share > 0): of a geometric grid of 0.3 .. 1.5 x the
// root (2 % apart), the one of least propellant whose profile keeps |u| within
// lean_share x Tmax / m and, for axis 0..2, that axis within cap_margin x cap_n / m; if
// none does, the one of least excess over those limits.
double zemzev_lean_time_to_go(const Vec3& r_m, const Vec3& v_mps, const Vec3& g_mps2, double m_kg, int axis,
                              double cap_n, const ZemZevParams& p);

// The smallest positive root of the t_go quartic (a bracket by scanning, then bisection).
double zemzev_time_to_go(const Vec3& r_m, const Vec3& v_mps, const Vec3& g_mps2, const ZemZevParams& p);
// The terminal hold's thrust acceleration (below p.hold_m).
Vec3 zemzev_hold_acceleration(const Vec3& r_m, const Vec3& v_mps, const Vec3& g_mps2, const ZemZevParams& p);
// Commanded acceleration for a given t_go.
Vec3 zemzev_acceleration(const Vec3& r_m, const Vec3& v_mps, const Vec3& g_mps2, double tgo_s, const ZemZevParams& p);

class ZemZevGuidance final : public Guidance {
 public:
  explicit ZemZevGuidance(const ZemZevParams& p) : p_(p) {}
  void reset(const Scenario& scenario) override;
  Vec3 command_n(const Observation& obs) override;
  double last_tgo_s() const { return last_tgo_s_; }

 private:
  ZemZevParams p_;
  double last_tgo_s_ = 0.0;
  bool saw_cap(const Observation& obs);

  int failed_axis_ = -1;  // informed: the scenario's failure
  double cap_n_ = 0.0;
  bool acting_ = false;  // whether the failure is acted on (revealed: once it showed)
  bool have_prev_ = false;
  Truth prev_;
  double prev_t_s_ = 0.0;
  bool started_ = false;
  double t0_s_ = 0.0;  // the episode's first step
};

// The ZEM/ZEV laws by name: "zemzev" (blind), "zemzev-informed", "zemzev-revealed",
// "zemzev-probing" (revealed after a 1 s vertical burn), "zemzev-lean" and
// "zemzev-probing-lean" (the same two with the lean time to go), each also with the
// suffix "-hold" (the terminal hold from 5 m, the reward's switch height).
bool is_zemzev_law(const std::string& name);
ZemZevParams zemzev_params(const Config& config, bool informed = false);
ZemZevParams zemzev_law_params(const Config& config, const std::string& name);

}  // namespace pinpoint
