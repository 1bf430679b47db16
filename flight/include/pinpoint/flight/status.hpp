// pinpoint/flight/status.hpp - the one status of the flight module's init() and weight-blob
// check (validate_blob returns the blob's part of it), with its text for ground tools.
#pragma once

#include <cstdint>

namespace pinpoint::flight {

enum class InitStatus : std::uint32_t {
  kOk = 0,
  kBlobVersion = 1,
  kBlobArithmetic = 2,
  kBlobShape = 3,
  kBlobNormalisation = 4,
  kBlobExponent = 5,
  kBlobNonFinite = 6,
  kBlobHash = 7,
  kConfig = 8,
  kBlobEstimate = 9,
  kMap = 10,
};

constexpr const char* to_string(InitStatus s) {
  switch (s) {
    case InitStatus::kOk:
      return "accepted";
    case InitStatus::kBlobVersion:
      return "wrong weight format version";
    case InitStatus::kBlobArithmetic:
      return "wrong arithmetic field (not a float blob)";
    case InitStatus::kBlobShape:
      return "network shape differs from the flight module's";
    case InitStatus::kBlobNormalisation:
      return "input normalisation out of range or not finite";
    case InitStatus::kBlobExponent:
      return "tensor exponents out of range (zero in float blobs)";
    case InitStatus::kBlobNonFinite:
      return "non-finite weights";
    case InitStatus::kBlobHash:
      return "content hash mismatch (corrupted or edited)";
    case InitStatus::kConfig:
      return "invalid flight configuration";
    case InitStatus::kBlobEstimate:
      return "state read-out flag neither 0 nor 1";
    case InitStatus::kMap:
      return "terrain-relative navigation map refused (trn_map_valid names why), or given without "
             "the monitor";
  }
  return "unknown init status";
}

}  // namespace pinpoint::flight
