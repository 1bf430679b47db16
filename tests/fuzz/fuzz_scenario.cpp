// tests/fuzz/fuzz_scenario.cpp - fuzz target of the scenario CSV reader (sim/scenario.hpp
// read_scenarios_csv, `pinpoint eval|optimal|sim --scenarios FILE.csv`). The reader takes
// a path, so each input is written to one temporary file per process first. Expected
// rejection: InputError naming file, line and column. Properties: every scenario read
// passes validate_scenario and survives a write/read round trip (scenario_csv_fields).
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "fuzz_check.hpp"
#include "sim/scenario.hpp"

namespace {

// In memory when the machine has /dev/shm (a disk-backed /tmp costs 10x the executions).
std::filesystem::path temp_folder() {
  std::error_code ec;
  return std::filesystem::is_directory("/dev/shm", ec) ? std::filesystem::path("/dev/shm")
                                                       : std::filesystem::temp_directory_path();
}

void remove_temp_files();

const std::string& temp_path(int which) {
  static const std::string base = (temp_folder() / ("pinpoint_fuzz_scenario_" + std::to_string(::getpid()))).string();
  static const std::string paths[2] = {base + ".csv", base + "_again.csv"};
  static const int registered = std::atexit(remove_temp_files);
  (void)registered;
  return paths[which];
}

void remove_temp_files() {
  std::remove(temp_path(0).c_str());
  std::remove(temp_path(1).c_str());
}

void write_file(const std::string& path, const std::string& bytes) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  FUZZ_CHECK(f != nullptr, "cannot write the temporary file");
  std::fwrite(bytes.data(), 1, bytes.size(), f);
  std::fclose(f);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  write_file(temp_path(0), std::string(reinterpret_cast<const char*>(data), size));
  std::vector<pinpoint::Scenario> s;
  try {
    s = pinpoint::read_scenarios_csv(temp_path(0));
  } catch (const pinpoint::InputError&) {
    return 0;  // the expected refusal
  }
  std::string again = std::string(pinpoint::kScenarioHeader) + "\n";
  for (const pinpoint::Scenario& x : s) {
    pinpoint::validate_scenario(x, "fuzz: a scenario read_scenarios_csv accepted");
    again += pinpoint::scenario_csv_fields(x) + "\n";
  }
  write_file(temp_path(1), again);
  const std::vector<pinpoint::Scenario> t = pinpoint::read_scenarios_csv(temp_path(1));
  FUZZ_CHECK(t.size() == s.size(), "scenario CSV round trip changed the count");
  for (std::size_t i = 0; i < s.size(); ++i) {
    FUZZ_CHECK(pinpoint::scenario_csv_fields(t[i]) == pinpoint::scenario_csv_fields(s[i]),
               "scenario CSV round trip changed a scenario");
  }
  return 0;
}
