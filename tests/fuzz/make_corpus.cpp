// tests/fuzz/make_corpus.cpp - writes the seed corpora of the fuzz targets
// (tests/fuzz/corpus/<name>/) from the project's own encoders, so that every seed is a
// valid input of the current formats: link frames from encode_frame, weight-blob patches
// (fuzz_weight_blob.cpp's format) at the blob's real field offsets, small checkpoints
// from serialise_checkpoint, configurations from to_toml, a scenario CSV from
// sample_scenarios. Run by hand after a format change:
//   build/release/tests/fuzz/fuzz_make_corpus tests/fuzz/corpus
// (the whole-size real checkpoint, 0.5 MB, is not committed; `--real-checkpoint DIR`
// writes it for a run that wants it).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "ground/train/checkpoint.hpp"
#include "ground/train/train_config.hpp"
#include "pinpoint/flight/link.hpp"
#include "pinpoint/flight/weights.hpp"
#include "sim/config.hpp"
#include "sim/scenario.hpp"
#include "tests/train_tiny.hpp"

namespace fs = std::filesystem;
namespace lk = pinpoint::flight::link;
namespace fl = pinpoint::flight;
namespace tr = pinpoint::train;
using Bytes = std::string;

namespace {

void put(const fs::path& dir, const std::string& name, const Bytes& bytes) {
  fs::create_directories(dir);
  std::ofstream(dir / name, std::ios::binary) << bytes;
  std::printf("%s (%zu bytes)\n", (dir / name).string().c_str(), bytes.size());
}

Bytes frame(lk::MsgType type, std::uint32_t seq, const std::uint8_t* payload, std::size_t n) {
  static std::uint8_t out[lk::kMaxFrameBytes];
  const lk::Header h{type, 0, static_cast<std::uint16_t>(n), seq, 1000000 + 200000 * std::int64_t{seq}};
  const std::size_t total = lk::encode_frame(h, payload, out, sizeof out);
  return Bytes(reinterpret_cast<const char*>(out), total);
}

void link_corpus(const fs::path& dir) {
  static lk::SensorMsg s{};
  s.frame_t_us = 999000;
  s.frame_present = true;
  s.altimeter_valid = true;
  s.image_size = fl::kImageSize;
  s.altitude_m = 1500.0f;
  s.vertical_velocity_mps = -20.0f;
  for (int i = 0; i < fl::kImagePixels; ++i) s.pixels[i] = static_cast<float>(i % 17) / 16.0f;
  std::uint8_t sp[lk::kSensorPayloadBytes];
  lk::encode_sensor(s, sp);
  lk::CommandMsg c{{1.0f, -2.0f, 2430.0f}, 1u << 16, 0, 7, 8, 8, 0, 0, 0, 0, 0};
  std::uint8_t cp[lk::kCommandPayloadBytes];
  lk::encode_command(c, cp);
  put(dir, "reset", frame(lk::MsgType::kReset, 0, nullptr, 0));
  put(dir, "sensor", frame(lk::MsgType::kSensor, 1, sp, sizeof sp));
  put(dir, "command", frame(lk::MsgType::kCommand, 2, cp, sizeof cp));
  put(dir, "stream",
      frame(lk::MsgType::kReset, 3, nullptr, 0) + "\x1d\xfc garbage" + frame(lk::MsgType::kCommand, 4, cp, sizeof cp) +
          frame(lk::MsgType::kShutdown, 5, nullptr, 0));
}

// One patch record of fuzz_weight_blob.cpp: 3-byte offset, length, bytes.
Bytes patch(std::size_t offset, const Bytes& bytes) {
  Bytes r;
  for (int i = 0; i < 3; ++i) r.push_back(static_cast<char>((offset >> (8 * i)) & 0xFFu));
  r.push_back(static_cast<char>(bytes.size()));
  return r + bytes;
}

Bytes le32(std::uint32_t v) {
  Bytes b;
  for (int i = 0; i < 4; ++i) b.push_back(static_cast<char>((v >> (8 * i)) & 0xFFu));
  return b;
}

void weight_blob_corpus(const fs::path& dir) {
  float two = 2.0f;
  std::uint32_t two_bits = 0;
  std::memcpy(&two_bits, &two, 4);
  put(dir, "f32_as_is", Bytes("\x00", 1));
  put(dir, "q15_as_is", "\x01");
  put(dir, "f32_fly", "\x04");
  put(dir, "q15_fly", "\x05");
  put(dir, "f32_version", Bytes("\x02", 1) + patch(offsetof(fl::WeightBlobF32, format_version), le32(2)));
  put(dir, "f32_norm_fly", "\x06" + patch(offsetof(fl::WeightBlobF32, norm.image_scale), le32(two_bits)));
  put(dir, "f32_gru_fly",
      "\x06" + patch(offsetof(fl::WeightBlobF32, gru_hh.weight), le32(0x7f000000u) + le32(0xff000000u)));
  put(dir, "q15_exponent_fly", "\x07" + patch(offsetof(fl::WeightBlobQ15, conv1.q), le32(14) + le32(20)));
  put(dir, "q15_weights_fly",
      "\x07" + patch(offsetof(fl::WeightBlobQ15, fc3.weight), Bytes(60, '\x7f')) +
          patch(offsetof(fl::WeightBlobQ15, fc3.bias), Bytes(12, '\x80')));
}

tr::Checkpoint small_checkpoint(const std::string& train_toml) {
  tr::Checkpoint ck;
  ck.mode = "state";
  ck.config_toml = "[episode]\nmax_time_s = 3.0\n";
  ck.train_toml = train_toml;
  ck.seed = 1;
  ck.updates = 2;
  ck.episodes = 6;
  ck.env_steps = 90;
  ck.wall_s = 1.5;
  ck.warmed_up = true;
  ck.params = {0.5f, -0.25f, 1.0f};
  ck.adam_m = {0.0, 0.1, -0.1};
  ck.adam_v = {0.01, 0.02, 0.03};
  ck.adam_steps = 2;
  ck.clip = 0.2;
  ck.state_stats = {3.0, 0.0, 1.0, 2.0};
  ck.critic_stats = {3.0, 0.0, 1.0};
  return ck;
}

void checkpoint_corpus(const fs::path& dir) {
  const std::string full = tr::train_config_toml(tr::test::tiny_train(tr::Mode::kState));
  put(dir, "state_tiny",
      tr::serialise_checkpoint(small_checkpoint("[train]\nmode = \"state\"\nstate_encoder_width = 16\n")));
  put(dir, "state_full_train_table", tr::serialise_checkpoint(small_checkpoint(full)));
  tr::Checkpoint image = small_checkpoint("[train]\nmode = \"image\"\n");
  image.mode = "image";
  image.image_stats = {1.0, 0.5, 0.1};
  image.vec_stats = {1.0, 0.0, 0.0, 1.0, 1.0};
  put(dir, "image_tiny", tr::serialise_checkpoint(image));
}

// The real size: an agent of the tiny state configuration, captured (0.5 MB).
void real_checkpoint(const fs::path& dir) {
  const tr::TrainConfig t = tr::test::tiny_train(tr::Mode::kState);
  tr::Agent agent(t, 1);
  tr::Checkpoint ck = small_checkpoint(tr::train_config_toml(t));
  ck.state_stats.clear();
  ck.critic_stats.clear();
  tr::capture(agent, ck);
  put(dir, "state_real", tr::serialise_checkpoint(ck));
}

void config_corpus(const fs::path& dir) {
  put(dir, "tiny", "[episode]\nmax_time_s = 3.0\n\n[train]\nepisodes_per_update = 2\nwindow = 6\n");
  put(dir, "defaults", pinpoint::to_toml(pinpoint::Config{}));
  put(dir, "mixed",
      "# a comment\n[camera]\nsun_elevation_deg = 30.0\n\n[envelope]\n\n[train]\nmode = \"state\"\n"
      "lr = 0.001\n");
}

void scenario_corpus(const fs::path& dir) {
  std::string csv = std::string(pinpoint::kScenarioHeader) + "\n";
  for (const pinpoint::Scenario& s : pinpoint::sample_scenarios(pinpoint::Config{}, 1, 3)) {
    csv += pinpoint::scenario_csv_fields(s) + "\n";
  }
  put(dir, "three", csv);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 3 && std::string(argv[1]) == "--real-checkpoint") {
    real_checkpoint(argv[2]);
    return 0;
  }
  if (argc != 2) {
    std::fprintf(stderr, "usage: fuzz_make_corpus CORPUS_DIR | --real-checkpoint DIR\n");
    return 2;
  }
  const fs::path root = argv[1];
  link_corpus(root / "link");
  weight_blob_corpus(root / "weight_blob");
  checkpoint_corpus(root / "checkpoint");
  config_corpus(root / "config");
  scenario_corpus(root / "scenario");
  return 0;
}
