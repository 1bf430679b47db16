// The fuel optimum of a batch of scenarios, and its file: `pinpoint optimal` writes
// optimal.csv, `pinpoint eval --optimal FILE` reads it back into the episodes' columns.
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "sim/environment.hpp"
#include "sim/optimal/fuel_optimal.hpp"

namespace pinpoint {

// The optimum of every scenario (descent_problem: it knows the failure), on `threads`
// worker threads (0: all cores); results by index, the same whatever the thread count.
// `progress(done, total)` is called serialised from the workers.
std::vector<OptimalTrajectory> solve_scenarios(const Config& config, const std::vector<Scenario>& scenarios,
                                               const OptimalOptions& options, int threads,
                                               const std::function<void(size_t, size_t)>& progress = {});

struct OptimalRow {
  int64_t id = 0;
  OptimalStatus status = OptimalStatus::kSolverFailure;
  double fuel_kg = 0.0;  // NaN unless optimal
  double tf_s = 0.0;
  std::string scenario_fields;  // x .. failure_factor as written (without the id)
};

extern const std::string kOptimalHeader;  // kScenarioHeader, then the optimum
// One row per scenario: its fields, status, fuel_opt_kg (empty unless optimal), tf_s,
// the terminal miss of the closest descent, the LP count and the message (commas and
// line breaks replaced by ';' and ' ', so it stays one cell).
std::string optimal_csv(const std::vector<Scenario>& scenarios, const std::vector<OptimalTrajectory>& optima);
// Reads optimal.csv; InputError naming the file, line, column and value otherwise.
std::vector<OptimalRow> read_optimal_csv(const std::string& path);
// Fills fuel_opt_kg and optimal_status of every record from the row of its scenario id;
// InputError naming `source` and the id when a record has no row.
void attach_optimum(std::vector<EpisodeRecord>& records, const std::vector<OptimalRow>& rows,
                    const std::string& source);
// The same from freshly solved optima (by index).
void attach_optimum(std::vector<EpisodeRecord>& records, const std::vector<OptimalTrajectory>& optima);

}  // namespace pinpoint
