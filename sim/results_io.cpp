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

#include "common/csv.hpp"
#include "common/error.hpp"
#include "common/format.hpp"
#include "sim/scenario.hpp"

namespace pinpoint {

namespace fs = std::filesystem;

// The scenario's columns (one schema: sim/scenario.hpp), then the episode's outcome.
const std::string kEpisodesHeader =
    std::string(kScenarioHeader) +
    ",pos_err_m,vel_err_ms,fuel_kg,tf_s,success,violations,fuel_opt_kg,fuel_ratio,optimal";

std::string episodes_csv(const std::vector<EpisodeRecord>& records) {
  std::ostringstream os;
  // A guidance flying a navigation estimate adds its navigation error at touchdown.
  bool nav = false;
  bool est = false;  // likewise a guidance reporting a state estimate, its error
  bool mon = false;  // and a monitored guidance, its fallback's switch
  for (const auto& r : records) {
    nav = nav || std::isfinite(r.nav_pos_err_m);
    est = est || std::isfinite(r.est_pos_err_m);
    mon = mon || r.monitored;
  }
  os << kEpisodesHeader << (nav ? ",nav_pos_err_m,nav_vel_err_mps" : "")
     << (est ? ",est_pos_err_m,est_vel_err_mps" : "") << (mon ? ",switch_step,switch_reason" : "") << "\n";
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
    if (est) os << ',' << format_double(r.est_pos_err_m) << ',' << format_double(r.est_vel_err_mps);
    // The switch's columns stay empty in an episode the network flew to the end.
    if (mon && r.switch_step >= 0) os << ',' << r.switch_step << ',' << r.switch_reason;
    if (mon && r.switch_step < 0) os << ",,";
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
