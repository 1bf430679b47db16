// pinpoint hil: the rig. The simulator flies the episodes in lockstep with a separate
// flight-computer process (host build, or aarch64 under qemu-aarch64) over the framed
// link, optionally injecting link faults, and writes the same episodes.csv/summary.json
// as `pinpoint eval` plus the link measurements (link.json, link_episodes.csv).
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "commands.hpp"
#include "map_header.hpp"
#include "nav/flight_map.hpp"
#include "bridge/flight_config.hpp"
#include "bridge/flight_policy.hpp"
#include "bridge/hil/hil_guidance.hpp"
#include "progress.hpp"
#include "run_context.hpp"
#include "common/error.hpp"
#include "common/format.hpp"
#include "common/output_files.hpp"
#include "sim/results_io.hpp"

namespace pinpoint {
namespace {

namespace fs = std::filesystem;

struct HilCliOptions {
  std::string flight_exe;
  std::string runner;
  std::string arith = "float";
  std::string medium = "pipe";
  std::string scenarios;
  int64_t episodes = 4;
  uint64_t seed = 1;
  std::string config;
  std::string out;
  int threads = 1;
  int deadline_ms = 200;
  std::string inject = "none";
  int inject_start = 20;
  int inject_every = 50;
  int inject_param = 0;
  std::string campaign;
  std::string assurance = "off";
  std::string monitor_nav = "trn";
};

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t i = std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size() - 1) + 0.5));
  return v[i];
}

nlohmann::json link_summary(const std::vector<LinkEpisodeStats>& eps, const HilOptions& h) {
  std::vector<double> lat;
  int64_t steps = 0, lost = 0, misses = 0, repeated = 0, rejected = 0, injected = 0, crashed = 0, killed = 0, stuck = 0,
          replies = 0;
  uint32_t status = 0, link = 0;
  for (const auto& e : eps) {
    lat.insert(lat.end(), e.latency_us.begin(), e.latency_us.end());
    steps += e.steps;
    lost += e.lost;
    misses += e.deadline_misses;
    repeated += e.repeated;
    rejected += e.rejected;
    injected += e.injected;
    crashed += e.fc_crashed ? 1 : 0;
    killed += e.fc_killed ? 1 : 0;
    stuck += e.fc_stuck ? 1 : 0;
    replies += e.replies;
    status |= e.status_bits;
    link |= e.link_bits;
  }
  nlohmann::json j;
  j["fault"] = link_fault_name(h.fault.kind);
  j["deadline_ms"] = h.deadline.count();
  j["steps"] = steps;
  j["injected"] = injected;
  j["latency_us"] = {{"median", percentile(lat, 0.5)},
                     {"p99", percentile(lat, 0.99)},
                     {"max", lat.empty() ? 0.0 : *std::max_element(lat.begin(), lat.end())}};
  j["deadline_misses"] = misses;
  j["frames_lost"] = lost;
  j["frames_rejected"] = rejected;
  j["frames_repeated"] = repeated;
  j["fc_crashed_episodes"] = crashed;
  j["fc_killed_episodes"] = killed;
  j["fc_stuck_episodes"] = stuck;
  j["replies"] = replies;
  j["status_bits_seen"] = status;
  j["link_bits_seen"] = link;
  return j;
}

std::string link_episodes_csv(const std::vector<LinkEpisodeStats>& eps) {
  std::ostringstream os;
  os << "id,steps,injected,replies,lost,deadline_misses,repeated,rejected,status_bits,link_bits,fc_killed,fc_crashed,"
        "latency_median_us\n";
  for (const auto& e : eps) {
    os << e.id << ',' << e.steps << ',' << e.injected << ',' << e.replies << ',' << e.lost << ',' << e.deadline_misses
       << ',' << e.repeated << ',' << e.rejected << ",0x" << std::hex << e.status_bits << ",0x" << e.link_bits
       << std::dec << ',' << (e.fc_killed ? 1 : 0) << ',' << (e.fc_crashed ? 1 : 0) << ','
       << format_double(percentile(e.latency_us, 0.5)) << "\n";
  }
  return os.str();
}

struct RunResult {
  Summary summary;
  nlohmann::json link;
};

