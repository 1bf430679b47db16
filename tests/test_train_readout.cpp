// ground/train/readout: the state read-out's fit, its parameters in the checkpoint and
// in the flight blob, and its fit on a trained image policy.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <memory>

#include "common/error.hpp"
#include "common/rng.hpp"
#include "ground/nn/flight_blob.hpp"
#include "ground/nn/init.hpp"
#include "ground/train/env_factory.hpp"
#include "ground/train/export_policy.hpp"
#include "ground/train/readout.hpp"
#include "ground/train/trainer.hpp"
#include "pinpoint/flight/policy.hpp"
#include "train_tiny.hpp"

using namespace pinpoint;
using namespace pinpoint::train;
namespace fl = pinpoint::flight;

namespace {

nn::Mlp<float> random_readout(std::uint64_t seed, double out_gain, double hidden_gain = 1.0) {
  nn::Mlp<float> m({fl::kGruHidden, fl::kEstimateHidden, fl::kEstimateOutputs}, "teacher");
  Rng rng(seed);
  nn::init_mlp(m, rng, hidden_gain, out_gain);
  return m;
}

// Samples whose targets a read-out of the flight's shape can represent exactly.
ReadoutData synthetic(nn::Mlp<float>& teacher, long n, std::uint64_t seed) {
  ReadoutData d;
  Rng rng(seed);
  nn::Mat<float> x(fl::kGruHidden, 1);
  for (long s = 0; s < n; ++s) {
    for (int i = 0; i < fl::kGruHidden; ++i) x(i, 0) = static_cast<float>(rng.uniform(-1.0, 1.0));
    const nn::Mat<float>& y = teacher.forward(x);
    d.h.insert(d.h.end(), x.data(), x.data() + fl::kGruHidden);
    d.y.insert(d.y.end(), y.data(), y.data() + fl::kEstimateOutputs);
    d.z.push_back(static_cast<float>(rng.uniform(0.0, 2000.0)));
  }
  return d;
}

}  // namespace

// The fit must recover a function of its own shape: the validation error falls to a
// small part (2 %; measured 0.3 %) of the error of predicting zero.
TEST(Readout, FitRecoversARepresentableFunction) {
  nn::Mlp<float> teacher = random_readout(11, 0.1, 2.0);  // tanh well into its bend
  const ReadoutData train = synthetic(teacher, 20000, 12);
  const ReadoutData val = synthetic(teacher, 1000, 13);
  ReadoutFitConfig c;
  c.epochs = 300;  // 23 000 Adam steps, about the tenth of a real fit's
  int calls = 0;
  nn::Mlp<float> fit = fit_readout(train, c, [&](int epoch, double loss) {
    ++calls;
    EXPECT_EQ(epoch, calls);
    EXPECT_TRUE(std::isfinite(loss));
  });
  EXPECT_EQ(calls, c.epochs);
  nn::Mlp<float> zero = random_readout(11, 0.0);  // output layer all zero: predicts 0
  const AuxBands bf = readout_bands(fit, val);
  const AuxBands b0 = readout_bands(zero, val);
  for (int band = 0; band < 4; ++band) {  // z in [0, 2000): the four lower bands
    std::printf("band %d: fitted %.2f m, zero %.2f m\n", band, bf.pos_rmse(band), b0.pos_rmse(band));
    EXPECT_LT(bf.pos_rmse(band), 0.02 * b0.pos_rmse(band)) << band;
    EXPECT_LT(bf.vel_rmse(band), 0.02 * b0.vel_rmse(band)) << band;
  }
}

TEST(Readout, ParametersRoundTripAndAWrongSizeIsNamed) {
  nn::Mlp<float> m = random_readout(21, 0.5);
  const std::vector<float> p = readout_params(m);
  EXPECT_EQ(readout_params(readout_mlp(p, "x")), p);
  std::vector<float> shorter(p.begin(), p.end() - 1);
  try {
    (void)readout_mlp(shorter, "ck.bin");
    FAIL() << "a short read-out was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("ck.bin: state read-out of"), std::string::npos) << e.what();
  }
}

