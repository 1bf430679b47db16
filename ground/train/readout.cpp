#include "ground/train/readout.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "common/error.hpp"
#include "common/rng.hpp"
#include "ground/nn/init.hpp"
#include "ground/ppo/adam.hpp"
#include "ground/train/trainer.hpp"
#include "pinpoint/flight/shapes.hpp"

namespace pinpoint::train {

namespace fl = pinpoint::flight;

namespace {

static_assert(fl::kEstimateOutputs == ppo::kAuxStateTargets, "the read-out regresses the aux head's r, v");
static_assert(fl::kEstimatePosScaleM == ppo::kAuxPosScaleM && fl::kEstimateVelScaleMps == ppo::kAuxVelScaleMps,
              "the read-out's targets are the aux targets' first six, as scaled");

// Samples [lo, hi) of `order` as columns: x (kGruHidden x n), y, per-sample weights.
void gather(const ReadoutData& d, const std::vector<long>& order, long lo, long hi, double z0, nn::Mat<float>& x,
            nn::Mat<float>& y, std::vector<float>& w) {
  const long n = hi - lo;
  x.resize(fl::kGruHidden, n);
  y.resize(fl::kEstimateOutputs, n);
  w.resize(static_cast<std::size_t>(n));
  for (long j = 0; j < n; ++j) {
    const long s = order[static_cast<std::size_t>(lo + j)];
    std::copy_n(d.h.data() + s * fl::kGruHidden, fl::kGruHidden, x.data() + j * fl::kGruHidden);
    std::copy_n(d.y.data() + s * fl::kEstimateOutputs, fl::kEstimateOutputs, y.data() + j * fl::kEstimateOutputs);
    const double q = 1.0 + std::max(0.0, static_cast<double>(d.z[static_cast<std::size_t>(s)])) / z0;
    w[static_cast<std::size_t>(j)] = static_cast<float>(1.0 / (q * q));
  }
}

// One minibatch: forward, the weighted squared error's gradient, backward. Returns the loss.
double fit_batch(nn::Mlp<float>& mlp, const nn::Mat<float>& x, const nn::Mat<float>& y, const std::vector<float>& w,
                 nn::Mat<float>& dy) {
  const nn::Mat<float>& out = mlp.forward(x);
  const double wsum = std::accumulate(w.begin(), w.end(), 0.0);
  dy.resize(out.rows(), out.cols());
  double loss = 0.0;
  for (Eigen::Index j = 0; j < out.cols(); ++j) {
    const double wj = w[static_cast<std::size_t>(j)] / wsum;
    for (Eigen::Index i = 0; i < out.rows(); ++i) {
      const double e = static_cast<double>(out(i, j)) - y(i, j);
      loss += wj * e * e;
      dy(i, j) = static_cast<float>(2.0 * wj * e);
    }
  }
  for (auto& l : mlp.layers) {
    l.dW.setZero();
    l.db.setZero();
  }
  mlp.backward(x, dy, nullptr);
  return loss;
}

}  // namespace

ReadoutData readout_data(const Collection& c) {
  const long n = c.steps();
  if (static_cast<long>(c.hidden.size()) != n * fl::kGruHidden) {
    throw std::logic_error("readout_data: the collection was made without keep_hidden");
  }
  ReadoutData d;
  d.h = c.hidden;
  d.y.resize(static_cast<std::size_t>(n * fl::kEstimateOutputs));
  d.z.resize(static_cast<std::size_t>(n));
  for (long t = 0; t < n; ++t) {
    const float* a = c.storage.aux_target(t);
    std::copy_n(a, fl::kEstimateOutputs, d.y.data() + t * fl::kEstimateOutputs);
    d.z[static_cast<std::size_t>(t)] = static_cast<float>(a[2] * ppo::kAuxPosScaleM);
  }
  return d;
}

nn::Mlp<float> fit_readout(const ReadoutData& d, const ReadoutFitConfig& c,
                           const std::function<void(int, double)>& progress) {
  if (d.size() == 0) throw InputError("readout: no samples to fit");
  nn::Mlp<float> mlp({fl::kGruHidden, fl::kEstimateHidden, fl::kEstimateOutputs}, "readout");
  Rng rng(derive_seed(c.seed, kInitStream));
  nn::init_mlp(mlp, rng, 1.0, 0.1);
  nn::ParamList<float> ps;
  mlp.collect(ps);
  ppo::Adam adam(ps, ppo::AdamConfig{});
  std::vector<long> order(static_cast<std::size_t>(d.size()));
  std::iota(order.begin(), order.end(), 0L);
  nn::Mat<float> x, y, dy;
  std::vector<float> w;
  const long batches = (d.size() + c.batch - 1) / c.batch;
  for (int epoch = 0; epoch < c.epochs; ++epoch) {
    for (long i = d.size() - 1; i > 0; --i) {
      std::swap(order[static_cast<std::size_t>(i)], order[rng.uniform_index(static_cast<std::uint64_t>(i + 1))]);
    }
    const double lr = c.lr * (1.0 - 0.9 * epoch / std::max(1, c.epochs - 1));
    double loss = 0.0;
    for (long b = 0; b < batches; ++b) {
      gather(d, order, b * c.batch, std::min(d.size(), (b + 1) * c.batch), c.z_weight_m, x, y, w);
      loss += fit_batch(mlp, x, y, w, dy);
      adam.step(lr);
    }
    if (progress) progress(epoch + 1, loss / static_cast<double>(batches));
  }
  return mlp;
}

AuxBands readout_bands(nn::Mlp<float>& mlp, const ReadoutData& d) {
  AuxBands b;
  nn::Mat<float> x(fl::kGruHidden, 1);
  for (long s = 0; s < d.size(); ++s) {
    std::copy_n(d.h.data() + s * fl::kGruHidden, fl::kGruHidden, x.data());
    const nn::Mat<float>& out = mlp.forward(x);
    double pe = 0.0, ve = 0.0;
    for (int i = 0; i < 3; ++i) {
      const double dp = (out(i, 0) - d.y[static_cast<std::size_t>(s * fl::kEstimateOutputs + i)]) * ppo::kAuxPosScaleM;
      const double dv =
          (out(3 + i, 0) - d.y[static_cast<std::size_t>(s * fl::kEstimateOutputs + 3 + i)]) * ppo::kAuxVelScaleMps;
      pe += dp * dp;
      ve += dv * dv;
    }
    b.add_step(d.z[static_cast<std::size_t>(s)], pe, ve);
  }
  return b;
}

std::vector<float> readout_params(const nn::Mlp<float>& mlp) {
  std::vector<float> p;
  for (const auto& l : mlp.layers) {
    p.insert(p.end(), l.W.data(), l.W.data() + l.W.size());
    p.insert(p.end(), l.b.data(), l.b.data() + l.b.size());
  }
  return p;
}

nn::Mlp<float> readout_mlp(const std::vector<float>& params, const std::string& source) {
  nn::Mlp<float> mlp({fl::kGruHidden, fl::kEstimateHidden, fl::kEstimateOutputs}, "readout");
  const std::size_t want =
      static_cast<std::size_t>(fl::Est1::kWeights + fl::Est1::kBiases + fl::Est2::kWeights + fl::Est2::kBiases);
  if (params.size() != want) {
    throw InputError(source + ": state read-out of " + std::to_string(params.size()) + " parameters, expected " +
                     std::to_string(want) + " (" + std::to_string(fl::kGruHidden) + " -> " +
                     std::to_string(fl::kEstimateHidden) + " -> " + std::to_string(fl::kEstimateOutputs) + ")");
  }
  std::size_t k = 0;
  for (auto& l : mlp.layers) {
    std::copy_n(params.data() + k, l.W.size(), l.W.data());
    k += static_cast<std::size_t>(l.W.size());
    std::copy_n(params.data() + k, l.b.size(), l.b.data());
    k += static_cast<std::size_t>(l.b.size());
  }
  return mlp;
}

ReadoutResult fit_checkpoint_readout(const Checkpoint& ck, const std::string& source,
                                     const std::function<EnvironmentFactory(const Config&)>& make_factory, int episodes,
                                     int validation, int threads, const ReadoutFitConfig& fit,
                                     const std::function<void(int, double)>& progress) {
  const Config config = parse_config(ck.config_toml, source + " (config)");
  const std::unique_ptr<Agent> agent = restore_agent(ck, source);
  if (agent->mode() != Mode::kImage) {
    throw InputError(source + ": the state read-out is of the image policy; this checkpoint is state-mode");
  }
  Collector col(config, make_factory(config), Mode::kImage, threads);
  CollectOptions o;
  o.deterministic = true;
  o.keep_hidden = true;
  const ReadoutData train = readout_data(col.collect(*agent, ck.seed, kReadoutFamily, 0, episodes, o));
  const Collection vc = col.collect(*agent, ck.seed, kEvalFamily, 0, validation, o);
  const ReadoutData val = readout_data(vc);
  ReadoutResult r;
  nn::Mlp<float> mlp = fit_readout(train, fit, progress);
  r.readout = readout_bands(mlp, val);
  r.aux = vc.aux;
  r.checkpoint = ck;
  r.checkpoint.readout = readout_params(mlp);
  r.train_steps = train.size();
  r.validation_steps = val.size();
  r.validation_episodes = static_cast<int>(vc.episodes.size());
  return r;
}

std::string readout_profile_csv(const ReadoutResult& r) { return aux_bins_csv(r.readout, &r.aux); }

}  // namespace pinpoint::train