RunResult run_one(const HilCliOptions& o, const Config& config, const EnvironmentFactory& make_env,
                  const std::vector<Scenario>& scenarios, const HilOptions& h, const std::string& out,
                  const std::string& label) {
  ensure_writable_dir(out);  // inside the run's staging folder (run_hil)
  record_run(out, config, o.seed, "hil:" + label);
  auto sink = std::make_shared<LinkStatsSink>();
  const GuidanceFactory make_guidance = [h, sink]() { return std::make_unique<HilGuidance>(h, sink); };
  ProgressLine progress("hil " + label, "episodes");
  BatchOptions bo;
  bo.threads = o.threads;
  bo.progress = [&progress](size_t done, size_t total) { progress.update(done, total); };
  const std::vector<EpisodeRecord> records = run_batch(scenarios, o.seed, make_env, make_guidance, bo);
  progress.finish();
  const std::vector<LinkEpisodeStats> eps = sink->sorted();
  RunResult r{summarize(records), link_summary(eps, h)};
  // A flight computer that never answered, crashed or stopped reading makes the run
  // worthless (every step flown on held commands): refused, nothing is kept.
  const std::string exe = "--flight-exe " + o.flight_exe + (o.runner.empty() ? "" : " (--runner " + o.runner + ")");
  const int64_t steps = r.link["steps"].get<int64_t>();
  if (steps > 0 && r.link["replies"].get<int64_t>() == 0) {
    throw InputError(exe + ": the flight computer never answered (" + std::to_string(steps) + " of " +
                     std::to_string(steps) + " steps missed their deadline" +
                     (label == "none" ? "" : ", fault " + label) + ")");
  }
  std::string bad_ids;
  for (const auto& e : eps) {
    if (e.fc_crashed || e.fc_stuck)
      bad_ids += (bad_ids.empty() ? "" : ", ") + std::to_string(e.id) + (e.fc_stuck ? " (stopped reading)" : "");
  }
  if (!bad_ids.empty()) {
    throw InputError(exe + ": the flight computer crashed or stopped reading during the run" +
                     (label == "none" ? std::string() : " with fault " + label) + " (episodes " + bad_ids +
                     "); results not written");
  }
  write_file_atomic((fs::path(out) / "episodes.csv").string(), episodes_csv(records));
  write_file_atomic((fs::path(out) / "link_episodes.csv").string(), link_episodes_csv(eps));
  write_file_atomic((fs::path(out) / "link.json").string(), r.link.dump(2) + "\n");
  write_file_atomic((fs::path(out) / "summary.json").string(), summary_json(r.summary, "hil:" + label, o.seed));
  return r;
}

void check_flight_exe(const HilCliOptions& o) {
  if (!fs::exists(o.flight_exe)) throw InputError("--flight-exe: " + o.flight_exe + ": no such file");
  if (fs::is_directory(o.flight_exe))
    throw InputError("--flight-exe: " + o.flight_exe + ": is a folder, not a program");
  if (!fs::is_regular_file(o.flight_exe)) throw InputError("--flight-exe: " + o.flight_exe + ": not a regular file");
  // Under a --runner (qemu) the file is the emulator's input; alone it must be executable.
  if (o.runner.empty() && ::access(o.flight_exe.c_str(), X_OK) != 0) {
    throw InputError("--flight-exe: " + o.flight_exe + ": not executable");
  }
}

// The rig's options from the command line: the flight computer's command (runner, program,
// arithmetic, its own deadline, the executive's configuration of the world), the link
// medium, the deadline and the fault to inject.
HilOptions rig_options(const HilCliOptions& o, const Config& config) {
  HilOptions h;
  h.process.argv = split_words(o.runner);
  h.process.argv.push_back(o.flight_exe);
  h.process.argv.push_back("--arith");
  parse_flight_arith(o.arith);  // refuses anything but float / fixed
  h.process.argv.push_back(o.arith);
  // The computer's own deadline: three periods without a sensor frame and it steps alone.
  h.process.argv.push_back("--deadline-ms");
  h.process.argv.push_back(std::to_string(3 * o.deadline_ms));
  const std::string source = o.config.empty() ? std::string("configuration") : o.config;
  if (o.assurance != "on" && o.assurance != "off")
    throw InputError("--assurance: '" + o.assurance + "' is neither on nor off");
  flight::FlightConfig fc = flight_config(config, source);
  fc.monitor.enabled = o.assurance == "on";
  h.monitored = fc.monitor.enabled;
  for (const std::string& w : flight_computer_args(fc, config.camera.size)) {
    h.process.argv.push_back(w);
  }
  if (o.medium == "pipe")
    h.process.medium = LinkMedium::kPipe;
  else if (o.medium == "pty")
    h.process.medium = LinkMedium::kPty;
  else
    throw InputError("--link: unknown medium '" + o.medium + "' (known: pipe, pty)");
  h.deadline = std::chrono::milliseconds(o.deadline_ms);
  if (o.inject_start < 0) throw InputError("--inject-start: must be >= 0, got " + std::to_string(o.inject_start));
  if (o.inject_every < 0)
    throw InputError("--inject-every: must be >= 0 (0: once), got " + std::to_string(o.inject_every));
  h.fault = {parse_link_fault(o.inject), o.inject_start, o.inject_every, o.inject_param};
  return h;
}

