// Bad input (files, configuration, command-line values) is reported with an InputError
// whose message names the file, line or field, and the offending value. Host code only:
// the flight module uses status words instead.
#pragma once
#include <stdexcept>
#include <string>

namespace pinpoint {
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A sensor was asked to look at ground the terrain model does not cover. At the start
// of an episode it is a configuration error; during an episode the environment ends the
// episode with the violation "off_terrain" (the simulation cannot go on honestly).
class OutOfTerrainError : public InputError {
 public:
  using InputError::InputError;
};
}  // namespace pinpoint
