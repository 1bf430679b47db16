// ground/export/weights_header.hpp - weight sets for the flight module: the seeded random
// set (until the trainer exists), quantisation with the flight module's own fixed-point
// functions, and the generated C++ header under flight/generated/.
//
// The generated header defines, in namespace pinpoint::flight::generated::<name>:
//   kFormatVersion, kShape (static_asserted against the flight module's),
//   kWeightsF32 (float blob), kWeightsQ15 (the same set quantised), both with their
//   content hashes; floats are written as hexadecimal literals (exact).
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include "pinpoint/flight/weights.hpp"

namespace pinpoint::ground::weights_export {

// A float weight set drawn from the seed with the project generator (common/rng.hpp):
// every weight and bias uniform in
// [-1/sqrt(fan_in), 1/sqrt(fan_in)] (PyTorch's default; fan_in of the GRU = hidden),
// drawn layer by layer in blob order, weights before biases; default normalisation
// (image (p - 0.5) * 4, altitude (h - 2000 m) / 1000 m, vz (v + 25 m/s) / 20 m/s).
// Finalised: version, shape and content hash set. Heap-allocated (the blob is ~200 kB).
std::unique_ptr<flight::WeightBlobF32> random_weights(std::uint64_t seed);

// A float as an exact C++ hexadecimal literal ("0x1.8p+1f"): the generated headers' form.
std::string hex_float(float v);

// The namespace name a header file gets: its stem, non-identifier characters -> '_'.
std::string header_name_for(const std::filesystem::path& out);

// The header text for a finalised float set and its quantised twin.
std::string weights_header_text(const flight::WeightBlobF32& f32, const flight::WeightBlobQ15& q15,
                                const std::string& name, const std::string& provenance);

// Finalises a copy of f32 (hash), quantises it (flight::quantise_blob) and writes the
// header to `out` atomically (a .tmp sibling, then rename). Throws std::runtime_error on
// I/O failure. provenance: free text written into the header (command, commit).
void write_weights_header(const std::filesystem::path& out, const flight::WeightBlobF32& f32,
                          const std::string& provenance);

}  // namespace pinpoint::ground::weights_export
