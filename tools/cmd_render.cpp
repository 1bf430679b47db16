// pinpoint render: a descent's camera image sequence as PNG, at any resolution, plus
// high-resolution companion frames for figures. The descent is flown (ZEM/ZEV or any
// guidance, over the configured terrain), replayed from a trajectory CSV written by
// `pinpoint sim`, or a single frame is taken from a given position.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "commands.hpp"
#include "run_context.hpp"
#include "sim/camera/image_io.hpp"
#include "sim/camera/renderer.hpp"
#include "common/error.hpp"
#include "sim/results_io.hpp"
#include "sim/world.hpp"

namespace pinpoint {
namespace {

struct RenderOptions {
  std::string config;
  std::string guidance = "zemzev";
  std::string scenarios;
  std::string trajectory;
  std::vector<double> at;
  int64_t id = 0;
  uint64_t seed = 1;
  int size = 0;
  int companion = 256;
  int every = 1;
  int scale = 0;
  std::string renderer;
  std::string out;
};

// The configuration with the command's camera options, checked.
Config render_config(const RenderOptions& o) {
  Config config = load_run_config(o.config);
  if (o.size < 0 || o.size > 512)
    throw InputError("--size: must be in [1, 512] (0: camera.size), got " + std::to_string(o.size));
  if (o.companion > 4096) throw InputError("--companion: at most 4096 px, got " + std::to_string(o.companion));
  if (o.scale > 64) throw InputError("--scale: at most 64, got " + std::to_string(o.scale));
  if (o.size > 0) config.camera.size = o.size;
  if (!o.renderer.empty()) config.camera.renderer = o.renderer;
  validate_config(config, "render options");
  if (o.every < 1) throw InputError("--every: must be >= 1");
  if (o.companion < 0) throw InputError("--companion: must be >= 0, got " + std::to_string(o.companion));
  if (o.scale < 0) throw InputError("--scale: must be >= 0, got " + std::to_string(o.scale));
  if (o.id < 0) throw InputError("--id: must be >= 0, got " + std::to_string(o.id));
  config.camera.enabled = true;
  return config;
}

// Positions given on the command line or in a trajectory file (none: the scenario's
// descent is flown, `scenario` says which), read before the world is built so that bad
// input fails at once.
std::vector<Vec3> given_positions(const RenderOptions& o, const Config& config, Scenario& scenario) {
  std::vector<Vec3> positions;
  if (!o.at.empty()) {
    if (o.at.size() != 3) throw InputError("--at: expected x,y,z");
    static const char* axis[] = {"x", "y", "z"};
    for (int i = 0; i < 3; ++i) {
      if (!std::isfinite(o.at[static_cast<size_t>(i)]) || std::abs(o.at[static_cast<size_t>(i)]) > kScenarioMaxPosM) {
        throw InputError("--at: " + std::string(axis[i]) + " = " + std::to_string(o.at[static_cast<size_t>(i)]) +
                         " is not a finite position within 1e6 m");
      }
    }
    positions.emplace_back(o.at[0], o.at[1], o.at[2]);
  } else if (!o.trajectory.empty()) {
    for (const TrajectoryRow& r : read_trajectory_csv(o.trajectory)) positions.push_back(r.r_m);
  } else {
    scenario = sample_scenarios(config, o.seed, o.id + 1).back();
    if (!o.scenarios.empty()) {
      bool found = false;
      for (const Scenario& s : read_scenarios_csv(o.scenarios)) found = found || (s.id == o.id && (scenario = s, true));
      if (!found) throw InputError(o.scenarios + ": no scenario with id " + std::to_string(o.id));
    }
  }
  return positions;
}

// Every `every`-th position as a PNG (and its companion at the higher resolution); the
// count written.
int write_frames(const RenderOptions& o, const Config& config, const Renderer& renderer,
                 const std::vector<Vec3>& positions) {
  namespace fs = std::filesystem;
  fs::create_directories(o.out);
  if (o.companion > 0) fs::create_directories(fs::path(o.out) / "companion");
  const PinholeCamera cam = PinholeCamera::from(config.camera);
  const int scale = o.scale > 0 ? o.scale : std::max(1, 256 / cam.size);
  PinholeCamera hi = cam;
  hi.size = o.companion;
  RenderScratch scratch;
  std::vector<float> px(static_cast<size_t>(cam.size) * cam.size),
      px_hi(static_cast<size_t>(std::max(0, o.companion)) * std::max(0, o.companion));
  int written = 0;
  for (size_t k = 0; k < positions.size(); k += static_cast<size_t>(o.every)) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%04zu.png", k);
    renderer.render(positions[k], cam, scratch, px.data());
    write_png((fs::path(o.out) / name).string(), px, cam.size, scale);
    if (o.companion > 0) {
      renderer.render(positions[k], hi, scratch, px_hi.data());
      write_png((fs::path(o.out) / "companion" / name).string(), px_hi, hi.size);
    }
    ++written;
  }
  return written;
}

void run_render(const RenderOptions& o) {
  const Config config = render_config(o);
  Scenario scenario;
  std::vector<Vec3> positions = given_positions(o, config, scenario);
  WorldCache worlds;
  const std::shared_ptr<const World> world = worlds.world(config);
  std::fprintf(stderr, "%s\n", world->describe().c_str());
  const std::shared_ptr<const Renderer>& renderer = world->renderer;
  if (positions.empty()) {  // fly the descent
    auto env = environment_factory(world)();
    auto guidance = guidance_factory(o.guidance, config, worlds)();
    std::vector<TrajectoryRow> rows;
    fly_episode(*env, *guidance, scenario, episode_noise_seed(o.seed, scenario.id), &rows);
    for (const TrajectoryRow& r : rows) positions.push_back(r.r_m);
  }
  const int written = write_frames(o, config, *renderer, positions);
  std::printf("%d frames of %dx%d (%s path)%s -> %s\n", written, config.camera.size, config.camera.size,
              renderer->name(), o.companion > 0 ? (" + " + std::to_string(o.companion) + " px companions").c_str() : "",
              o.out.c_str());
}

}  // namespace

