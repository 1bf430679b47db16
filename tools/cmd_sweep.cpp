// pinpoint sweep: one guidance flown over a grid of one or two configuration values (the
// operating envelope: sun, gain, noise, boresight, altimeter bias, or any other key), the
// same scenarios and noise seeds in every cell, so cells differ by the swept values
// alone. Writes OUT/sweep.csv (one row per cell), OUT/cells/<n>/episodes.csv and, when
// python3 with matplotlib is there, OUT/sweep.png (heat maps of success, position and
// velocity error; curves for one parameter) drawn by tools/report/sweep.py.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <sstream>

#include "commands.hpp"
#include "common/error.hpp"
#include "common/format.hpp"
#include "progress.hpp"
#include "run_context.hpp"
#include "common/output_files.hpp"
#include "sim/results_io.hpp"
#include "sim/world.hpp"

namespace pinpoint {
namespace {

struct SweepOptions {
  std::string guidance = "policy";
  std::string arith = "float";
  std::string weights;
  std::vector<std::string> params;  // "section.key=v1,v2,..."
  std::vector<std::string> sets;    // "section.key=value" in every cell
  int64_t episodes = 40;
  uint64_t seed = 1;
  std::string config;
  std::string out;
  int threads = 0;
};

struct Axis {
  std::string key;
  std::vector<std::string> values;
};

Axis parse_axis(const std::string& text, const char* option) {
  const size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size()) {
    throw InputError(std::string(option) + ": '" + text +
                     "' is not SECTION.KEY=V1,V2,... (e.g. camera.sun_elevation_deg=10,20,30)");
  }
  Axis a{text.substr(0, eq), {}};
  std::stringstream ss(text.substr(eq + 1));
  std::string v;
  while (std::getline(ss, v, ',')) {
    if (v.empty()) throw InputError(std::string(option) + ": empty value in '" + text + "'");
    a.values.push_back(v);
  }
  if (a.values.size() > 64)
    throw InputError(std::string(option) + ": at most 64 values per parameter, got " + std::to_string(a.values.size()));
  return a;
}

struct Cell {
  std::vector<std::string> values;  // one per axis
  Config config;
};

// Every cell's configuration, checked before anything is flown (a bad value fails at once).
std::vector<Cell> make_cells(const Config& base, const std::vector<Axis>& axes) {
  std::vector<Cell> cells{Cell{{}, base}};
  for (const Axis& a : axes) {
    std::vector<Cell> next;
    for (const Cell& c : cells) {
      for (const std::string& v : a.values) {
        Cell n = c;
        n.values.push_back(v);
        n.config = with_config_value(c.config, a.key, v, "--param");
        next.push_back(std::move(n));
      }
    }
    cells = std::move(next);
  }
  return cells;
}

std::string csv_header(const std::vector<Axis>& axes) {
  std::string h = "cell";
  for (size_t i = 0; i < axes.size(); ++i) h += ",param_" + std::to_string(i + 1) + ",value_" + std::to_string(i + 1);
  return h +
         ",episodes,landed,success_rate,pos_err_mean_m,pos_err_max_m,vel_err_mean_mps,vel_err_max_mps,fuel_mean_kg\n";
}

std::string csv_row(size_t index, const std::vector<Axis>& axes, const Cell& cell,
                    const std::vector<EpisodeRecord>& records) {
  const Summary s = summarize(records);
  size_t landed = 0;
  for (const EpisodeRecord& r : records) landed += r.success ? 1 : 0;
  std::string row = std::to_string(index);
  for (size_t i = 0; i < axes.size(); ++i) row += "," + axes[i].key + "," + cell.values[i];
  row += "," + std::to_string(s.episodes) + "," + std::to_string(landed) + "," + format_double(s.success_rate) + "," +
         format_double(s.pos_err_m.mean) + "," + format_double(s.pos_err_m.max) + "," +
         format_double(s.vel_err_mps.mean) + "," + format_double(s.vel_err_mps.max) + "," +
         format_double(s.fuel_kg.mean) + "\n";
  return row;
}

// Flies one cell: its own world (terrain and the sun's radiance map), guidance and batch.
std::vector<EpisodeRecord> fly_cell(const SweepOptions& o, const Cell& cell, const std::vector<Scenario>& scenarios,
                                    ProgressLine& progress, size_t done_before, size_t total, WorldCache& worlds) {
  const GuidanceSetup setup = guidance_setup(o.guidance, cell.config, o.arith, o.weights, worlds);
  const EnvironmentFactory make_env = environment_factory(cell.config, worlds);
  BatchOptions bo;
  bo.threads = o.threads;
  bo.progress = [&progress, done_before, total](size_t done, size_t) { progress.update(done_before + done, total); };
  return run_batch(scenarios, o.seed, make_env, setup.make, bo);
}

void draw_figure(const std::string& out) {
  const std::string script = std::string(PINPOINT_SOURCE_DIR) + "/tools/report/sweep.py";
  if (!std::filesystem::exists(script)) return;
  // Debian's interpreter, which has python3-matplotlib (tools/deps.sh), not whatever
  // python3 comes first on the PATH.
  const std::string cmd = "/usr/bin/python3 '" + script + "' '" + out + "/sweep.csv' '" + out + "/sweep.png' >&2";
  if (std::system(cmd.c_str()) != 0) {
    std::fprintf(stderr, "sweep: no figure (/usr/bin/python3 with matplotlib: python3-matplotlib): run %s\n",
                 cmd.c_str());
  }
}

void run_sweep(const SweepOptions& o) {
  Config base = load_run_config(o.config);
  for (const std::string& s : o.sets) {
    const Axis a = parse_axis(s, "--set");
    if (a.values.size() != 1) throw InputError("--set: '" + s + "' must give one value");
    base = with_config_value(base, a.key, a.values[0], "--set");
  }
  if (o.params.empty() || o.params.size() > 2) throw InputError("--param: give one or two parameters to sweep");
  std::vector<Axis> axes;
  for (const std::string& p : o.params) axes.push_back(parse_axis(p, "--param"));
  const std::vector<Cell> cells = make_cells(base, axes);
  const std::vector<Scenario> scenarios = batch_scenarios(base, "", o.episodes, o.seed);
  StagedOutputDir staged(o.out);
  record_run(staged.path(), base, o.seed, o.guidance);
  std::string csv = csv_header(axes);
  ProgressLine progress("sweep " + o.guidance + " (" + std::to_string(cells.size()) + " cells)", "episodes");
  const size_t total = cells.size() * scenarios.size();
  WorldCache worlds;
  std::shared_ptr<const World> held;  // the last cell's world: the next one reuses its terrain
  for (size_t i = 0; i < cells.size(); ++i) {
    held = worlds.world(cells[i].config);  // built while the last one is held; kept for the cell
    const std::vector<EpisodeRecord> records =
        fly_cell(o, cells[i], scenarios, progress, i * scenarios.size(), total, worlds);
    const std::filesystem::path dir = std::filesystem::path(staged.path()) / "cells" / std::to_string(i);
    std::filesystem::create_directories(dir);
    write_file_atomic((dir / "episodes.csv").string(), episodes_csv(records));
    csv += csv_row(i, axes, cells[i], records);
    const Summary s = summarize(records);
    std::string what;
    for (size_t k = 0; k < axes.size(); ++k) what += (k ? ", " : "") + axes[k].key + " = " + cells[i].values[k];
    progress.note(what + ": " + format_double(100.0 * s.success_rate) + " % landed, " +
                  format_double(s.pos_err_m.mean) + " m, " + format_double(s.vel_err_mps.mean) + " m/s");
  }
  progress.finish();
  write_file_atomic((std::filesystem::path(staged.path()) / "sweep.csv").string(), csv);
  staged.commit();
  draw_figure(o.out);
  std::printf("sweep: %zu cells x %zu episodes; results in %s/sweep.csv\n", cells.size(), scenarios.size(),
              o.out.c_str());
}

}  // namespace

void add_sweep_command(CLI::App& app) {
  auto o = std::make_shared<SweepOptions>();
  CLI::App* cmd = app.add_subcommand(
      "sweep", "Fly one guidance over a grid of one or two configuration values (the operating envelope)");
  cmd->add_option("--guidance", o->guidance, "Guidance law, as pinpoint eval --guidance")->capture_default_str();
  cmd->add_option("--arith", o->arith, "Flight arithmetic of the policy: float or fixed")->capture_default_str();
  cmd->add_option("--weights", o->weights, "Policy weights instead of the shipped header (as pinpoint eval)");
  cmd->add_option("--param", o->params, "A swept key and its values, SECTION.KEY=V1,V2,... (once or twice: a grid)")
      ->required();
  cmd->add_option("--set", o->sets, "A key fixed in every cell, SECTION.KEY=VALUE (repeatable)");
  BatchFlags batch{nullptr, &o->episodes, &o->seed, &o->config, &o->out, &o->threads};
  batch.episodes_help = "Episodes per cell (the same scenarios in every cell)";
  add_batch_options(*cmd, batch);
  cmd->callback([o]() { run_sweep(*o); });
}

}  // namespace pinpoint
