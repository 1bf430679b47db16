#include "sim/results_io.hpp"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>

#include "sim/csv.hpp"
#include "common/error.hpp"
#include "common/format.hpp"

namespace pinpoint {

namespace fs = std::filesystem;

void write_file_atomic(const std::string& path, const std::string& content) {
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(path + ": cannot write (cannot create " + tmp + ")");
    out << content;
    out.flush();
    if (!out) {
      out.close();
      std::remove(tmp.c_str());
      throw InputError(path + ": write failed (disk full?)");
    }
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw InputError(path + ": cannot rename the temporary file into place: " + ec.message());
  }
}

namespace {
// The pid a temporary name ends with (".tmp.<pid>", ".old.<pid>", ".write-test.<pid>"),
// or 0.
pid_t pid_suffix(const std::string& name, const std::string& marker) {
  const auto at = name.rfind(marker);
  if (at == std::string::npos) return 0;
  const std::string digits = name.substr(at + marker.size());
  if (digits.empty() || digits.size() > 9 || digits.find_first_not_of("0123456789") != std::string::npos) return 0;
  return static_cast<pid_t>(std::stol(digits));
}
bool process_is_dead(pid_t pid) { return pid > 0 && ::kill(pid, 0) != 0 && errno == ESRCH; }
}  // namespace

void remove_stale_temp_files(const std::string& dir, const std::vector<std::string>& names) {
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    const auto at = name.rfind(".tmp.");
    if (at == std::string::npos || std::find(names.begin(), names.end(), name.substr(0, at)) == names.end()) continue;
    const pid_t pid = pid_suffix(name, ".tmp.");
    if (pid == 0 || !process_is_dead(pid) || !fs::is_regular_file(it->path())) continue;
    std::error_code rm;
    fs::remove(it->path(), rm);
    if (!rm) std::fprintf(stderr, "%s: removed %s, left by a run that died (pid %d)\n", dir.c_str(), name.c_str(), pid);
  }
}

void ensure_writable_dir(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) {
    throw InputError(dir + ": cannot create the output folder" +
                     (ec ? ": " + ec.message() : std::string(" (a file is in the way)")));
  }
  // The probe's name is unique to this process and removed at once: nothing of the
  // user's can have it.
  const std::string probe = (fs::path(dir) / (".write-test." + std::to_string(::getpid()))).string();
  {
    std::ofstream out(probe, std::ios::app);
    if (!out) throw InputError(dir + ": the output folder is not writable");
  }
  std::remove(probe.c_str());
}

void prepare_output_dir(const std::string& dir, const std::vector<std::string>& names) {
  ensure_writable_dir(dir);
  remove_stale_temp_files(dir, names);
}

