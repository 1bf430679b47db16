#include "ground/onnx/onnx_checkpoint.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <type_traits>
#include <memory>
#include <stdexcept>

#include "common/error.hpp"
#include "ground/onnx/onnx_model.hpp"
#include "ground/onnx/policy_graph.hpp"
#include "ground/train/train_config.hpp"
#include "sim/config.hpp"

namespace pinpoint::onnx {

namespace {

std::string hex_double(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%a", v);
  return buf;
}

const std::string* meta(const Model& m, const char* key) { return m.metadata_value(std::string("pinpoint.") + key); }

template <class T>
T meta_number(const Model& m, const char* key, T dflt, const std::string& source) {
  const std::string* s = meta(m, key);
  if (s == nullptr) return dflt;
  char* end = nullptr;
  const double d = std::strtod(s->c_str(), &end);
  const bool integral = std::is_integral_v<T>;
  const bool digits = !s->empty() && s->find_first_not_of("0123456789") == std::string::npos && s->size() <= 19;
  if (s->empty() || *end != '\0' || !std::isfinite(d) || (integral && !digits)) {
    throw InputError(source + ": ONNX metadata_props 'pinpoint." + key + "' = '" + printable(*s) + "' is not a " +
                     (integral ? "non-negative integer" : "finite number"));
  }
  if constexpr (std::is_integral_v<T>) {
    return static_cast<T>(std::strtoull(s->c_str(), nullptr, 10));
  } else {
    return static_cast<T>(d);
  }
}

// The M2 of a count-1 statistic whose frozen scale (float)(1 / sqrt(M2 + 1e-8)) is `scale`.
double m2_for_scale(float scale, const char* name, const std::string& source) {
  const std::string at = source + ": ONNX initializer '" + name + "' = " + std::to_string(scale);
  if (!(scale > 0.0f) || !(static_cast<double>(scale) < 1e4)) {
    throw InputError(at + ": the trainer's scale 1 / sqrt(var + 1e-8) lies in (0, 1e4)");
  }
  double m2 = 1.0 / (static_cast<double>(scale) * scale) - 1e-8;
  for (int k = 0; k < 64 && m2 >= 0.0; ++k) {
    const auto s = static_cast<float>(1.0 / std::sqrt(m2 + 1e-8));
    if (s == scale) return m2;
    m2 = std::nextafter(m2, s > scale ? 2.0 * m2 + 1.0 : 0.0);
  }
  throw InputError(at + ": no input statistic of the trainer freezes to this scale");
}

void set_statistics(train::Agent& agent, const flight::Normalisation& n, const std::string& source) {
  agent.image_stats.restore(1.0, {n.image_offset}, {m2_for_scale(n.image_scale, "norm.image_scale", source)});
  agent.vec_stats.restore(1.0, {n.altitude_offset, n.vz_offset},
                          {m2_for_scale(n.altitude_scale, "norm.vector_scale[0]", source),
                           m2_for_scale(n.vz_scale, "norm.vector_scale[1]", source)});
  const flight::Normalisation f = agent.frozen().image;
  if (std::memcmp(&f, &n, sizeof f) != 0) {
    throw InputError(source + ": ONNX normalisation initializers do not survive the trainer's statistics");
  }
}

std::string resolve_frame_norm(const PolicyWeights& w, const ImportOptions& o, const std::string& source) {
  if (o.frame_norm && *o.frame_norm != "none" && *o.frame_norm != "standardise") {
    throw InputError("import: --frame-norm '" + *o.frame_norm + "': expected none or standardise");
  }
  if (o.frame_norm && w.frame_norm && *o.frame_norm != *w.frame_norm) {
    throw InputError(source + ": ONNX metadata_props '" + kFrameNormKey + "' = '" + *w.frame_norm +
                     "' (the frame input's normalisation), but --frame-norm " + *o.frame_norm);
  }
  if (o.frame_norm) return *o.frame_norm;
  if (w.frame_norm) return *w.frame_norm;
  throw InputError(source + ": ONNX graph without metadata_props '" + kFrameNormKey +
                   "': give --frame-norm none|standardise (whether its frame input is the standardised frame)");
}

// The [train] table of the imported run: the metadata's, or the defaults of an image run.
train::TrainConfig import_train_config(const Model& m, const PolicyWeights& w, const std::string& frame_norm,
                                       const std::string& source) {
  train::TrainConfig tc;
  if (const std::string* t = meta(m, "train_toml"))
    tc = train::parse_train_config(*t, source + " (metadata pinpoint.train_toml)");
  tc.context_inputs = meta(m, "train_toml") ? tc.context_inputs : w.net.context();
  tc.accel_residual_input = meta(m, "train_toml") ? tc.accel_residual_input : w.net.residual();
  if (!meta(m, "train_toml")) {
    // Without the run's table, the terminal input's range and centre are the graph's.
    tc.terminal_altitude_range_m = w.net.terminal() && w.norm.terminal_scale > 0.0f ? 1.0 / w.norm.terminal_scale : 0.0;
    tc.terminal_altitude_offset_m = w.net.terminal() ? w.norm.terminal_offset : tc.terminal_altitude_offset_m;
  }
  if (tc.mode != train::Mode::kImage || !tc.recurrent) {
    throw InputError(source + ": ONNX metadata pinpoint.train_toml: not an image-mode recurrent run");
  }
  if (tc.context_inputs != w.net.context() || tc.accel_residual_input != w.net.residual() ||
      (tc.terminal_altitude_range_m > 0.0) != w.net.terminal()) {
    throw InputError(source + ": ONNX metadata pinpoint.train_toml has train.context_inputs = " +
                     (tc.context_inputs ? "true" : "false") +
                     ", train.accel_residual_input = " + (tc.accel_residual_input ? "true" : "false") +
                     " and train.terminal_altitude_range_m = " + std::to_string(tc.terminal_altitude_range_m) +
                     ", but 'vec.weight' has " + std::to_string(w.net.vec.in()) + " columns");
  }
  tc.frame_norm = frame_norm;
  return tc;
}

std::string import_world(const Model& m, const ImportOptions& o, const std::string& source) {
  if (o.config_path) return to_toml(load_config(*o.config_path));
  if (const std::string* c = meta(m, "config_toml")) {
    (void)parse_config(*c, source + " (metadata pinpoint.config_toml)");
    return *c;
  }
  return to_toml(Config{});
}

// Every parameter of `from` into `to` (the same architecture: the same list, in order).
void copy_parameters(nn::PolicyNet<float>& from, nn::PolicyNet<float>& to) {
  nn::ParamList<float> src, dst;
  from.collect(src);
  to.collect(dst);
  if (src.size() != dst.size()) throw std::logic_error("onnx: the imported and the configured networks differ");
  for (std::size_t i = 0; i < src.size(); ++i) {
    if (src[i].size != dst[i].size) throw std::logic_error(std::string("onnx: parameter ") + src[i].name + " differs");
    std::copy(src[i].value, src[i].value + src[i].size, dst[i].value);
  }
}

}  // namespace

std::string checkpoint_onnx(const train::Checkpoint& ck, const std::string& source) {
  if (ck.mode != "image") {
    throw InputError(source + ": a '" + ck.mode +
                     "' mode checkpoint has no ONNX flight network (only image-mode policies are the flight network)");
  }
  const std::unique_ptr<train::Agent> agent = train::restore_agent(ck, source);
  if (!agent->image_policy.recurrent) {
    throw InputError(source + ": a feed-forward (recurrent = false) image policy is not the flight network (CNN-GRU)");
  }
  const Model m = policy_model(agent->image_policy, agent->frozen().image,
                               {{"pinpoint.train_toml", ck.train_toml},
                                {"pinpoint.config_toml", ck.config_toml},
                                {"pinpoint.seed", std::to_string(ck.seed)},
                                {"pinpoint.updates", std::to_string(ck.updates)},
                                {"pinpoint.episodes", std::to_string(ck.episodes)},
                                {"pinpoint.env_steps", std::to_string(ck.env_steps)},
                                {"pinpoint.wall_s", hex_double(ck.wall_s)},
                                {"pinpoint.warmed_up", ck.warmed_up ? "1" : "0"}});
  return serialise_model(m);
}

train::Checkpoint checkpoint_from_onnx(const std::string& bytes, const std::string& source, const ImportOptions& o) {
  const Model m = parse_model(bytes, source);
  const std::unique_ptr<PolicyWeights> w = read_policy_model(m, source);
  const std::string frame_norm = resolve_frame_norm(*w, o, source);
  train::TrainConfig tc = import_train_config(m, *w, frame_norm, source);
  train::Checkpoint ck;
  ck.mode = "image";
  const std::string* t = meta(m, "train_toml");
  ck.train_toml = t != nullptr && train::parse_train_config(*t, source).frame_norm == frame_norm
                      ? *t
                      : train::train_config_toml(tc);
  ck.config_toml = import_world(m, o, source);
  ck.seed = meta_number<std::uint64_t>(m, "seed", 0, source);
  ck.updates = meta_number<std::int64_t>(m, "updates", 0, source);
  ck.episodes = meta_number<std::int64_t>(m, "episodes", 0, source);
  ck.env_steps = meta_number<std::int64_t>(m, "env_steps", 0, source);
  ck.wall_s = meta_number<double>(m, "wall_s", 0.0, source);
  ck.warmed_up = meta_number<int>(m, "warmed_up", 1, source) != 0;
  auto agent = std::make_unique<train::Agent>(tc, ck.seed);
  copy_parameters(w->net, agent->image_policy);
  flight::Normalisation norm = w->norm;
  norm.frame_norm = static_cast<std::uint32_t>(frame_norm == "standardise" ? flight::FrameNorm::kStandardise
                                                                           : flight::FrameNorm::kNone);
  set_statistics(*agent, norm, source);
  train::capture(*agent, ck);
  return ck;
}

}  // namespace pinpoint::onnx
