// Files a run leaves behind. Every file is written atomically (a temporary file in the
// same folder, then rename), so a reader never sees half a file; summary.json is
// written last and marks a complete run.
#pragma once
#include <string>
#include <vector>

#include "sim/config.hpp"
#include "sim/monte_carlo.hpp"

namespace pinpoint {

// Writes `content` to `path` through `path.tmp.<pid>` + rename; throws InputError naming
// the path when the folder cannot be written.
void write_file_atomic(const std::string& path, const std::string& content);
// Creates the output folder (and parents) and checks it is writable.
void prepare_output_dir(const std::string& dir);

extern const char* const kEpisodesHeader;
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
