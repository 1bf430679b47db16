#include "sim/optimal/optimal_io.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include "common/csv.hpp"
#include "common/error.hpp"
#include "common/format.hpp"
#include "sim/scenario.hpp"

namespace pinpoint {

std::vector<OptimalTrajectory> solve_scenarios(const Config& config, const std::vector<Scenario>& scenarios,
                                               const OptimalOptions& options, int threads,
                                               const std::function<void(size_t, size_t)>& progress) {
  std::vector<OptimalTrajectory> out(scenarios.size());
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  const size_t n = std::min(scenarios.size(), static_cast<size_t>(threads > 0 ? threads : static_cast<int>(hw)));
  std::atomic<size_t> next{0};
  size_t done = 0;
  std::mutex m;
  auto work = [&]() {
    for (size_t i = next++; i < scenarios.size(); i = next++) {
      out[i] = solve_fuel_optimal(descent_problem(config, scenarios[i]), options);
      std::lock_guard<std::mutex> lock(m);
      ++done;
      if (progress) progress(done, scenarios.size());
    }
  };
  std::vector<std::thread> pool;
  for (size_t t = 1; t < n; ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  return out;
}

// The scenario's columns (one schema: sim/scenario.hpp), then the optimum's.
const std::string kOptimalHeader =
    std::string(kScenarioHeader) + ",status,fuel_opt_kg,tf_s,miss_pos_m,miss_vel_mps,lps,message";

std::string optimal_csv(const std::vector<Scenario>& scenarios, const std::vector<OptimalTrajectory>& optima) {
  std::ostringstream os;
  os << kOptimalHeader << "\n";
  for (size_t i = 0; i < scenarios.size(); ++i) {
    const OptimalTrajectory& t = optima[i];
    std::string msg = t.message;
    std::replace(msg.begin(), msg.end(), ',', ';');
    std::replace(msg.begin(), msg.end(), '\n', ' ');
    os << scenario_csv_fields(scenarios[i]) << ',' << optimal_status_name(t.status) << ','
       << (t.ok() ? format_double(t.fuel_kg) : std::string()) << ',' << format_double(t.tf_s) << ','
       << format_double(t.miss_pos_m) << ',' << format_double(t.miss_vel_mps) << ',' << t.solves << ',' << msg << "\n";
  }
  return os.str();
}

std::vector<OptimalRow> read_optimal_csv(const std::string& path) {
  check_readable_file(path, "optimal CSV");
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> header = split_csv_line(kOptimalHeader);
  if (split_csv_line(line) != header) {
    throw InputError(path + ":1: not an optimal.csv of pinpoint optimal: " + header_problem(line, kOptimalHeader));
  }
  std::vector<OptimalRow> rows;
  for (int n = 2; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    const std::string at = path + ":" + std::to_string(n);
    const std::vector<std::string> f = split_csv_line(line);
    if (f.size() != header.size()) {
      throw InputError(at + ": " + std::to_string(f.size()) + " columns, expected " + std::to_string(header.size()));
    }
    OptimalRow r;
    const double id = parse_csv_number(f[0], at, "id");
    if (!(id >= 0) || id != std::floor(id)) throw InputError(at + ": column 'id' value '" + f[0] + "' is not an id");
    r.id = static_cast<int64_t>(id);
    for (const OptimalRow& seen : rows) {
      if (seen.id == r.id) throw InputError(at + ": scenario id " + f[0] + " appears twice");
    }
    // The scenario the optimum was solved for, to check it against the one flown.
    for (int k = 1; k < 11; ++k) r.scenario_fields += (k > 1 ? "," : "") + f[static_cast<size_t>(k)];
    const std::string& st = f[11];
    if (st == "optimal")
      r.status = OptimalStatus::kOptimal;
    else if (st == "infeasible")
      r.status = OptimalStatus::kInfeasible;
    else if (st == "solver_failure")
      r.status = OptimalStatus::kSolverFailure;
    else
      throw InputError(at + ": column 'status' value '" + st + "' is not optimal, infeasible or solver_failure");
    r.fuel_kg = std::numeric_limits<double>::quiet_NaN();
    if (r.status == OptimalStatus::kOptimal) {
      r.fuel_kg = parse_csv_number(f[12], at, "fuel_opt_kg");
      if (!(r.fuel_kg > 0) || !std::isfinite(r.fuel_kg)) {
        throw InputError(at + ": column 'fuel_opt_kg' value '" + f[12] + "' is not a fuel mass (> 0 kg)");
      }
    }
    r.tf_s = parse_csv_number(f[13], at, "tf_s");
    rows.push_back(r);
  }
  if (rows.empty()) throw InputError(path + ": no rows after the header");
  return rows;
}

void attach_optimum(std::vector<EpisodeRecord>& records, const std::vector<OptimalRow>& rows,
                    const std::string& source) {
  std::map<int64_t, const OptimalRow*> by_id;
  for (const OptimalRow& r : rows) by_id[r.id] = &r;
  for (EpisodeRecord& e : records) {
    const auto it = by_id.find(e.scenario.id);
    if (it == by_id.end()) {
      throw InputError(
          source + ": no optimum for scenario id " + std::to_string(e.scenario.id) +
          " (made for other scenarios? run pinpoint optimal with the same --episodes/--seed or --scenarios)");
    }
    // Same id, same scenario: every field as optimal.csv writes it (shortest round trip).
    const std::string flown = scenario_csv_fields(e.scenario);
    const std::string solved = std::to_string(e.scenario.id) + "," + it->second->scenario_fields;
    if (flown != solved) {
      throw InputError(source + ": the optimum of scenario id " + std::to_string(e.scenario.id) + " was solved for (" +
                       solved + "), but the flown scenario is (" + flown + "): a file made for other scenarios");
    }
    e.optimal_status = optimal_status_name(it->second->status);
    e.fuel_opt_kg = it->second->fuel_kg;
  }
}

void attach_optimum(std::vector<EpisodeRecord>& records, const std::vector<OptimalTrajectory>& optima) {
  for (size_t i = 0; i < records.size() && i < optima.size(); ++i) {
    records[i].optimal_status = optimal_status_name(optima[i].status);
    records[i].fuel_opt_kg = optima[i].ok() ? optima[i].fuel_kg : std::numeric_limits<double>::quiet_NaN();
  }
}

}  // namespace pinpoint
