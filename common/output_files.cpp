#include "common/output_files.hpp"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "common/error.hpp"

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

std::string temp_file_target(const std::string& name) {
  const auto at = name.rfind(".tmp.");
  if (at == std::string::npos) return "";
  const std::string digits = name.substr(at + 5);
  if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos) return "";
  return name.substr(0, at);
}

bool is_stale_temp(const std::string& name) {
  const pid_t pid = pid_suffix(name, ".tmp.");
  return pid != 0 && process_is_dead(pid);
}

void remove_stale_temp_files(const std::string& dir, const std::vector<std::string>& names) {
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    const std::string target = temp_file_target(name);
    if (target.empty() || std::find(names.begin(), names.end(), target) == names.end()) continue;
    if (!is_stale_temp(name) || !fs::is_regular_file(it->path())) continue;
    std::error_code rm;
    fs::remove(it->path(), rm);
    if (!rm) std::fprintf(stderr, "%s: removed %s, left by a run that died\n", dir.c_str(), name.c_str());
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
  return name == base || temp_file_target(name) == base;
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
// shadow/episode_N.csv (eval --shadow), frames/episode_N/frame_K.png, cells/N/episodes.csv (a sweep) and the run folders of a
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
    if (e == "trajectories" || e == "shadow")
      sub = RunPart::kTrajectories;  // the same episode_N.csv files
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

}  // namespace pinpoint