// The flight blob's est1/est2 compute what the ground MLP computes, scaled to m and m/s.
TEST(Readout, TheFlightEstimateIsTheGroundReadout) {
  nn::Mlp<float> m = random_readout(31, 0.5);
  auto blob = std::make_unique<fl::WeightBlobF32>();
  blob->norm = fl::Normalisation{0.5f, 4.0f, 2000.0f, 0.001f, -25.0f, 0.05f, 0u, 0.0f, 0.0f};
  nn::put_readout(m, *blob);
  EXPECT_EQ(blob->estimate, 1u);
  EXPECT_EQ(fl::validate_blob(*blob), fl::InitStatus::kOk);
  fl::PolicyState<fl::ArithF32> st{};
  auto scratch = std::make_unique<fl::PolicyScratch<fl::ArithF32>>();
  Rng rng(32);
  nn::Mat<float> x(fl::kGruHidden, 1);
  for (int i = 0; i < fl::kGruHidden; ++i) {
    st.h[i] = static_cast<float>(rng.uniform(-1.0, 1.0));
    x(i, 0) = st.h[i];
  }
  const fl::StateEstimate e = fl::policy_estimate<fl::ArithF32>(*blob, st, *scratch);
  const nn::Mat<float>& y = m.forward(x);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(e.r_m[i], y(i, 0) * fl::kEstimatePosScaleM, 1e-5 * fl::kEstimatePosScaleM) << i;
    EXPECT_NEAR(e.v_mps[i], y(3 + i, 0) * fl::kEstimateVelScaleMps, 1e-5 * fl::kEstimateVelScaleMps) << i;
  }
}

// The checkpoint keeps the read-out (format 2); the committed format-1 checkpoints read
// with none; training never writes one.
TEST(Readout, CheckpointKeepsItAndVersionOneFilesReadWithout) {
  const std::string shipped = std::string(PINPOINT_SOURCE_DIR) + "/docs/results/runs/image_envelope/best.bin";
  Checkpoint ck = read_checkpoint(shipped);
  EXPECT_TRUE(ck.readout.empty());
  ck.readout = readout_params(random_readout(41, 0.5));
  const Checkpoint back = parse_checkpoint(serialise_checkpoint(ck), "mem");
  EXPECT_EQ(back.readout, ck.readout);
  ck.readout[5] = std::nanf("");
  EXPECT_THROW((void)parse_checkpoint(serialise_checkpoint(ck), "mem"), InputError);
}

// On a trained (tiny) image policy: the fit runs on the policy's own flights, scores on
// the validation episodes, and export carries it into the blob.
TEST(Readout, FitsATrainedImagePolicyAndExportCarriesIt) {
  const Config world = test::tiny_world(4.0);
  TrainConfig tc = test::tiny_train(Mode::kImage);
  tc.episodes_per_update = 2;
  const EnvironmentFactory factory = training_environment_factory(world, Mode::kImage);
  const auto dir = (std::filesystem::temp_directory_path() / "pinpoint_test_train_readout").string();
  std::filesystem::remove_all(dir);
  Trainer t(world, tc, 3, dir, factory);
  t.run(Budget{1, -1.0});
  const Checkpoint ck = read_checkpoint(t.checkpoint_path());
  ReadoutFitConfig fit;
  fit.epochs = 3;
  const ReadoutResult r = fit_checkpoint_readout(
      ck, "ck", [&](const Config&) { return factory; }, 3, 2, 1, fit, nullptr);
  EXPECT_GT(r.train_steps, 20);
  EXPECT_GT(r.validation_steps, 10);
  EXPECT_EQ(r.validation_episodes, 2);
  EXPECT_EQ(r.checkpoint.readout.size(), readout_params(readout_mlp(r.checkpoint.readout, "r")).size());
  EXPECT_NE(readout_profile_csv(r).find("z_lo_m,z_hi_m,steps,pos_rmse_m"), std::string::npos);
  const ExportResult e = export_checkpoint(
      r.checkpoint, "ck", [&](const Config&) { return factory; }, 1, "test");
  EXPECT_EQ(e.f32->estimate, 1u);
  EXPECT_EQ(e.q15->estimate, 1u);
  const ExportResult plain = export_checkpoint(
      ck, "ck", [&](const Config&) { return factory; }, 0, "test");
  EXPECT_EQ(plain.f32->estimate, 0u);
}

TEST(Readout, AStateModeCheckpointIsRefusedByName) {
  const Config world = test::tiny_world(3.0);
  const auto dir = (std::filesystem::temp_directory_path() / "pinpoint_test_train_readout_state").string();
  std::filesystem::remove_all(dir);
  Trainer t(world, test::tiny_train(Mode::kState), 5, dir, flat_environment_factory(world));
  t.run(Budget{1, -1.0});
  try {
    (void)fit_checkpoint_readout(
        t.checkpoint(), "state.bin", [](const Config& c) { return flat_environment_factory(c); }, 1, 1, 1, {}, nullptr);
    FAIL() << "a state-mode checkpoint was fitted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("state.bin: the state read-out is of the image policy"), std::string::npos)
        << e.what();
  }
}
