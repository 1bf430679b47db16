// The records of a run: episodes.csv, summary.json (written last: it marks a complete
// run), trajectories and the terminal table. Written through common/output_files.hpp.
#pragma once
#include <string>
#include <vector>

#include "sim/config.hpp"
#include "sim/monte_carlo.hpp"

namespace pinpoint {

extern const std::string kEpisodesHeader;  // kScenarioHeader, then the outcome
std::string episodes_csv(const std::vector<EpisodeRecord>& records);
std::string summary_json(const Summary& s, const std::string& guidance, uint64_t seed);
extern const char* const kTrajectoryHeader;
std::string trajectory_csv(const std::vector<TrajectoryRow>& rows);
// Reads a trajectory CSV written by trajectory_csv() (`pinpoint sim`, eval --trajectories);
// InputError naming the file, line, column and value for anything else.
std::vector<TrajectoryRow> read_trajectory_csv(const std::string& path);
// The spec §8 table layout, for the terminal.
std::string summary_table(const Summary& s, const std::string& label);

}  // namespace pinpoint
