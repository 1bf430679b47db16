// ground/train/readout.hpp - the state read-out of a trained image policy: what the
// network thinks its position and velocity are, as telemetry for the flight module's
// monitor (docs/icd.md, "State estimate"). It never commands.
//
// A small MLP (flight::Est1, Est2: GRU state 73 -> 32 tanh -> 6 linear, outputs r / 1000 m
// and v / 50 m/s in the target frame) fitted with the policy frozen: the policy flies
// deterministic episodes of its own training world (stream family kReadoutFamily, apart
// from the validation and test episodes), every step's new GRU state and true r, v are
// kept, and the MLP is fitted to them by Adam on a weighted squared error whose sample
// weight 1 / (1 + z / z_weight_m)^2 asks for errors proportional to the height (metres
// matter near the ground, tens of metres at 2 km). Why post hoc: the policy's flights are
// unchanged, bit for bit, and the read-out is the best the frozen GRU state allows; the
// linear auxiliary head trained with the policy is 28-48 m RMS at every height because
// its loss weight is small beside the imitation term.
//
// Randomness: the MLP's initialisation and the minibatch order come from the fit seed.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "ground/nn/mlp.hpp"
#include "ground/train/checkpoint.hpp"
#include "ground/train/collector.hpp"

namespace pinpoint::train {

inline constexpr std::uint64_t kReadoutFamily = 0x72656164ULL;  // "read"

// Samples of (GRU state, true r and v scaled, height z above the target).
struct ReadoutData {
  std::vector<float> h;  // kGruHidden per sample
  std::vector<float> y;  // kEstimateOutputs per sample: r / kEstimatePosScaleM, v / kEstimateVelScaleMps
  std::vector<float> z;  // m
  long size() const { return static_cast<long>(z.size()); }
};

// From a collection made with CollectOptions::keep_hidden (the targets are its aux targets).
ReadoutData readout_data(const Collection& c);

struct ReadoutFitConfig {
  int epochs = 60;
  int batch = 256;
  double lr = 3e-3;  // decayed linearly to lr / 10 over the epochs
  double z_weight_m = 300.0;
  std::uint64_t seed = 1;
};

// The fitted MLP ({kGruHidden, kEstimateHidden, kEstimateOutputs}). progress(epoch, loss)
// after every epoch (may be empty).
nn::Mlp<float> fit_readout(const ReadoutData& d, const ReadoutFitConfig& c,
                           const std::function<void(int, double)>& progress);

// The read-out's r, v errors against the truth per height bin (collector.hpp AuxBands).
AuxBands readout_bands(nn::Mlp<float>& mlp, const ReadoutData& d);

// The MLP's parameters flat (layer order, weight column-major as Eigen holds it, then
// bias) and back; the checkpoint stores them (Checkpoint::readout).
std::vector<float> readout_params(const nn::Mlp<float>& mlp);
// InputError naming `source` when the size is not the read-out's.
nn::Mlp<float> readout_mlp(const std::vector<float>& params, const std::string& source);

struct ReadoutResult {
  Checkpoint checkpoint;  // the input with Checkpoint::readout set
  AuxBands readout;       // on the validation episodes
  AuxBands aux;           // the training's linear head on the same steps (empty without one)
  long train_steps = 0, validation_steps = 0;
  int validation_episodes = 0;
};

// Fits the read-out of an image-mode checkpoint on `episodes` flights of family
// kReadoutFamily and scores it on `validation` deterministic flights of the run's
// validation episodes (kEvalFamily). InputError for a state-mode checkpoint.
ReadoutResult fit_checkpoint_readout(const Checkpoint& ck, const std::string& source,
                                     const std::function<EnvironmentFactory(const Config&)>& make_factory, int episodes,
                                     int validation, int threads, const ReadoutFitConfig& fit,
                                     const std::function<void(int, double)>& progress);

// CSV: z_lo_m,z_hi_m,steps,pos_rmse_m,vel_rmse_mps,aux_pos_rmse_m,aux_vel_rmse_mps
// (one row per non-empty 100 m bin; the aux columns nan without a training head).
std::string readout_profile_csv(const ReadoutResult& r);

}  // namespace pinpoint::train
