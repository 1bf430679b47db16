#include "ground/train/collector.hpp"

#include "pinpoint/flight/policy.hpp"

#include <chrono>
#include <cmath>
#include <exception>
#include <sstream>
#include <thread>

#include "common/format.hpp"
#include "bridge/flight_config.hpp"
#include "ground/train/env_factory.hpp"
#include "ground/train/policy_inputs.hpp"

namespace pinpoint::train {

namespace {
using Clock = std::chrono::steady_clock;
double seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

}  // namespace

int aux_bin(double z_m) {
  if (!(z_m >= 0.0)) return 0;  // below the target plane (the last step) counts with the lowest bin
  return static_cast<int>(std::min<double>(kAuxBins - 1, std::floor(z_m / kAuxBinM)));
}

int aux_band(double z_m) {
  const int bin = aux_bin(z_m);
  int b = 0;
  while (bin >= kAuxBandFirstBin[b + 1]) ++b;
  return b;
}

void FailureId::add(const FailureId& o) {
  for (int k = 0; k < kFailureIdBins; ++k) {
    n[k] += o.n[k];
    axis_right[k] += o.axis_right[k];
    factor_abs_err[k] += o.factor_abs_err[k];
  }
}

void FailureId::add_step(double t_s, bool axis_right_now, double factor_abs_err_now) {
  int k = 0;
  while (k + 1 < kFailureIdBins && t_s >= kFailureIdStartS[k + 1]) ++k;
  n[k] += 1.0;
  axis_right[k] += axis_right_now ? 1.0 : 0.0;
  factor_abs_err[k] += factor_abs_err_now;
}

void AuxBands::add(const AuxBands& o) {
  failure.add(o.failure);
  for (int k = 0; k < kAuxBins; ++k) {
    n[k] += o.n[k];
    pos_sq[k] += o.pos_sq[k];
    vel_sq[k] += o.vel_sq[k];
  }
}

void AuxBands::add_step(double z_m, double pos_sq_m2, double vel_sq_m2ps2) {
  const int k = aux_bin(z_m);
  n[k] += 1.0;
  pos_sq[k] += pos_sq_m2;
  vel_sq[k] += vel_sq_m2ps2;
}

namespace {
double band_rms(const double* n, const double* sq, int band) {
  double nn = 0.0, s = 0.0;
  for (int k = kAuxBandFirstBin[band]; k < kAuxBandFirstBin[band + 1]; ++k) {
    nn += n[k];
    s += sq[k];
  }
  return nn > 0 ? std::sqrt(s / nn) : std::nan("");
}
}  // namespace

double AuxBands::pos_rmse(int band) const { return band_rms(n, pos_sq, band); }
double AuxBands::vel_rmse(int band) const { return band_rms(n, vel_sq, band); }
double AuxBands::bin_pos_rmse(int k) const { return n[k] > 0 ? std::sqrt(pos_sq[k] / n[k]) : std::nan(""); }
double AuxBands::bin_vel_rmse(int k) const { return n[k] > 0 ? std::sqrt(vel_sq[k] / n[k]) : std::nan(""); }

std::string aux_bins_csv(const AuxBands& a, const AuxBands* beside) {
  std::ostringstream os;
  os << "z_lo_m,z_hi_m,steps,pos_rmse_m,vel_rmse_mps" << (beside != nullptr ? ",aux_pos_rmse_m,aux_vel_rmse_mps" : "")
     << '\n';
  for (int k = 0; k < kAuxBins; ++k) {
    if (a.n[k] <= 0) continue;
    os << format_double(k * kAuxBinM) << ',' << (k + 1 < kAuxBins ? format_double((k + 1) * kAuxBinM) : "inf") << ','
       << static_cast<long>(a.n[k]) << ',' << format_double(a.bin_pos_rmse(k)) << ','
       << format_double(a.bin_vel_rmse(k));
    if (beside != nullptr)
      os << ',' << format_double(beside->bin_pos_rmse(k)) << ',' << format_double(beside->bin_vel_rmse(k));
    os << '\n';
  }
  return os.str();
}

struct Collector::Worker {
  std::unique_ptr<Environment> env;
  nn::PolicyNet<float> image_policy;
  StatePolicyNet<float> state_policy;
  ppo::DiagGaussian<float> head;
  nn::Mlp<float> critic;
  nn::Dense<float> aux;
  bool has_aux = false;
  std::unique_ptr<Guidance> teacher;
  nn::Mat<float> in_u, vec_u, h, h_next, keep, crit_u, a, logp, aux_y;
  // Output of the current collection.
  std::unique_ptr<Collection> out;
  std::vector<RecordedEpisode> recorded;
  double inference_s = 0.0;
  double render_s = 0.0;
};

Collector::Collector(const Config& config, const EnvironmentFactory& make_env, Mode mode, int threads,
                     double reward_scale)
    : config_(config), mode_(mode), reward_scale_(reward_scale) {
  const int n = std::max(1, threads);
  for (int i = 0; i < n; ++i) {
    auto w = std::make_unique<Worker>();
    w->env = make_env();
    workers_.push_back(std::move(w));
  }
}

Collector::~Collector() = default;

int Collector::pixels() const { return mode_ == Mode::kImage ? kImagePixels : kStateInputs; }

void Collector::set_teacher(const GuidanceFactory& make_teacher) {
  has_teacher_ = static_cast<bool>(make_teacher);
  for (auto& w : workers_) w->teacher = has_teacher_ ? make_teacher() : nullptr;
}

namespace {

// The episode's scenario: drawn from its own stream, and for a training rollout with
// hard_failure_share > 0, moved onto the vertical axis with that probability.
Scenario episode_scenario(const Config& cfg, std::uint64_t base, std::int64_t g, const CollectOptions& opt) {
  const std::uint64_t gi = static_cast<std::uint64_t>(g);
  Rng srng(derive_seed(derive_seed(base, kScenarioStream), gi));
  Scenario sc = sample_scenario(cfg, srng, g);
  if (!opt.deterministic && opt.hard_failure_share > 0.0) {
    Rng hrng(derive_seed(derive_seed(base, kHardFailureStream), gi));
    if (hrng.uniform() < opt.hard_failure_share) {
      const DispersionParams& d = cfg.dispersion;
      sc.failure_axis = 2;
      sc.failure_factor = d.failure_factor_min + (d.failure_factor_max - d.failure_factor_min) * hrng.uniform();
    }
  }
  return sc;
}

// What the auxiliary head regresses at this step: r, v (scaled), the failed axis one-hot
// and the lost thrust fraction.
void aux_targets(const Observation& obs, const Scenario& sc, float aux_t[ppo::kAuxTargets]) {
  for (int i = 0; i < 3; ++i) {
    aux_t[i] = static_cast<float>(obs.truth.r_m[i] / ppo::kAuxPosScaleM);
    aux_t[3 + i] = static_cast<float>(obs.truth.v_mps[i] / ppo::kAuxVelScaleMps);
    aux_t[6 + i] = sc.failure_axis == i ? 1.0f : 0.0f;
  }
  aux_t[9] = static_cast<float>(sc.failure_axis >= 0 ? (1.0 - sc.failure_factor) / ppo::kAuxFailureScale : 0.0);
}

// The action taken (into w.a, and its log-probability into w.logp when sampled): the
// mean when deterministic; under imitation the student's mean or, in a teacher episode,
// the teacher's label, plus exploration noise; else a draw of the Gaussian head.
void choose_action(Collector::Worker& w, const nn::Mat<float>& mean, bool deterministic, const CollectOptions& opt,
                   bool teacher_flies, const float label[3], Rng& arng) {
  if (deterministic) {
    w.a = mean;
  } else if (opt.imitation) {
    w.a = mean;
    for (int i = 0; i < 3; ++i) {
      if (teacher_flies) w.a(i, 0) = label[i];
      w.a(i, 0) += static_cast<float>(opt.imitation_noise * arng.normal());
    }
  } else {
    w.head.sample(mean, arng, w.a);
    w.head.log_prob(mean, w.a, w.logp);
  }
}

// The auxiliary head's read-out of the new hidden state against the truth, into the
// episode's error bands (and the failure identification, when the head regresses it).
void score_aux(Collector::Worker& w, const Observation& obs, const Scenario& sc, const float aux_t[ppo::kAuxTargets],
               AuxBands& ep_aux) {
  w.aux_y.resize(w.aux.out(), 1);
  w.aux.forward(w.h_next, w.aux_y);
  double pe = 0.0, ve = 0.0;
  for (int i = 0; i < 3; ++i) {
    const double dp = (w.aux_y(i, 0) - aux_t[i]) * ppo::kAuxPosScaleM;
    const double dv = (w.aux_y(3 + i, 0) - aux_t[3 + i]) * ppo::kAuxVelScaleMps;
    pe += dp * dp;
    ve += dv * dv;
  }
  ep_aux.add_step(obs.truth.r_m.z(), pe, ve);
  if (w.aux.out() == ppo::kAuxTargets && sc.failure_axis >= 0) {
    int axis = 0;
    for (int i = 1; i < 3; ++i) axis = w.aux_y(6 + i, 0) > w.aux_y(6 + axis, 0) ? i : axis;
    const double factor = 1.0 - w.aux_y(9, 0) * ppo::kAuxFailureScale;
    ep_aux.failure.add_step(obs.t_s, axis == sc.failure_axis, std::abs(factor - sc.failure_factor));
  }
}

// The raw inputs of this step for the running statistics (the frame as the offsets and
// scales will see it: frame_norm applied).
void keep_raw_inputs(Mode mode, const FrozenNormalisation& fz, const FlightInputs& fi, const float* st,
                     Collection& out) {
  if (mode == Mode::kImage) {
    float frame[kImagePixels];
    pinpoint::flight::normalise_frame(fz.image, fi.pixels, frame);
    out.raw_pixels.insert(out.raw_pixels.end(), frame, frame + kImagePixels);
    out.raw_vec.push_back(fi.altitude_m);
    out.raw_vec.push_back(fi.vz_mps);
  } else {
    out.raw_state.insert(out.raw_state.end(), st, st + kStateInputs);
  }
}

// A time limit or the terrain edge is a limit of the simulation, not an outcome of the
// descent: such an episode is truncated (and bootstrapped with the critic's value of the
// state it reached, so that ending early is not itself rewarded: the shaped reward is
// negative per step). Crossings, glide-slope and propellant violations terminate.
bool truncated_episode(const EpisodeRecord& r) {
  const uint32_t v = r.violations;
  return !r.crossed && (v & (kViolationOffTerrain | kViolationTimeout)) != 0 &&
         (v & (kViolationGlideSlope | kViolationFuelExhausted)) == 0;
}

// Whether this training episode is flown by the teacher (DAgger's beta), from its own stream.
bool teacher_flies_episode(const Guidance* teacher, const CollectOptions& opt, std::uint64_t base, std::int64_t g) {
  if (teacher == nullptr || !opt.imitation || opt.teacher_share <= 0.0) return false;
  Rng trng(derive_seed(derive_seed(base, kTeacherStream), static_cast<std::uint64_t>(g)));
  return trng.uniform() < opt.teacher_share;
}

// The worker's per-episode network state: zero hidden state and context, one column.
void reset_worker(Collector::Worker& w, Mode mode, int critic_inputs) {
  w.in_u.resize(mode == Mode::kImage ? kImagePixels : kStateInputs, 1);
  w.vec_u.setZero(pinpoint::flight::kVectorInputs, 1);
  w.crit_u.resize(critic_inputs, 1);
  w.h.setZero(pinpoint::flight::kGruHidden, 1);
  w.keep.setOnes(1, 1);
  w.logp.setZero(1, 1);
}

// A step as the flight module would see it (Collector::record: the export's check).
RecordedStep recorded_step(const FlightInputs& fi, const pinpoint::flight::PolicyContext& ctx, Mode mode,
                           const Observation& obs, const nn::Mat<float>& mean) {
  RecordedStep rs;
  rs.inputs = fi;
  rs.context = ctx;
  if (mode != Mode::kImage) flight_inputs(obs, rs.inputs);
  rs.t_us = std::llround(obs.t_s * 1e6);
  rs.frame_t_us = std::llround(obs.camera.t_s * 1e6);
  for (int i = 0; i < 3; ++i) rs.mean[i] = mean(i, 0);
  return rs;
}

// The end of an episode: truncated ones bootstrapped with the critic's value of the state
// reached (fill_critic puts its inputs into w.crit_u), the outcome and the auxiliary bands.
template <class FillCritic>
void end_episode(Collector::Worker& w, const Environment& env, FillCritic& fill_critic, float* cr,
                 const AuxBands& ep_aux, Collection& out) {
  const bool truncated = truncated_episode(env.record());
  float boot = 0.0f;
  if (truncated) {
    fill_critic(env.observation(), cr);
    boot = w.critic.forward(w.crit_u)(0, 0);
  }
  out.storage.end_episode(!truncated, boot);
  if (w.has_aux) out.aux_episodes.push_back(ep_aux);
  EpisodeOutcome o;
  o.record = env.record();
  o.out_of_terrain = (o.record.violations & kViolationOffTerrain) != 0;
  out.episodes.push_back(o);
}

// The teacher's command at obs in units of Tmax: DAgger's label; saturated, the thrust
// that command delivers (action_to_thrust), in the same units.
void teacher_label(Guidance& teacher, const Observation& obs, float tmax, bool saturate, float* label) {
  const Vec3 t = teacher.command_n(obs);
  for (int i = 0; i < 3; ++i) label[i] = static_cast<float>(t[i] / tmax);
  if (!saturate) return;
  const Vec3 delivered = action_thrust_n(label, tmax);
  for (int i = 0; i < 3; ++i) label[i] = static_cast<float>(delivered[i] / tmax);
}

// The thrust of the worker's chosen action. An episode that flies past the terrain edge
// is ended by the environment itself (violation off_terrain), like any other termination.
Vec3 worker_thrust_n(const Collector::Worker& w, float tmax) {
  const float act[3] = {w.a(0, 0), w.a(1, 0), w.a(2, 0)};
  return action_thrust_n(act, tmax);
}

template <class Policy>
void run_episode(Collector::Worker& w, Policy& policy, const Config& cfg, Mode mode, const FrozenNormalisation& fz,
                 std::uint64_t base, std::int64_t g, const CollectOptions& opt, double reward_scale, Collection& out,
                 RecordedEpisode* rec) {
  const bool deterministic = opt.deterministic;
  const std::uint64_t gi = static_cast<std::uint64_t>(g);
  const Scenario sc = episode_scenario(cfg, base, g, opt);
  Environment& env = *w.env;
  const Observation* obs = &env.reset(sc, derive_seed(derive_seed(base, kNoiseStream), gi));
  Rng arng(derive_seed(derive_seed(base, kActionStream), gi));
  Guidance* teacher = deterministic ? nullptr : w.teacher.get();
  if (teacher != nullptr) teacher->reset(sc);
  const bool teacher_flies = teacher_flies_episode(teacher, opt, base, g);
  out.teacher_episodes += teacher_flies ? 1 : 0;
  const int C = fz.critic_inputs;
  auto fill_critic = [&](const Observation& o, float* cr) {
    critic_inputs(o, cfg.reward, cr);
    if (C > kCriticInputs) privileged_inputs(o, sc, cr + kCriticInputs);
    for (int i = 0; i < C; ++i) w.crit_u(i, 0) = (cr[i] - fz.critic_offset[i]) * fz.critic_scale[i];
  };
  reset_worker(w, mode, C);
  const float tmax = static_cast<float>(cfg.vehicle.tmax_n);
  ContextMemory memory(accel_model(cfg));
  out.storage.begin_episode();
  FlightInputs fi{};
  float st[kStateInputs];
  float cr[kCriticInputsMax];
  float label[3] = {0.0f, 0.0f, 0.0f};
  AuxBands ep_aux;
  float aux_t[ppo::kAuxTargets];
  while (!env.done()) {
    raw_policy_inputs(*obs, mode, fi, st);
    if (teacher != nullptr) teacher_label(*teacher, *obs, tmax, opt.saturate_labels, label);
    aux_targets(*obs, sc, aux_t);
    const auto t0 = Clock::now();
    fill_critic(*obs, cr);
    const pinpoint::flight::PolicyContext ctx = memory.context(fi);
    normalise_policy_inputs(mode, fz, fi, st, ctx, w.in_u.data(), w.vec_u.data());
    const nn::Mat<float>& mean = policy.forward(w.in_u, w.vec_u, w.h, w.keep, 1, 1);
    choose_action(w, mean, deterministic, opt, teacher_flies, label, arng);
    const float value = w.critic.forward(w.crit_u)(0, 0);
    w.h_next = policy.hidden();
    if (opt.keep_hidden) out.hidden.insert(out.hidden.end(), w.h_next.data(), w.h_next.data() + w.h_next.size());
    if (w.has_aux) score_aux(w, *obs, sc, aux_t, ep_aux);
    w.inference_s += seconds(t0, Clock::now());
    if (rec != nullptr) rec->push_back(recorded_step(fi, ctx, mode, *obs, mean));
    keep_raw_inputs(mode, fz, fi, st, out);
    out.raw_critic.insert(out.raw_critic.end(), cr, cr + C);

    const Vec3 thrust = worker_thrust_n(w, tmax);
    memory.remember(thrust);
    const StepResult res = env.step(thrust);
    const double r_term = res.info.reward_terms.terminal;
    obs = &env.observation();
    out.storage.add_step(ppo::StepRecord{w.in_u.data(), w.vec_u.data(), w.crit_u.data(), w.h.data(), w.a.data(),
                                         w.logp(0, 0), value, static_cast<float>((res.reward - r_term) * reward_scale),
                                         static_cast<float>(r_term * reward_scale),
                                         teacher != nullptr ? label : nullptr, aux_t});
    w.h = w.h_next;
  }
  end_episode(w, env, fill_critic, cr, ep_aux, out);
}

}  // namespace

Collection Collector::collect(const Agent& agent, std::uint64_t seed, std::uint64_t family, std::int64_t first,
                              int count, bool deterministic) {
  CollectOptions o;
  o.deterministic = deterministic;
  return collect(agent, seed, family, first, count, o);
}

// A worker's copy of the agent's networks and an empty collection for its share.
void Collector::load_agent(Worker& w, const Agent& agent, int critic_inputs) const {
  w.out = std::make_unique<Collection>(pixels(), critic_inputs);
  w.recorded.clear();
  w.inference_s = 0.0;
  if (mode_ == Mode::kImage) {
    w.image_policy = agent.image_policy;
  } else {
    w.state_policy = agent.state_policy;
  }
  w.head = agent.head;
  w.critic = agent.critic;
  w.has_aux = agent.has_aux();
  if (w.has_aux) w.aux = agent.aux;
}

// Appends a worker's share to c in worker order (the same bits for any thread count).
void Collector::merge_worker(Collection& c, Worker& w) {
  c.storage.append(w.out->storage);
  c.episodes.insert(c.episodes.end(), w.out->episodes.begin(), w.out->episodes.end());
  auto cat = [](std::vector<float>& a, const std::vector<float>& b) { a.insert(a.end(), b.begin(), b.end()); };
  cat(c.raw_pixels, w.out->raw_pixels);
  cat(c.raw_vec, w.out->raw_vec);
  cat(c.raw_state, w.out->raw_state);
  cat(c.raw_critic, w.out->raw_critic);
  cat(c.hidden, w.out->hidden);
  c.timing.inference_s += w.inference_s;
  c.timing.render_s += w.render_s;
  c.aux_episodes.insert(c.aux_episodes.end(), w.out->aux_episodes.begin(), w.out->aux_episodes.end());
  c.teacher_episodes += w.out->teacher_episodes;
  w.out.reset();
}

Collection Collector::collect(const Agent& agent, std::uint64_t seed, std::uint64_t family, std::int64_t first,
                              int count, const CollectOptions& options) {
  const auto t0 = Clock::now();
  const FrozenNormalisation fz = agent.frozen();
  const std::uint64_t base = derive_seed(seed, family);
  const int W = static_cast<int>(workers_.size());
  std::vector<std::exception_ptr> errors(W);
  auto job = [&](int wi, bool record_steps) {
    Worker& w = *workers_[wi];
    try {
      load_agent(w, agent, fz.critic_inputs);
      const double sensor0 = sensor_seconds_this_thread();
      const int lo = static_cast<int>(static_cast<long>(count) * wi / W);
      const int hi = static_cast<int>(static_cast<long>(count) * (wi + 1) / W);
      for (int e = lo; e < hi; ++e) {
        RecordedEpisode* rec = nullptr;
        if (record_steps) {
          w.recorded.emplace_back();
          rec = &w.recorded.back();
        }
        if (mode_ == Mode::kImage) {
          run_episode(w, w.image_policy, config_, mode_, fz, base, first + e, options, reward_scale_, *w.out, rec);
        } else {
          run_episode(w, w.state_policy, config_, mode_, fz, base, first + e, options, reward_scale_, *w.out, rec);
        }
      }
      w.render_s = sensor_seconds_this_thread() - sensor0;
    } catch (...) {
      errors[wi] = std::current_exception();
    }
  };
  const bool record_steps = recording_;
  if (W == 1) {
    job(0, record_steps);
  } else {
    std::vector<std::thread> threads;
    for (int wi = 0; wi < W; ++wi) threads.emplace_back(job, wi, record_steps);
    for (auto& t : threads) t.join();
  }
  for (auto& e : errors) {
    if (e) std::rethrow_exception(e);
  }
  Collection c(pixels(), fz.critic_inputs);
  for (auto& wp : workers_) merge_worker(c, *wp);
  for (const AuxBands& a : c.aux_episodes) c.aux.add(a);
  c.timing.wall_s = seconds(t0, Clock::now());
  return c;
}

std::vector<RecordedEpisode> Collector::record(const Agent& agent, std::uint64_t seed, std::uint64_t family,
                                               std::int64_t first, int count) {
  recording_ = true;
  try {
    (void)collect(agent, seed, family, first, count, true);
  } catch (...) {
    recording_ = false;
    throw;
  }
  recording_ = false;
  std::vector<RecordedEpisode> out;
  for (auto& w : workers_) {
    for (auto& e : w->recorded) out.push_back(std::move(e));
    w->recorded.clear();
  }
  return out;
}

}  // namespace pinpoint::train
