// ground/train/export_policy: the flight module (executive init/reset/step, float) built
// from the exported blob reproduces the trainer's deterministic actions on recorded
// observation sequences (camera frames when the camera library is there); the fixed
// error is measured; the header carries the provenance.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "ground/train/env_factory.hpp"
#include "bridge/flight_config.hpp"
#include "ground/train/export_policy.hpp"
#include "ground/train/trainer.hpp"
#include "common/error.hpp"
#include "train_tiny.hpp"
#include "weights_header.hpp"

using namespace pinpoint;
using namespace pinpoint::train;

namespace {
// One update of the tiny run in folder `name` under the temporary directory, and the export
// of its checkpoint (the recorded sequences flown through the training environment).
struct TrainedExport {
  std::string dir;
  Checkpoint ck;
  ExportResult r;
};
TrainedExport train_and_export(const Config& world, const TrainConfig& tc, const EnvironmentFactory& factory,
                               const char* name) {
  const auto dir = (std::filesystem::temp_directory_path() / name).string();
  std::filesystem::remove_all(dir);
  Trainer t(world, tc, 3, dir, factory);
  t.run(Budget{1, -1.0});
  Checkpoint ck = read_checkpoint(t.checkpoint_path());
  ExportResult r = export_checkpoint(
      ck, t.checkpoint_path(), [&](const Config&) { return factory; }, 2, "test export");
  return {dir, std::move(ck), std::move(r)};
}
// The export of `tc`'s tiny run, which the flight module flies as trained: float to 1e-5,
// fixed to 1e-3 of the unit action (the bounds of FlightReproducesTrainerActions).
ExportResult export_flown_as_trained(const Config& world, const TrainConfig& tc, const char* name) {
  const EnvironmentFactory factory = training_environment_factory(world, Mode::kImage);
  ExportResult r = train_and_export(world, tc, factory, name).r;
  EXPECT_GT(r.float_errors.steps, 20);
  EXPECT_LE(r.float_errors.max_error, 1e-5);
  EXPECT_LT(r.fixed_errors.max_error, 1e-3);
  return r;
}
// The tiny image run with the whole context (the previous command, the sun, the
// acceleration residual).
TrainConfig context_train() {
  TrainConfig tc = test::tiny_train(Mode::kImage);
  tc.episodes_per_update = 2;
  tc.context_inputs = true;
  tc.accel_residual_input = true;
  return tc;
}
}  // namespace

TEST(Export, FlightReproducesTrainerActions) {
  const Config world = test::tiny_world(4.0);
  // The whole context, so that the executive's own context (its previous output, the
  // sun, the acceleration residual it computes from the altimeter) is compared with the
  // trainer's (ContextMemory) through live weights.
  const TrainConfig tc = context_train();
  const EnvironmentFactory factory = training_environment_factory(world, Mode::kImage);
  const TrainedExport te = train_and_export(world, tc, factory, "pinpoint_test_train_export");
  const std::string& dir = te.dir;
  const Checkpoint& ck = te.ck;
  const ExportResult& r = te.r;
  ASSERT_GT(r.float_errors.steps, 20);
  std::printf("float max action error %.3g, float->fixed %.3g over %ld steps\n", r.float_errors.max_error,
              r.fixed_errors.max_error, r.float_errors.steps);
  EXPECT_LE(r.float_errors.max_error, 1e-5);
  // Measured 1.9e-5 of the unit action; the shipped policy's is 3.2e-4 (docs/icd.md, over
  // longer flights that reach larger activations). Any scaling mistake (a wrong Q shift,
  // a saturated accumulator) is above 1e-2.
  EXPECT_LT(r.fixed_errors.max_error, 1e-3);

  // Through the executive (input checks, thrust mapping) on the same recorded sequences.
  Agent agent(tc, ck.seed);
  restore(ck, agent, "ck");
  Collector col(world, factory, Mode::kImage, 1);
  const auto rec = col.record(agent, ck.seed, kExportFamily, 0, 2);
  const ExecutiveErrors e = executive_errors(*r.f32, rec, flight_config(world));
  EXPECT_EQ(e.init_status, 0);
  EXPECT_EQ(e.skipped, 0);
  std::printf("executive: %ld steps compared, %ld skipped, max |dT|/Tmax %.3g\n", e.steps, e.skipped, e.max_error);
  if (world.camera.enabled) {
    EXPECT_GT(e.steps, 20);
  }
  EXPECT_LE(e.max_error, 1e-5);

  // The header: provenance and hash of the exported blob.
  const std::string header = dir + "/exported_weights.hpp";
  ground::weights_export::write_weights_header(header, *r.f32, r.provenance);
  std::ifstream in(header);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  EXPECT_NE(text.find("test export"), std::string::npos);
  EXPECT_NE(text.find("seed 3, 1 updates"), std::string::npos);
  EXPECT_NE(text.find("source commit"), std::string::npos);
  EXPECT_NE(text.find("float->fixed"), std::string::npos);
  EXPECT_NE(text.find("kl_target"), std::string::npos);
}

