// ground/export/map_header.hpp - the terrain-relative navigation map (flight/trn.hpp) as
// the flight module takes it: a generated C++ header (namespace
// pinpoint::flight::generated::<name>, `inline constexpr TrnMapBlob kMap`, floats as exact
// hexadecimal literals) for a flight image, or the blob's raw bytes (the flight
// computer's --map FILE). nav/flight_map.hpp builds the blob from a world.
#pragma once

#include <filesystem>
#include <string>

#include "pinpoint/flight/trn.hpp"

namespace pinpoint::ground::map_export {

std::string trn_map_header_text(const flight::TrnMapBlob& m, const std::string& name, const std::string& provenance);

// The blob as it lies in memory on the little-endian hosts and targets.
std::string trn_map_bytes(const flight::TrnMapBlob& m);

// Writes `out` atomically: a header when it ends in .hpp (its stem names the namespace),
// the raw bytes otherwise. InputError naming the path on failure.
void write_trn_map(const std::filesystem::path& out, const flight::TrnMapBlob& m, const std::string& provenance);

}  // namespace pinpoint::ground::map_export
