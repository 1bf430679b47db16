// pinpoint eval: a Monte Carlo batch of landings flown by one guidance law.
// Under `mpirun -np N` each rank flies (and, with --optimal compute, solves) the
// contiguous share rank_share() of the scenarios; the records are gathered in rank order,
// which is episode order, and rank 0 alone writes the run and prints: the same files, bit
// for bit, as one process (every episode draws from streams keyed by its index).
#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>

#include "commands.hpp"
#include "bridge/flight_policy.hpp"
#include "progress.hpp"
#include "run_context.hpp"
#include "run_processes.hpp"
#include "sim/frame_recorder.hpp"
#include "sim/shadow_guidance.hpp"
#include "sim/camera/image_io.hpp"
#include "common/error.hpp"
#include "sim/optimal/optimal_io.hpp"
#include "sim/record_wire.hpp"
#include "common/output_files.hpp"
#include "sim/results_io.hpp"
#include "sim/scenario.hpp"

namespace pinpoint {
namespace {

struct EvalOptions {
  std::string guidance = "zemzev";
  std::string arith = "float";
  std::string weights;
  std::string scenarios;
  int64_t episodes = 100;
  uint64_t seed = 1;
  std::string config;
  std::string out;
  int threads = 0;
  bool trajectories = false;
  std::vector<int64_t> save_frames;
  std::string optimal = "compute";
  std::string assurance = "off";
  std::string fault = "none";
  std::string monitor_nav = "trn";
  std::string shadow;
};

// --assurance on|off and --fault as the flight executive's options.
FlightRunOptions flight_run_options(const EvalOptions& o) {
  if (o.assurance != "on" && o.assurance != "off")
    throw InputError("--assurance: '" + o.assurance + "' is neither on nor off");
  return FlightRunOptions{o.assurance == "on", parse_flight_fault(o.fault), o.monitor_nav};
}

// An optimum file, read and matched to the scenarios before anything is flown.
std::vector<OptimalRow> read_matching_optimum(const std::string& path, const std::vector<Scenario>& scenarios) {
  const std::vector<OptimalRow> rows = read_optimal_csv(path);
  std::vector<EpisodeRecord> check(scenarios.size());
  for (size_t i = 0; i < scenarios.size(); ++i) check[i].scenario = scenarios[i];
  attach_optimum(check, rows, path);
  return rows;
}

// This rank's share of the episodes flown (and their fuel optimum when it is computed);
// the progress lines are rank 0's.
std::vector<EpisodeRecord> fly_share(const EvalOptions& o, const Config& config, const std::vector<Scenario>& scenarios,
                                     const EnvironmentFactory& make_env, const GuidanceSetup& setup, Processes& procs) {
  const auto [first, last] = rank_share(scenarios.size(), procs.rank(), procs.size());
  const std::vector<Scenario> share(scenarios.begin() + static_cast<long>(first),
                                    scenarios.begin() + static_cast<long>(last));
  const std::string of_rank0 = procs.size() > 1 ? " (rank 0's share of " + std::to_string(procs.size()) + ")" : "";
  ProgressLine progress("eval " + setup.label + of_rank0, "episodes");
  BatchOptions bo;
  bo.threads = o.threads;
  if (procs.writer()) bo.progress = [&progress](size_t done, size_t total) { progress.update(done, total); };
  std::vector<EpisodeRecord> records = run_batch(share, o.seed, make_env, setup.make, bo);
  if (procs.writer()) progress.finish();
  if (o.optimal == "compute") {
    ProgressLine opt_progress("fuel optimum" + of_rank0, "scenarios");
    std::function<void(size_t, size_t)> on_solved;
    if (procs.writer()) on_solved = [&opt_progress](size_t done, size_t total) { opt_progress.update(done, total); };
    const auto optima = solve_scenarios(config, share, OptimalOptions{}, o.threads, on_solved);
    if (procs.writer()) opt_progress.finish();
    attach_optimum(records, optima);
  }
  return records;
}

// CSV of the shadow's commands: t_s,shadow_x_n,shadow_y_n,shadow_z_n, one row per
// guidance step (the trajectory's rows but its last, the terminal state).
std::string shadow_csv(const std::vector<ShadowCommand>& commands) {
  std::string csv = "t_s,shadow_x_n,shadow_y_n,shadow_z_n\n";
  char line[128];
  for (const ShadowCommand& c : commands) {
    std::snprintf(line, sizeof line, "%.17g,%.17g,%.17g,%.17g\n", c.t_s, c.command_n.x(), c.command_n.y(),
                  c.command_n.z());
    csv += line;
  }
  return csv;
}

// --trajectories: every episode flown again (the same bits as in the batch), its rows;
// with a shadow law (`make_shadow` set) also what it would have commanded, OUT/shadow/.
void write_trajectories(const EvalOptions& o, const std::string& out, const std::vector<Scenario>& scenarios,
                        const EnvironmentFactory& make_env, const GuidanceFactory& make_guidance,
                        const GuidanceFactory& make_shadow) {
  const std::filesystem::path dir = std::filesystem::path(out) / "trajectories";
  const std::filesystem::path shadow_dir = std::filesystem::path(out) / "shadow";
  std::filesystem::create_directories(dir);
  if (make_shadow) std::filesystem::create_directories(shadow_dir);
  auto env = make_env();
  ShadowGuidance* shadowed = nullptr;
  std::unique_ptr<Guidance> guidance = make_guidance();
  if (make_shadow) {
    auto wrapped = std::make_unique<ShadowGuidance>(std::move(guidance), make_shadow());
    shadowed = wrapped.get();
    guidance = std::move(wrapped);
  }
  for (const Scenario& s : scenarios) {
    std::vector<TrajectoryRow> rows;
    fly_episode(*env, *guidance, s, episode_noise_seed(o.seed, s.id), &rows);
    const std::string name = "episode_" + std::to_string(s.id) + ".csv";
    write_file_atomic((dir / name).string(), trajectory_csv(rows));
    if (shadowed) write_file_atomic((shadow_dir / name).string(), shadow_csv(shadowed->commands()));
  }
}

// --shadow: the law asked at every step of the trajectories (no weights, no monitor).
GuidanceFactory shadow_factory(const EvalOptions& o, const Config& config, WorldCache& worlds) {
  if (o.shadow.empty()) return {};
  const GuidanceSetup shadow = guidance_setup(o.shadow, config, "float", "", worlds, {}, "--shadow");
  if (shadow.needs_camera && !config.camera.enabled)
    throw InputError("--shadow: '" + o.shadow + "' needs camera frames, but camera.enabled = false");
  return shadow.make;
}

// --save-frames: the chosen episodes flown again, the frames the guidance was shown.
void write_frames(const EvalOptions& o, const std::string& out, const std::vector<Scenario>& scenarios,
                  const EnvironmentFactory& make_env, const GuidanceFactory& make_guidance) {
  auto env = make_env();
  FrameRecorder recorder(make_guidance());
  for (const int64_t id : o.save_frames) {
    const Scenario* s = nullptr;
    for (const Scenario& c : scenarios) s = c.id == id ? &c : s;
    if (!s) throw InputError("--save-frames: no episode with id " + std::to_string(id));
    fly_episode(*env, recorder, *s, episode_noise_seed(o.seed, s->id), nullptr);
    const std::filesystem::path dir = std::filesystem::path(out) / "frames" / ("episode_" + std::to_string(id));
    std::filesystem::create_directories(dir);
    for (size_t k = 0; k < recorder.frames().size(); ++k) {
      const CameraFrame& f = recorder.frames()[k];
      write_png((dir / ("frame_" + std::to_string(k) + ".png")).string(), f.pixels, f.size);
    }
  }
}

void run_eval(const EvalOptions& o) {
  const Config config = load_run_config(o.config);
  const std::vector<Scenario> scenarios = batch_scenarios(config, o.scenarios, o.episodes, o.seed);
  // What the records call this guidance: the policy names its weights and arithmetic.
  WorldCache worlds;  // the environments' world, and the navigating guidance's terrain
  const FlightRunOptions flight = flight_run_options(o);
  GuidanceSetup setup = guidance_setup(o.guidance, config, o.arith, o.weights, worlds, flight);
  const GuidanceFactory make_shadow = shadow_factory(o, config, worlds);
  if (flight.assurance) setup.label += " assurance on";
  if (flight.fault.kind != FlightFaultKind::kNone) setup.label += " fault " + flight_fault_name(flight.fault);
  const std::string& label = setup.label;
  if (setup.needs_camera && !config.camera.enabled) {
    throw InputError((o.config.empty() ? std::string("configuration") : o.config) +
                     ": camera.enabled = false, but the image-mode policy (" + label +
                     ") needs camera frames; enable [camera] or fly a state-mode policy or zemzev");
  }
  const bool optimum_file = o.optimal != "compute" && o.optimal != "none";
  const std::vector<OptimalRow> optimum_rows =
      optimum_file ? read_matching_optimum(o.optimal, scenarios) : std::vector<OptimalRow>{};
  // Before the world is built: a bad folder fails in milliseconds. The run is written in
  // a staging folder and moved into place at the end, replacing an earlier run whole.
  // Rank 0 alone writes (the other ranks only fly their share).
  Processes& procs = processes();
  std::unique_ptr<StagedOutputDir> staged;
  if (procs.writer()) staged = std::make_unique<StagedOutputDir>(o.out);
  const std::string out = staged ? staged->path() : std::string();
  const EnvironmentFactory make_env = environment_factory(config, worlds);
  if (staged) record_run(out, config, o.seed, label);

  std::vector<EpisodeRecord> records = gather_records(procs, fly_share(o, config, scenarios, make_env, setup, procs));
  if (!procs.writer()) return;
  if (optimum_file) attach_optimum(records, optimum_rows, o.optimal);
  if (o.trajectories || make_shadow) write_trajectories(o, out, scenarios, make_env, setup.make, make_shadow);
  if (!o.save_frames.empty()) write_frames(o, out, scenarios, make_env, setup.make);
  const Summary summary = summarize(records);
  write_file_atomic((std::filesystem::path(out) / "episodes.csv").string(), episodes_csv(records));
  write_file_atomic((std::filesystem::path(out) / "summary.json").string(), summary_json(summary, label, o.seed));
  staged->commit();
  std::printf("%s", summary_table(summary, label).c_str());
  std::printf("crossed z=0: %zu/%zu, with constraint violations: %zu; results in %s\n", summary.crossed,
              summary.episodes, summary.with_violations, o.out.c_str());
}

}  // namespace

void add_eval_command(CLI::App& app) {
  auto o = std::make_shared<EvalOptions>();
  CLI::App* cmd = app.add_subcommand("eval", "Fly a Monte Carlo batch of landings and summarise the terminal errors");
  cmd->add_option(
         "--guidance", o->guidance,
         "Guidance law: zemzev (baseline, true state), adaptive (failure-identifying fuel-optimal re-planning, "
         "true state), zemzev-informed / adaptive-informed (the same told the failure: privileged teachers, not "
         "flight laws), zemzev-revealed / zemzev-probing (told it, acting on it once the motion shows the cap, the "
         "second after "
         "a 1 s vertical burn that shows it: teachers, not "
         "flight laws), zemzev-lean / zemzev-probing-lean (the time to go of least propellant), any ZEM/ZEV law with "
         "the suffix -hold (a constant 1 m/s descent from 5 m), trn-zemzev / trn-adaptive (ZEM/ZEV / the adaptive "
         "guidance on the terrain-relative navigation "
         "estimate) or policy (shipped weights or --weights)")
      ->capture_default_str();
  cmd->add_option("--arith", o->arith, "Flight arithmetic of the policy: float or fixed")->capture_default_str();
  cmd->add_option("--weights", o->weights,
                  "Policy weights instead of the shipped header: a training checkpoint (OUT/checkpoint.bin of pinpoint "
                  "train; image mode through the flight module; state mode and the image feed-forward ablation in the "
                  "trainer's float forward pass) or a "
                  "float weight blob (pinpoint export --blob)");
  BatchFlags batch{&o->scenarios, &o->episodes, &o->seed, &o->config, &o->out, &o->threads};
  add_batch_options(*cmd, batch);
  cmd->add_flag("--trajectories", o->trajectories, "Also write every episode's trajectory to OUT/trajectories/");
  cmd->add_option("--shadow", o->shadow,
                  "A second guidance law (any --guidance name; policy: the shipped header) asked at every step of "
                  "the flown law's trajectories, not flown: its commands go to OUT/shadow/episode_<id>.csv beside "
                  "OUT/trajectories/ (implies --trajectories). E.g. the teacher behind its student: "
                  "tools/report/imitation_gap.py OUT");
  cmd->add_option("--save-frames", o->save_frames,
                  "Episode ids whose camera frames go to OUT/frames/episode_<id>/frame_<k>.png (e.g. 0,3,5)")
      ->delimiter(',');
  cmd->add_option("--optimal", o->optimal,
                  "Fuel optimum of each scenario for the fuel_opt_kg / fuel_ratio columns: compute (solve it here), "
                  "none, or the optimal.csv of pinpoint optimal on the same scenarios")
      ->capture_default_str();
  cmd->add_option("--assurance", o->assurance,
                  "The flight executive's runtime monitor and fallback (docs/icd.md §12): on or off; --guidance policy "
                  "only. episodes.csv then records the fallback's switch_step and switch_reason")
      ->capture_default_str();
  cmd->add_option("--monitor-nav", o->monitor_nav,
                  "The monitor's navigator: trn (terrain-relative navigation on a map built for the world: an "
                  "independent check) or readout (fuses the network's own state read-out)")
      ->capture_default_str();
  cmd->add_option(
         "--fault", o->fault,
         "A fault done to the flight module in every episode: none, weight-flip@T (one bit of the weight blob, "
         "drawn per episode), stuck-thrust@T (the network's z output at full thrust up), frozen-frame@T+D "
         "(the camera repeats one frame for D s); T, D in seconds; --guidance policy only")
      ->capture_default_str();
  cmd->callback([o]() { run_eval(*o); });
}

}  // namespace pinpoint