// train.altitude_norm_range_m: the blob carries the fixed altitude normalisation, and the
// flight module reproduces the trainer with it (the trainer reads the same frozen values).
TEST(Export, FixedAltitudeNormalisationReachesTheBlobAndFliesAsTrained) {
  const Config world = test::tiny_world(4.0);
  TrainConfig tc = test::tiny_train(Mode::kImage);
  tc.episodes_per_update = 2;
  {
    const Agent running(tc, 1);
    EXPECT_NE(agent_blob(running)->norm.altitude_scale, 1.0f / 200.0f);
  }
  tc.altitude_norm_range_m = 200.0;
  tc.altitude_norm_offset_m = 1000.0;
  const Agent fixed(tc, 1);
  EXPECT_EQ(agent_blob(fixed)->norm.altitude_offset, 1000.0f);
  EXPECT_EQ(agent_blob(fixed)->norm.altitude_scale, 1.0f / 200.0f);
  const ExportResult r = export_flown_as_trained(world, tc, "pinpoint_test_train_export_alt");
  EXPECT_EQ(r.f32->norm.altitude_scale, 1.0f / 200.0f);
}

// train.terminal_altitude_range_m: the network reads a tenth vector input, the blob carries
// its centre and scale, the flight module reproduces the trainer with it, and its column is
// the network's, not the export's zero padding (the tiny world flies 3 200-3 500 m up, so
// the centre is put there).
TEST(Export, TerminalAltitudeInputReachesTheBlobAndFliesAsTrained) {
  const Config world = test::tiny_world(4.0);
  TrainConfig tc = context_train();
  {
    const Agent without(tc, 1);
    EXPECT_EQ(without.image_policy.vec.in(), pinpoint::flight::kTerminalInput);
    EXPECT_EQ(agent_blob(without)->norm.terminal_scale, 0.0f);
  }
  tc.terminal_altitude_range_m = 100.0;
  tc.terminal_altitude_offset_m = 3350.0;
  const Agent with(tc, 1);
  EXPECT_EQ(with.image_policy.vec.in(), pinpoint::flight::kVectorInputs);
  EXPECT_EQ(agent_blob(with)->norm.terminal_offset, 3350.0f);
  EXPECT_EQ(agent_blob(with)->norm.terminal_scale, 1.0f / 100.0f);
  const ExportResult r = export_flown_as_trained(world, tc, "pinpoint_test_train_export_terminal");
  EXPECT_EQ(r.f32->norm.terminal_scale, 1.0f / 100.0f);
  double column = 0.0;
  for (int o = 0; o < pinpoint::flight::kVectorFeatures; ++o) {
    column += std::abs(r.f32->vec.weight[o * pinpoint::flight::kVectorInputs + pinpoint::flight::kTerminalInput]);
  }
  EXPECT_GT(column, 0.1);
}

TEST(Export, RejectsStateModeCheckpoints) {
  const Config world = test::tiny_world(1.0);
  const auto dir = (std::filesystem::temp_directory_path() / "pinpoint_test_train_export_state").string();
  std::filesystem::remove_all(dir);
  Trainer t(world, test::tiny_train(Mode::kState), 3, dir, flat_environment_factory(world));
  EXPECT_THROW((void)export_checkpoint(
                   t.checkpoint(), "s", [](const Config& c) { return flat_environment_factory(c); }, 1, ""),
               InputError);
}