namespace {
const char* const kRunFiles[] = {"episodes.csv",      "summary.json", "config.toml", "run.json",  "link.json",
                                 "link_episodes.csv", "campaign.csv", "optimal.csv", "sweep.csv", "sweep.png"};

bool digits_only(const std::string& s) { return !s.empty() && s.find_first_not_of("0123456789") == std::string::npos; }

// `name` is `base` or an atomic write's temporary `base.tmp.<pid>` of it.
bool is_file_or_temp(const std::string& name, const std::string& base) {
  if (name == base) return true;
  return name.size() > base.size() + 5 && name.compare(0, base.size() + 5, base + ".tmp.") == 0 &&
         digits_only(name.substr(base.size() + 5));
}
bool numbered(const std::string& name, const std::string& prefix, const std::string& suffix) {
  if (name.size() <= prefix.size() + suffix.size() || name.compare(0, prefix.size(), prefix) != 0) return false;
  const auto at = name.rfind(suffix);
  return at != std::string::npos && at >= prefix.size() &&
         digits_only(name.substr(prefix.size(), at - prefix.size())) &&
         (name.size() == at + suffix.size() || is_file_or_temp(name.substr(at), suffix));
}

// What a folder of a run holds; only these are ever replaced with the folder: the run
// files and their temporaries at the top, trajectories/episode_N.csv,
// frames/episode_N/frame_K.png, cells/N/episodes.csv (a sweep) and the run folders of a
// hil campaign (each a run folder itself).
enum class RunPart { kRun, kTrajectories, kFrames, kFrameEpisode, kCells, kCell };

bool run_file(RunPart part, const std::string& e) {
  switch (part) {
    case RunPart::kRun: {
      bool ours = numbered(e, ".write-test.", "");
      for (const char* k : kRunFiles) ours = ours || is_file_or_temp(e, k);
      return ours;
    }
    case RunPart::kTrajectories:
      return numbered(e, "episode_", ".csv");
    case RunPart::kFrameEpisode:
      return numbered(e, "frame_", ".png");
    case RunPart::kCell:
      return is_file_or_temp(e, "episodes.csv");
    default:
      return false;
  }
}

// The sub-folder kind of entry `e` of a `part` folder, or false when runs write none.
bool run_folder(RunPart part, const fs::path& p, const std::string& e, int depth, RunPart& sub) {
  std::error_code ec;
  if (part == RunPart::kRun) {
    if (e == "trajectories")
      sub = RunPart::kTrajectories;
    else if (e == "frames")
      sub = RunPart::kFrames;
    else if (e == "cells")
      sub = RunPart::kCells;
    else if (depth == 0 && fs::exists(p / "run.json", ec))
      sub = RunPart::kRun;  // a campaign's run
    else
      return false;
    return true;
  }
  if (part == RunPart::kFrames && numbered(e, "episode_", ""))
    sub = RunPart::kFrameEpisode;
  else if (part == RunPart::kCells && digits_only(e))
    sub = RunPart::kCell;
  else
    return false;
  return true;
}

// The first entry under `dir` that no pinpoint run writes ("sub/entry"), or "".
std::string foreign_entry(const fs::path& dir, RunPart part = RunPart::kRun, int depth = 0) {
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const fs::path& p = it->path();
    const std::string e = p.filename().string();
    const fs::file_status st = fs::symlink_status(p, ec);
    RunPart sub = RunPart::kRun;
    if (fs::is_directory(st) && run_folder(part, p, e, depth, sub)) {
      const std::string bad = foreign_entry(p, sub, depth + 1);
      if (!bad.empty()) return e + "/" + bad;
    } else if (!fs::is_regular_file(st) || !run_file(part, e)) {
      return e;
    }
  }
  return "";
}
}  // namespace

