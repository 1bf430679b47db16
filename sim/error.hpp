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
}  // namespace pinpoint
