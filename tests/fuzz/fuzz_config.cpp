// tests/fuzz/fuzz_config.cpp - fuzz target of the TOML configuration (sim/config.hpp
// parse_config, and the [train] table of the same file, ground/train parse_train_config):
// every command takes --config FILE, a file a person edits. Expected rejection:
// InputError naming the key. Properties: what parses round-trips
// (parse_config(to_toml(c)) gives c again, compared through to_toml; the same for
// [train]); nothing but InputError escapes.
#include <cstddef>
#include <cstdint>
#include <string>

#include "common/error.hpp"
#include "fuzz_check.hpp"
#include "ground/train/train_config.hpp"
#include "sim/config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const pinpoint::Config c = pinpoint::parse_config(text, "fuzz.toml");
    const std::string once = pinpoint::to_toml(c);
    const std::string twice = pinpoint::to_toml(pinpoint::parse_config(once, "fuzz.toml (round trip)"));
    FUZZ_CHECK(once == twice, "configuration does not round-trip through to_toml");
  } catch (const pinpoint::InputError&) {
    // the expected refusal
  }
  try {
    const pinpoint::train::TrainConfig t = pinpoint::train::parse_train_config(text, "fuzz.toml");
    const std::string once = pinpoint::train::train_config_toml(t);
    const std::string twice =
        pinpoint::train::train_config_toml(pinpoint::train::parse_train_config(once, "fuzz.toml (round trip)"));
    FUZZ_CHECK(once == twice, "[train] does not round-trip through train_config_toml");
  } catch (const pinpoint::InputError&) {
    // the expected refusal
  }
  return 0;
}