StagedOutputDir::StagedOutputDir(const std::string& dir) : final_(dir) {
  if (final_.empty()) throw InputError("--out: empty folder name");
  fs::path p = fs::path(final_).lexically_normal();
  if (p.filename().empty()) p = p.parent_path();  // "out/" -> "out"
  const fs::path parent = p.parent_path().empty() ? fs::path(".") : p.parent_path();
  const std::string name = p.filename().string();
  if (name.empty() || name == "." || name == "..") {
    throw InputError(final_ + ": give a folder of its own for the run's results (it is replaced as a whole)");
  }
  std::error_code ec;
  if (fs::exists(p, ec)) {
    if (!fs::is_directory(p, ec)) throw InputError(final_ + ": cannot create the output folder (a file is in the way)");
    // A folder is replaced only when it holds nothing but an earlier run's results.
    const std::string bad = foreign_entry(p);
    if (!bad.empty()) {
      throw InputError(final_ + ": the folder holds '" + bad +
                       "', which is not a pinpoint run's result; give a new "
                       "or empty folder, or move it away (an earlier run's folder is replaced as a whole)");
    }
  }
  try {
    ensure_writable_dir(parent.string());  // the parent is the user's: nothing in it is swept
  } catch (const InputError& e) {
    throw InputError(final_ + ": cannot create the output folder (" + e.what() + ")");
  }
  // Staging folders of runs that died: removed (an interrupted swap is undone first).
  for (fs::directory_iterator it(parent, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string e = it->path().filename().string();
    const std::string base = "." + name;
    const bool staging = e.rfind(base + ".tmp.", 0) == 0 && process_is_dead(pid_suffix(e, ".tmp."));
    const bool old = e.rfind(base + ".old.", 0) == 0 && process_is_dead(pid_suffix(e, ".old."));
    if ((staging || old) && !foreign_entry(it->path()).empty()) {
      std::fprintf(stderr, "%s: left %s as it is: it holds files no run wrote\n", final_.c_str(), e.c_str());
    } else if (staging) {
      fs::remove_all(it->path(), ec);
    } else if (old) {
      std::error_code e2;
      if (!fs::exists(p, e2))
        fs::rename(it->path(), p, e2);
      else
        fs::remove_all(it->path(), e2);
    }
    ec.clear();
  }
  staging_ = (parent / ("." + name + ".tmp." + std::to_string(::getpid()))).string();
  old_ = (parent / ("." + name + ".old." + std::to_string(::getpid()))).string();
  final_path_ = p.string();
  fs::remove_all(staging_, ec);
  fs::create_directories(staging_, ec);
  if (ec)
    throw InputError(final_ + ": cannot create the output folder: " + ec.message() + " (staging " + staging_ + ")");
  ensure_writable_dir(staging_);
}

StagedOutputDir::~StagedOutputDir() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

void StagedOutputDir::commit() {
  std::error_code ec;
  const bool had = fs::exists(final_path_, ec);
  if (had) {
    fs::rename(final_path_, old_, ec);
    if (ec)
      throw InputError(final_ + ": cannot move the earlier run aside: " + ec.message() + " (results in " + staging_ +
                       ")");
  }
  fs::rename(staging_, final_path_, ec);
  if (ec) {
    std::error_code back;
    if (had) fs::rename(old_, final_path_, back);
    throw InputError(final_ + ": cannot move the results into place: " + ec.message() + " (results in " + staging_ +
                     ")");
  }
  committed_ = true;
  if (had) fs::remove_all(old_, ec);
}

const char* const kEpisodesHeader =
    "id,x,y,z,vx,vy,vz,g_scale,m0_scale,failure_axis,failure_factor,pos_err_m,vel_err_ms,fuel_kg,tf_s,success,"
    "violations,"
    "fuel_opt_kg,fuel_ratio,optimal";

std::string episodes_csv(const std::vector<EpisodeRecord>& records) {
  std::ostringstream os;
  // A guidance flying a navigation estimate adds its navigation error at touchdown.
  bool nav = false;
  for (const auto& r : records) nav = nav || std::isfinite(r.nav_pos_err_m);
  os << kEpisodesHeader << (nav ? ",nav_pos_err_m,nav_vel_err_mps" : "") << "\n";
  for (const auto& r : records) {
    os << scenario_csv_fields(r.scenario) << ',' << format_double(r.pos_err_m) << ',' << format_double(r.vel_err_mps)
       << ',' << format_double(r.fuel_kg) << ',' << format_double(r.tf_s) << ',' << (r.success ? 1 : 0) << ','
       << violation_names(r.violations) << ',';
    // The optimum's columns stay empty where it was not computed or has no value.
    if (std::isfinite(r.fuel_opt_kg))
      os << format_double(r.fuel_opt_kg) << ',' << format_double(r.fuel_kg / r.fuel_opt_kg);
    else
      os << ',';
    os << ',' << r.optimal_status;
    if (nav) os << ',' << format_double(r.nav_pos_err_m) << ',' << format_double(r.nav_vel_err_mps);
    os << "\n";
  }
  return os.str();
}

std::string summary_json(const Summary& s, const std::string& guidance, uint64_t seed) {
  auto stats = [](const Stats& st) { return nlohmann::json{{"mean", st.mean}, {"std", st.std}, {"max", st.max}}; };
  nlohmann::json j;
  j["guidance"] = guidance;
  j["seed"] = seed;
  j["episodes"] = s.episodes;
  j["pos_err_m"] = stats(s.pos_err_m);
  j["vel_err_ms"] = stats(s.vel_err_mps);
  j["fuel_kg"] = stats(s.fuel_kg);
  j["tf_s"] = stats(s.tf_s);
  j["success_rate"] = s.success_rate;
  j["crossed"] = s.crossed;
  j["with_violations"] = s.with_violations;
  return j.dump(2) + "\n";
}

const char* const kTrajectoryHeader =
    "t_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,m_kg,tcmd_x_n,tcmd_y_n,tcmd_z_n,t_x_n,t_y_n,t_z_n,reward,alt_meas_m,vz_meas_"
    "mps";

std::string trajectory_csv(const std::vector<TrajectoryRow>& rows) {
  std::ostringstream os;
  os << kTrajectoryHeader << "\n";
  for (const auto& r : rows) {
    os << format_double(r.t_s);
    for (int i = 0; i < 3; ++i) os << ',' << format_double(r.r_m[i]);
    for (int i = 0; i < 3; ++i) os << ',' << format_double(r.v_mps[i]);
    os << ',' << format_double(r.m_kg);
    for (int i = 0; i < 3; ++i) os << ',' << format_double(r.thrust_cmd_n[i]);
    for (int i = 0; i < 3; ++i) os << ',' << format_double(r.thrust_n[i]);
    os << ',' << format_double(r.reward) << ',' << format_double(r.alt_meas_m) << ',' << format_double(r.vz_meas_mps)
       << "\n";
  }
  return os.str();
}

std::vector<TrajectoryRow> read_trajectory_csv(const std::string& path) {
  check_readable_file(path, "a trajectory CSV");
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open trajectory CSV");
  const std::vector<std::string> header = split_csv_line(kTrajectoryHeader);
  std::string line;
  if (!std::getline(in, line)) throw InputError(path + ":1: not a trajectory CSV: the file is empty");
  if (split_csv_line(line) != header) {
    throw InputError(path + ":1: not a trajectory CSV: " + header_problem(line, kTrajectoryHeader));
  }
  std::vector<TrajectoryRow> rows;
  for (int line_no = 2; std::getline(in, line); ++line_no) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::vector<std::string> f = split_csv_line(line);
    const std::string at = path + ":" + std::to_string(line_no);
    if (f.size() != header.size()) {
      throw InputError(at + ": " + std::to_string(f.size()) + " columns, expected " + std::to_string(header.size()));
    }
    double v[17];
    for (size_t i = 0; i < header.size(); ++i) {
      v[i] = parse_csv_number(f[i], at, header[i]);
      // Time, pose, velocity and mass must be finite (a NaN position would reach the
      // renderer); the measured altitude columns are NaN where the altimeter was invalid.
      if (i < 8 && !std::isfinite(v[i]))
        throw InputError(at + ": column '" + header[i] + "' value '" + f[i] + "' is not finite");
    }
    rows.push_back({v[0], Vec3(v[1], v[2], v[3]), Vec3(v[4], v[5], v[6]), v[7], Vec3(v[8], v[9], v[10]),
                    Vec3(v[11], v[12], v[13]), v[14], v[15], v[16]});
  }
  if (rows.empty()) throw InputError(path + ": no trajectory rows after the header");
  return rows;
}

std::string summary_table(const Summary& s, const std::string& label) {
  std::ostringstream os;
  os << std::fixed;
  os << "| " << std::left << std::setw(28) << "guidance"
     << " | pos mean | pos std | pos max | vel mean | vel std | vel max | fuel mean | success | N    |\n";
  os << "|" << std::string(30, '-')
     << "|----------|---------|---------|----------|---------|---------|-----------|---------|------|\n";
  os << "| " << std::setw(28) << label << std::right << " | " << std::setprecision(2) << std::setw(6)
     << s.pos_err_m.mean << " m | " << std::setw(5) << s.pos_err_m.std << " m | " << std::setw(5) << s.pos_err_m.max
     << " m | " << std::setw(4) << s.vel_err_mps.mean << " m/s | " << std::setw(3) << s.vel_err_mps.std << " m/s | "
     << std::setw(3) << s.vel_err_mps.max << " m/s | " << std::setprecision(1) << std::setw(6) << s.fuel_kg.mean
     << " kg | " << std::setw(6) << 100.0 * s.success_rate << "% | " << std::setw(4) << s.episodes << " |\n";
  return os.str();
}

}  // namespace pinpoint
