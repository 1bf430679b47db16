// Tests of ground/onnx/policy_graph.hpp and onnx_checkpoint.hpp: a checkpoint's flight
// network to ONNX and back is bit-exact (every weight and the normalisation; the flight
// blob and the re-exported flight header byte-identical), for the networks with and
// without the context inputs; a graph re-exported gives the same bytes; and every bad
// graph (truncated, missing or misshapen initializer, unsupported op, wrong GRU
// attributes, non-finite weight, unknown frame normalisation) is refused with the file,
// the tensor or node and the value named.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "common/rng.hpp"
#include "ground/nn/flight_blob.hpp"
#include "ground/onnx/onnx_checkpoint.hpp"
#include "ground/onnx/policy_graph.hpp"
#include "ground/train/env_factory.hpp"
#include "ground/train/export_policy.hpp"
#include "train_tiny.hpp"
#include "weights_header.hpp"

namespace pinpoint::onnx {
namespace {

namespace fl = pinpoint::flight;
using train::Checkpoint;

// An image-mode checkpoint of a fresh agent whose input statistics have seen seeded
// random frames and altimeter samples (offsets and scales that are not round numbers).
Checkpoint make_checkpoint(bool context, const std::string& frame_norm, std::uint64_t seed) {
  train::TrainConfig tc = train::test::tiny_train(train::Mode::kImage);
  tc.context_inputs = context;
  tc.frame_norm = frame_norm;
  train::Agent agent(tc, seed);
  Rng rng(seed + 100);
  train::test::feed_random_statistics(agent, rng);
  Checkpoint ck;
  ck.mode = "image";
  ck.config_toml = to_toml(train::test::tiny_world());
  ck.train_toml = train::train_config_toml(tc);
  ck.seed = seed;
  ck.updates = 7;
  ck.episodes = 70;
  ck.env_steps = 12345;
  ck.wall_s = 1.0 / 3.0;
  ck.warmed_up = true;
  train::capture(agent, ck);
  return ck;
}

std::unique_ptr<fl::WeightBlobF32> blob_of(const Checkpoint& ck) {
  return train::agent_blob(*train::restore_agent(ck, "ck"));
}

std::string import_error(const std::string& bytes, const ImportOptions& o = {}) {
  try {
    (void)checkpoint_from_onnx(bytes, "bad.onnx", o);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

void expect_same_network(const Checkpoint& a, const Checkpoint& b) {
  const auto ga = train::restore_agent(a, "a");
  const auto gb = train::restore_agent(b, "b");
  nn::ParamList<float> pa, pb;
  ga->image_policy.collect(pa);
  gb->image_policy.collect(pb);
  ASSERT_EQ(pa.size(), pb.size());
  for (std::size_t i = 0; i < pa.size(); ++i) {
    ASSERT_EQ(pa[i].size, pb[i].size) << pa[i].name;
    EXPECT_EQ(std::memcmp(pa[i].value, pb[i].value, sizeof(float) * static_cast<std::size_t>(pa[i].size)), 0)
        << pa[i].name;
  }
  const fl::Normalisation na = ga->frozen().image, nb = gb->frozen().image;
  EXPECT_EQ(std::memcmp(&na, &nb, sizeof na), 0);
}

class OnnxRoundTrip : public ::testing::TestWithParam<bool> {};

TEST_P(OnnxRoundTrip, WeightsBlobAndGraphAreBitExact) {
  const Checkpoint ck = make_checkpoint(GetParam(), "standardise", 3);
  const std::string bytes = checkpoint_onnx(ck, "ck.bin");
  const Checkpoint back = checkpoint_from_onnx(bytes, "ck.onnx", {});
  expect_same_network(ck, back);
  EXPECT_EQ(back.train_toml, ck.train_toml);
  EXPECT_EQ(back.config_toml, ck.config_toml);
  EXPECT_EQ(back.seed, ck.seed);
  EXPECT_EQ(back.updates, ck.updates);
  EXPECT_EQ(back.env_steps, ck.env_steps);
  EXPECT_EQ(back.wall_s, ck.wall_s);
  const auto ba = blob_of(ck), bb = blob_of(back);
  EXPECT_EQ(std::memcmp(ba.get(), bb.get(), sizeof *ba), 0);
  EXPECT_EQ(checkpoint_onnx(back, "ck.bin"), bytes);
}

INSTANTIATE_TEST_SUITE_P(Context, OnnxRoundTrip, ::testing::Bool());

TEST(OnnxRoundTrip, ReExportedFlightHeaderIsByteIdentical) {
  const Checkpoint ck = make_checkpoint(true, "standardise", 5);
  const Checkpoint back = checkpoint_from_onnx(checkpoint_onnx(ck, "ck.bin"), "ck.onnx", {});
  const Config world = train::test::tiny_world(2.0);
  const auto factory = train::training_environment_factory(world, train::Mode::kImage);
  auto header = [&](const Checkpoint& c) {
    const train::ExportResult r = train::export_checkpoint(
        c, "run/checkpoint.bin", [&](const Config&) { return factory; }, 1, "pinpoint export (test)");
    EXPECT_GT(r.float_errors.steps, 0);
    return ground::weights_export::weights_header_text(*r.f32, *r.q15, "w", r.provenance);
  };
  const std::string a = header(ck), b = header(back);
  EXPECT_GT(a.size(), 100000u);
  EXPECT_EQ(a, b);
}

TEST(OnnxGraph, DescribesTheStepAndItsNormalisation) {
  const Checkpoint ck = make_checkpoint(false, "none", 4);
  const Model m = parse_model(checkpoint_onnx(ck, "ck.bin"), "ck.onnx");
  EXPECT_EQ(m.ir_version, kIrVersion);
  ASSERT_EQ(m.opsets.size(), 1u);
  EXPECT_EQ(m.opsets[0].second, kOpset);
  ASSERT_EQ(m.graph.inputs.size(), 3u);
  EXPECT_EQ(m.graph.inputs[0].dims, (std::vector<std::int64_t>{1, 1, fl::kImageSize, fl::kImageSize}));
  EXPECT_EQ(m.graph.inputs[1].dims, (std::vector<std::int64_t>{1, fl::kVectorInputs}));
  EXPECT_EQ(m.graph.outputs[0].name, "action");
  EXPECT_EQ(*m.metadata_value(kFrameNormKey), "none");
  const fl::Normalisation n = train::restore_agent(ck, "ck")->frozen().image;
  EXPECT_EQ(m.graph.initializer("norm.image_scale")->floats[0], n.image_scale);
  EXPECT_EQ(m.graph.initializer("norm.vector_offset")->floats[0], n.altitude_offset);
  EXPECT_EQ(m.graph.initializer("vec.weight")->dims, (std::vector<std::int64_t>{fl::kVectorFeatures, 2}));
  // PyTorch's r, z, n blocks become ONNX's z, r, h: the first ONNX row is PyTorch's row H.
  const auto agent = train::restore_agent(ck, "ck");
  EXPECT_EQ(m.graph.initializer("gru.W")->floats[0], agent->image_policy.gru.W_ih(fl::kGruHidden, 0));
  EXPECT_EQ(m.graph.initializer("gru.B")->floats[3 * fl::kGruHidden + fl::kGruHidden], agent->image_policy.gru.b_hh[0]);
}

// ---- bad graphs --------------------------------------------------------------------

class OnnxBadInput : public ::testing::Test {
 protected:
  void SetUp() override {
    bytes = checkpoint_onnx(make_checkpoint(true, "standardise", 6), "ck.bin");
    model = parse_model(bytes, "ck.onnx");
  }
  Tensor& init(const std::string& name) {
    for (Tensor& t : model.graph.initializers) {
      if (t.name == name) return t;
    }
    throw std::logic_error(name);
  }
  Node& node(const std::string& name) {
    for (Node& n : model.graph.nodes) {
      if (n.name == name) return n;
    }
    throw std::logic_error(name);
  }
  std::string error() { return import_error(serialise_model(model)); }
  std::string bytes;
  Model model;
};

TEST_F(OnnxBadInput, EveryTruncationIsRefused) {
  // Every cut in the last 5000 bytes (the metadata, the end of the graph) and 300 spread
  // over the rest: a cut between two fields loses the frame normalisation entry, written last.
  std::vector<std::size_t> cuts;
  for (std::size_t n = bytes.size() - 5000; n < bytes.size(); ++n) cuts.push_back(n);
  for (std::size_t k = 0; k < 300; ++k) cuts.push_back(k * (bytes.size() - 5000) / 300);
  for (const std::size_t n : cuts) {
    const std::string e = import_error(bytes.substr(0, n));
    ASSERT_NE(e.find("bad.onnx"), std::string::npos) << "cut at " << n << " not refused: " << e;
  }
  EXPECT_NE(import_error(bytes.substr(0, bytes.size() / 2)).find("truncated"), std::string::npos);
}

TEST_F(OnnxBadInput, MissingInitializerIsNamed) {
  auto& in = model.graph.initializers;
  in.erase(in.begin() + static_cast<long>(&init("fc2.bias") - in.data()));
  EXPECT_NE(error().find("initializer 'fc2.bias': missing (a float tensor [30])"), std::string::npos) << error();
}

TEST_F(OnnxBadInput, WrongShapeIsNamedWithBothShapes) {
  Tensor& t = init("conv1.weight");
  t.dims = {4, 1, 5, 5};
  t.floats.assign(100, 0.1f);
  EXPECT_NE(error().find("'conv1.weight': shape [4, 1, 5, 5], expected [4, 1, 3, 3]"), std::string::npos) << error();
  Tensor& v = init("vec.weight");
  v.dims = {16, 5};
  EXPECT_NE(error().find("'vec.weight': shape [16, 5]"), std::string::npos) << error();
}

TEST_F(OnnxBadInput, UnsupportedOpIsNamed) {
  node("conv2.tanh").op_type = "Relu";
  EXPECT_NE(error().find("'conv2.tanh' (Relu): unsupported op 'Relu'"), std::string::npos) << error();
}

TEST_F(OnnxBadInput, GruAttributesAreChecked) {
  for (Attribute& a : node("gru").attributes) {
    if (a.name == "linear_before_reset") a.i = 0;
  }
  EXPECT_NE(error().find("linear_before_reset 0, expected 1"), std::string::npos) << error();
}

TEST_F(OnnxBadInput, ConvStrideIsChecked) {
  for (Attribute& a : node("conv2").attributes) {
    if (a.name == "strides") a.ints = {1, 1};
  }
  EXPECT_NE(error().find("'conv2' (Conv): attribute strides = [1, 1], expected [2, 2]"), std::string::npos) << error();
}

TEST_F(OnnxBadInput, NonFiniteWeightIsNamed) {
  init("fc1.weight").floats[17] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_NE(error().find("'fc1.weight': element 17 is NaN"), std::string::npos) << error();
}

TEST_F(OnnxBadInput, WrongDataTypeAndOpsetAreNamed) {
  init("fc3.bias").data_type = 11;
  EXPECT_NE(error().find("'fc3.bias': data type 11, expected 1 (float)"), std::string::npos) << error();
  init("fc3.bias").data_type = kFloat;
  model.opsets = {{"", 7}};
  EXPECT_NE(error().find("ai.onnx version 7 is not supported"), std::string::npos) << error();
}

TEST_F(OnnxBadInput, GraphInputsAreChecked) {
  model.graph.inputs[2].dims = {1, 64};
  EXPECT_NE(error().find("graph.input[2] 'h': shape [1, 64], expected [1, 73]"), std::string::npos) << error();
}

TEST_F(OnnxBadInput, FrameNormalisationMustBeKnown) {
  model.metadata.pop_back();  // pinpoint.frame_norm
  EXPECT_NE(error().find("give --frame-norm"), std::string::npos) << error();
  ImportOptions o;
  o.frame_norm = "standardise";
  EXPECT_EQ(import_error(serialise_model(model), o), "");
  o.frame_norm = "none";
  EXPECT_NE(import_error(bytes, o).find("'standardise' (the frame input's normalisation), but --frame-norm none"),
            std::string::npos);
}

TEST_F(OnnxBadInput, ContextOffsetsMustBeZero) {
  init("norm.vector_offset").floats[4] = 0.5f;
  EXPECT_NE(error().find("element 4 is 0.500000 / 1.000000, expected 0 / 1"), std::string::npos) << error();
}

TEST_F(OnnxBadInput, ExtraNodesAreCounted) {
  Node extra = node("norm.image_mul");
  extra.name = "extra";
  model.graph.nodes.push_back(extra);
  EXPECT_NE(error().find("3 Mul node(s), expected 2"), std::string::npos) << error();
}

TEST_F(OnnxBadInput, AbsurdDimensionsAreRefused) {
  init("fc1.weight").dims = {std::int64_t{1} << 40, std::int64_t{1} << 40};
  EXPECT_NE(error().find("'fc1.weight': shape [1099511627776, 1099511627776], expected [30, 73]"), std::string::npos)
      << error();
}

TEST_F(OnnxBadInput, MetadataNumbersAreChecked) {
  for (auto& kv : model.metadata) {
    if (kv.first == "pinpoint.seed") kv.second = "1e3";
  }
  EXPECT_NE(error().find("'pinpoint.seed' = '1e3' is not a non-negative integer"), std::string::npos) << error();
}

TEST_F(OnnxBadInput, NotOnnxAtAll) {
  EXPECT_NE(import_error("").find("bad.onnx: not an ONNX model"), std::string::npos);
  EXPECT_NE(import_error(std::string(1000, '\0')).find("bad.onnx"), std::string::npos);
}

}  // namespace
}  // namespace pinpoint::onnx
