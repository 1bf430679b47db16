// tests/fuzz/fuzz_checkpoint.cpp - fuzz target of the training checkpoint loader
// (ground/train/checkpoint.hpp parse_checkpoint, restore_agent): `pinpoint train
// --resume`, `export` and `diagnose` read checkpoint files that may be cut off, corrupt
// or hand-edited. Each input is parsed as it is (the checksum trailer path) and once more
// with a fresh checksum trailer over its body, so that the parser behind the checksum is
// reached; what parses is handed to restore_agent (the [train] TOML inside builds an
// agent, whose sizes must then match). Expected rejections: InputError. Anything else
// escaping (std::bad_alloc, std::length_error, toml::parse_error, ...) is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "common/error.hpp"
#include "ground/train/checkpoint.hpp"

namespace tr = pinpoint::train;

namespace {

constexpr std::size_t kTrailerBytes = 16;  // "PPCKSUM1" + FNV-1a 64 (checkpoint.cpp)
const char kSumTag[] = "PPCKSUM1";

std::uint64_t fnv1a64(const std::string& s) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const char c : s) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  return h;
}

std::string with_fresh_trailer(const std::string& file) {
  const bool summed = file.size() >= kTrailerBytes && file.compare(file.size() - kTrailerBytes, 8, kSumTag, 8) == 0;
  std::string body = summed ? file.substr(0, file.size() - kTrailerBytes) : file;
  const std::uint64_t h = fnv1a64(body);
  body.append(kSumTag, 8);
  for (int i = 0; i < 8; ++i) body.push_back(static_cast<char>((h >> (8 * i)) & 0xFFu));
  return body;
}

void load(const std::string& bytes) {
  try {
    const tr::Checkpoint ck = tr::parse_checkpoint(bytes, "fuzz.bin");
    (void)tr::restore_agent(ck, "fuzz.bin");
  } catch (const pinpoint::InputError&) {
    // the expected refusal
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string file(reinterpret_cast<const char*>(data), size);
  load(file);
  load(with_fresh_trailer(file));
  return 0;
}