void print_link_line(const RunResult& r, const std::string& out) {
  std::printf(
      "link: latency median %.0f us, p99 %.0f us, max %.0f us; deadline misses %lld, lost %lld, rejected %lld, "
      "repeated %lld -> %s\n",
      r.link["latency_us"]["median"].get<double>(), r.link["latency_us"]["p99"].get<double>(),
      r.link["latency_us"]["max"].get<double>(), static_cast<long long>(r.link["deadline_misses"].get<int64_t>()),
      static_cast<long long>(r.link["frames_lost"].get<int64_t>()),
      static_cast<long long>(r.link["frames_rejected"].get<int64_t>()),
      static_cast<long long>(r.link["frames_repeated"].get<int64_t>()), out.c_str());
}

// One campaign row: the CSV line and the terminal table's.
std::string campaign_row(const std::string& name, const RunResult& r) {
  const auto& L = r.link;
  std::ostringstream csv;
  csv << name << ',' << r.summary.episodes << ',' << r.summary.crossed << ',' << format_double(r.summary.success_rate)
      << ',' << format_double(r.summary.pos_err_m.mean) << ',' << format_double(r.summary.vel_err_mps.mean) << ','
      << L["injected"] << ',' << L["frames_lost"] << ',' << L["frames_rejected"] << ',' << L["frames_repeated"] << ','
      << L["deadline_misses"] << ',' << L["fc_crashed_episodes"] << ',' << L["fc_killed_episodes"] << ','
      << L["status_bits_seen"] << ',' << L["link_bits_seen"] << ','
      << format_double(L["latency_us"]["median"].get<double>()) << "\n";
  std::printf("| %s | %zu | %zu | %.0f%% | %.2f m | %.2f m/s | %lld | %lld | %lld | %lld | %lld | 0x%x | 0x%x |\n",
              name.c_str(), r.summary.episodes, r.summary.crossed, 100.0 * r.summary.success_rate,
              r.summary.pos_err_m.mean, r.summary.vel_err_mps.mean,
              static_cast<long long>(L["injected"].get<int64_t>()),
              static_cast<long long>(L["frames_lost"].get<int64_t>()),
              static_cast<long long>(L["frames_rejected"].get<int64_t>()),
              static_cast<long long>(L["frames_repeated"].get<int64_t>()),
              static_cast<long long>(L["fc_crashed_episodes"].get<int64_t>()), L["status_bits_seen"].get<uint32_t>(),
              L["link_bits_seen"].get<uint32_t>());
  std::fflush(stdout);
  return csv.str();
}

// The campaign: a clean run, then every fault kind in turn on the same scenarios.
void run_campaign(const HilCliOptions& o, const Config& config, const EnvironmentFactory& make_env,
                  const std::vector<Scenario>& scenarios, const HilOptions& h, StagedOutputDir& staged) {
  std::vector<LinkFault> kinds = {LinkFault::kNone};
  for (LinkFault f : all_link_faults()) kinds.push_back(f);
  std::string csv =
      "fault,episodes,crossed,success_rate,pos_err_mean_m,vel_err_mean_ms,injected,frames_lost,frames_rejected,"
      "frames_repeated,deadline_misses,fc_crashed_episodes,fc_killed_episodes,status_bits_seen,link_bits_seen,"
      "latency_median_us\n";
  std::printf(
      "| fault | episodes | crossed | success | pos mean | vel mean | injected | lost | rejected | repeated | FC "
      "crashed | status bits | link bits |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (LinkFault f : kinds) {
    HilOptions hf = h;
    hf.fault.kind = f;
    const std::string name = link_fault_name(f);
    csv += campaign_row(name,
                        run_one(o, config, make_env, scenarios, hf, (fs::path(staged.path()) / name).string(), name));
  }
  write_file_atomic((fs::path(staged.path()) / "campaign.csv").string(), csv);
  staged.commit();
}

