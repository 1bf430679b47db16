// pinpoint nav-profile: the terrain-relative navigation error against altitude. Flies
// trn-zemzev episodes with camera frames of each requested size (the same world, terrain
// and reference map; only the frame size differs) and bins every step's TRN fix and
// filter estimate by the true height above the ground: OUT/nav_profile.csv, .md, .png.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>

#include "commands.hpp"
#include "common/format.hpp"
#include "nav/nav_profile.hpp"
#include "progress.hpp"
#include "run_context.hpp"
#include "common/error.hpp"
#include "common/output_files.hpp"

namespace pinpoint {
namespace {

struct NavProfileOptions {
  std::vector<int> sizes{16, 64, 256};
  int64_t episodes = 20;
  uint64_t seed = 1;
  double band_m = 250.0;
  std::string config;
  std::string out;
  int threads = 0;
};

// trn-zemzev whose steps are logged under the episode's id.
class LoggedTrn final : public Guidance, public NavigatingGuidance {
 public:
  using Logs = std::map<int64_t, std::vector<nav::NavStep>>;
  LoggedTrn(std::shared_ptr<const nav::ReferenceMap> map, const Config& c, Logs* logs, std::mutex* mutex)
      : g_(std::move(map), c), logs_(logs), mutex_(mutex) {
    g_.on_step = [this](const nav::NavStep& s) { steps_.push_back(s); };
  }
  void reset(const Scenario& s) override {
    flush();
    id_ = s.id;
    g_.reset(s);
  }
  Vec3 command_n(const Observation& obs) override { return g_.command_n(obs); }
  NavigationError navigation_error() const override { return g_.navigation_error(); }
  ~LoggedTrn() override { flush(); }

 private:
  void flush() {
    if (id_ < 0) return;
    std::lock_guard<std::mutex> lock(*mutex_);
    (*logs_)[id_] = std::move(steps_);
    steps_.clear();
  }
  nav::TrnZemZevGuidance g_;
  Logs* logs_;
  std::mutex* mutex_;
  int64_t id_ = -1;
  std::vector<nav::NavStep> steps_;
};

void check_nav_profile_options(const NavProfileOptions& o, const Config& base) {
  if (o.episodes <= 0) throw InputError("--episodes: must be positive, got " + std::to_string(o.episodes));
  // Bands of at least 1 m and at most 10 km: a tiny band made billions of bins (a size
  // that overflowed), a huge one a loop that never ended.
  if (!(o.band_m >= 1.0 && o.band_m <= 10000.0)) {
    throw InputError("--band: must be in [1, 10000] m, got " + format_double(o.band_m));
  }
  for (const int n : o.sizes) {
    if (n < 4 || n > 512) throw InputError("--sizes: frame sizes must be in [4, 512], got " + std::to_string(n));
  }
  if (!base.camera.enabled) throw InputError("nav-profile: needs camera frames, but camera.enabled = false");
}

// The landing table's row for frames of n x n pixels: outcome and navigation error means.
std::string landing_row(int n, const std::vector<EpisodeRecord>& records) {
  double pos = 0, vel = 0, npos = 0, nvel = 0;
  size_t crossed = 0;
  for (const EpisodeRecord& r : records) {
    pos += r.pos_err_m / records.size();
    vel += r.vel_err_mps / records.size();
    npos += r.nav_pos_err_m / records.size();
    nvel += r.nav_vel_err_mps / records.size();
    crossed += r.crossed ? 1 : 0;
  }
  char buf[256];
  std::snprintf(buf, sizeof buf, "| %d px | %.2f | %.3f | %.2f | %.3f | %zu/%zu |\n", n, pos, vel, npos, nvel, crossed,
                records.size());
  return buf;
}

// The trn-zemzev flights with frames of n x n pixels: their navigation profile, and their
// row of the landing table appended to *landing.
nav::NavProfile profile_frame_size(const NavProfileOptions& o, const World& world,
                                   const std::shared_ptr<const nav::ReferenceMap>& map,
                                   const std::vector<Scenario>& scenarios, int n, std::string* landing) {
  auto w = std::make_shared<World>(world);  // same terrain and renderer, frames of n x n
  w->config.camera.size = n;
  const Config& c = w->config;
  LoggedTrn::Logs logs;
  std::mutex mutex;
  ProgressLine progress("nav-profile " + std::to_string(n) + " px", "episodes");
  BatchOptions bo;
  bo.threads = o.threads;
  bo.progress = [&progress](size_t done, size_t total) { progress.update(done, total); };
  const auto records = run_batch(
      scenarios, o.seed, environment_factory(w), [&]() { return std::make_unique<LoggedTrn>(map, c, &logs, &mutex); },
      bo);
  progress.finish();
  nav::NavProfile p(c.target.height_above_ground_m, c.initial.r_max_m.z() + c.target.height_above_ground_m + 250.0,
                    o.band_m, n, c.camera.sensor_mm / c.camera.focal_mm);
  for (const auto& [id, steps] : logs) {
    for (const nav::NavStep& s : steps) p.add(s);
  }
  *landing += landing_row(n, records);
  return p;
}

void run_nav_profile(const NavProfileOptions& o) {
  const Config base = load_run_config(o.config);
  check_nav_profile_options(o, base);
  std::filesystem::create_directories(o.out);
  const std::shared_ptr<const World> world = make_world(base);
  std::fprintf(stderr, "%s\n", world->describe().c_str());
  const auto map = nav::reference_map_for(*world);
  const std::vector<Scenario> scenarios = sample_scenarios(base, o.seed, o.episodes);
  std::vector<nav::NavProfile> profiles;
  std::string landing =
      "| frame | pos mean [m] | vel mean [m/s] | nav pos at touchdown, mean [m] | nav vel at touchdown, mean [m/s] | "
      "crossed |\n|---|---|---|---|---|---|\n";
  for (const int n : o.sizes) profiles.push_back(profile_frame_size(o, *world, map, scenarios, n, &landing));
  const std::filesystem::path out(o.out);
  const std::string table = nav::nav_profile_table(profiles);
  write_file_atomic((out / "nav_profile.csv").string(), nav::nav_profile_csv(profiles));
  write_file_atomic((out / "nav_profile.md").string(), table + "\n" + landing);
  nav::write_nav_profile_png((out / "nav_profile.png").string(), profiles);
  std::printf("%s\n%s", table.c_str(), landing.c_str());
  std::printf("results in %s (nav_profile.csv, nav_profile.md, nav_profile.png)\n", o.out.c_str());
}

}  // namespace

void add_nav_profile_command(CLI::App& app) {
  auto o = std::make_shared<NavProfileOptions>();
  CLI::App* cmd = app.add_subcommand(
      "nav-profile", "Terrain-relative navigation error against altitude (trn-zemzev episodes, several frame sizes)");
  cmd->add_option("--sizes", o->sizes, "Frame sizes N (N x N pixels), e.g. 16,64,256")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--band", o->band_m, "Altitude band width [m]")->capture_default_str();
  BatchFlags batch{nullptr, &o->episodes, &o->seed, &o->config, &o->out, &o->threads};
  batch.episodes_help = "Episodes per frame size";
  add_batch_options(*cmd, batch);
  cmd->callback([o]() { run_nav_profile(*o); });
}

}  // namespace pinpoint