void add_render_command(CLI::App& app) {
  auto o = std::make_shared<RenderOptions>();
  CLI::App* cmd = app.add_subcommand(
      "render", "Render a descent's camera frames (any resolution) and high-resolution companions to PNG");
  cmd->add_option("--config", o->config, "Configuration TOML");
  cmd->add_option("--guidance", o->guidance, "Guidance law flying the descent: zemzev or policy")
      ->capture_default_str();
  cmd->add_option("--scenarios", o->scenarios, "Scenario CSV to take the episode from (by --id)");
  cmd->add_option("--id", o->id, "Episode id: index of the seeded draw, or the id in --scenarios")
      ->capture_default_str();
  cmd->add_option("--seed", o->seed, "Master seed")->capture_default_str()->check(non_negative_integer());
  cmd->add_option("--trajectory", o->trajectory, "Replay a trajectory CSV written by `pinpoint sim` instead of flying");
  cmd->add_option("--at", o->at, "Render one frame from this position x,y,z [m, target frame]")
      ->delimiter(',')
      ->expected(3);
  cmd->add_option("--size", o->size, "Frame size N (default: camera.size of the configuration)");
  cmd->add_option("--companion", o->companion, "Size of the companion frames (0: none)")->capture_default_str();
  cmd->add_option("--renderer", o->renderer, "Render path: fast or reference (default: camera.renderer)");
  cmd->add_option("--every", o->every, "Render every k-th step")->capture_default_str();
  cmd->add_option("--scale", o->scale, "PNG pixel replication of the frames (0: up to 256 px)")->capture_default_str();
  cmd->add_option("--out", o->out, "Output folder")->required();
  cmd->callback([o]() { run_render(*o); });
}

}  // namespace pinpoint