void run_hil(const HilCliOptions& o) {
  ::signal(SIGPIPE, SIG_IGN);  // a dead flight computer is an outcome, not a crash of ours
  // SIGCHLD may come ignored from the parent (then children are reaped automatically and
  // their exit is unknown): the rig needs it to see how a flight computer ended.
  ::signal(SIGCHLD, SIG_DFL);
  const Config config = load_run_config(o.config);
  if (o.episodes <= 0) throw InputError("--episodes: must be positive, got " + std::to_string(o.episodes));
  if (o.threads < 1)
    throw InputError("--threads: must be >= 1 (one flight computer each), got " + std::to_string(o.threads));
  if (o.deadline_ms <= 0) throw InputError("--deadline-ms: must be positive, got " + std::to_string(o.deadline_ms));
  check_flight_exe(o);
  const std::vector<Scenario> scenarios =
      o.scenarios.empty() ? sample_scenarios(config, o.seed, o.episodes) : read_scenarios_csv(o.scenarios);
  HilOptions h = rig_options(o, config);
  if (o.monitor_nav != "trn" && o.monitor_nav != "readout")
    throw InputError("--monitor-nav: '" + o.monitor_nav + "' is neither trn nor readout");
  WorldCache worlds;
  const EnvironmentFactory make_env = environment_factory(config, worlds);  // the world, built once
  if (!o.campaign.empty() && o.campaign != "all") {
    throw InputError("--campaign: only 'all' (every fault kind in turn) is known, got '" + o.campaign + "'");
  }
  // Written whole or not at all: a staging folder moved into place at the end.
  StagedOutputDir staged(o.out);
  if (h.monitored && o.monitor_nav == "trn") {
    // The monitor's navigation map, built for the world flown, goes to the computer as a
    // file (OUT/trn_map.bin, `pinpoint map`'s blob).
    const auto map = nav::build_flight_map(*nav::reference_map_for(*worlds.world(config)), config);
    const std::string path = (std::filesystem::path(staged.path()) / "trn_map.bin").string();
    ground::map_export::write_trn_map(path, *map, "pinpoint hil");
    h.process.argv.push_back("--map");
    h.process.argv.push_back(path);
  }
  if (!o.campaign.empty()) return run_campaign(o, config, make_env, scenarios, h, staged);
  const RunResult r = run_one(o, config, make_env, scenarios, h, staged.path(), link_fault_name(h.fault.kind));
  staged.commit();
  std::printf("%s", summary_table(r.summary, "hil " + o.arith).c_str());
  print_link_line(r, o.out);
}

}  // namespace

void add_hil_command(CLI::App& app) {
  auto o = std::make_shared<HilCliOptions>();
  CLI::App* cmd = app.add_subcommand(
      "hil", "Fly episodes against a separate flight-computer process over the framed link (the rig)");
  cmd->add_option("--flight-exe", o->flight_exe,
                  "Flight-computer program (build/release/bin/flight_computer, or the aarch64 one)")
      ->required();
  cmd->add_option("--runner", o->runner,
                  "Emulator command in front of it, e.g. \"qemu-aarch64 -L /usr/aarch64-linux-gnu\"");
  cmd->add_option("--arith", o->arith, "Flight arithmetic: float or fixed")->capture_default_str();
  cmd->add_option("--link", o->medium, "Link medium: pipe (stdin/stdout) or pty (pseudo-terminal)")
      ->capture_default_str();
  BatchFlags batch{&o->scenarios, &o->episodes, &o->seed, &o->config, &o->out, &o->threads};
  batch.threads_help = "Worker threads, one flight computer each";
  add_batch_options(*cmd, batch);
  cmd->add_option("--deadline-ms", o->deadline_ms, "Reply deadline per guidance step [ms]")->capture_default_str();
  cmd->add_option(
         "--inject", o->inject,
         "Fault: none, crc, drop, duplicate, out_of_order, delay, truncate, nan_payload, garbage_payload, stall, kill")
      ->capture_default_str();
  cmd->add_option("--inject-start", o->inject_start, "First step of each episode with the fault")
      ->capture_default_str();
  cmd->add_option("--inject-every", o->inject_every, "Then every N steps (0: once)")->capture_default_str();
  cmd->add_option("--inject-param", o->inject_param, "Delay [ms] or stall length [steps] (0: default 50 ms / 5 steps)")
      ->capture_default_str();
  cmd->add_option("--assurance", o->assurance,
                  "The flight executive's runtime monitor and fallback on the computer (docs/icd.md §12): on or off; "
                  "episodes.csv then records the fallback's switch_step and switch_reason")
      ->capture_default_str();
  cmd->add_option("--monitor-nav", o->monitor_nav,
                  "With --assurance on, the computer's navigator: trn (a map built for the world, OUT/trn_map.bin) or "
                  "readout (fuses the network's read-out)")
      ->capture_default_str();
  cmd->add_option("--campaign", o->campaign, "'all': a clean run, then every fault kind in turn; OUT/campaign.csv");
  cmd->callback([o]() { run_hil(*o); });
}

}  // namespace pinpoint
