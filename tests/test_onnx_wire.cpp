// Tests of ground/onnx/protobuf.hpp and onnx_model.hpp: the wire format by hand (varints,
// fixed values, length-delimited fields, packed and unpacked repeated scalars), a model's
// round trip through serialise_model / parse_model, and every malformed input refused
// with the file, the message path and the byte offset named.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "common/error.hpp"
#include "ground/onnx/onnx_model.hpp"
#include "ground/onnx/protobuf.hpp"

namespace pinpoint::onnx {
namespace {

const std::string kSource = "test.onnx";

std::string error_of(const std::string& bytes) {
  try {
    (void)parse_model(bytes, kSource);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(OnnxWire, VarintsRoundTrip) {
  for (const std::uint64_t v : {0ULL, 1ULL, 127ULL, 128ULL, 300ULL, 0xffffffffULL, ~0ULL}) {
    ProtoWriter w;
    w.int_field(3, static_cast<std::int64_t>(v));
    ProtoReader r(w.bytes(), 0, kSource, "x");
    ProtoField f;
    ASSERT_TRUE(r.next(f));
    EXPECT_EQ(f.number, 3);
    EXPECT_EQ(f.wire, kVarint);
    EXPECT_EQ(f.value, v);
    EXPECT_FALSE(r.next(f));
  }
  ProtoWriter w;
  w.int_field(1, 300);
  EXPECT_EQ(w.bytes(), std::string("\x08\xac\x02", 3));  // the protobuf documentation's example
  ProtoWriter n;
  n.int_field(1, -1);
  EXPECT_EQ(n.bytes().size(), 11u);  // a negative int64: ten bytes of varint
}

TEST(OnnxWire, PackedAndUnpackedRepeatedScalars) {
  ProtoWriter w;
  w.packed_int64s(1, {1, 2, 300});
  w.int_field(1, 7);
  w.float_field(4, 2.5f);
  ProtoReader r(w.bytes(), 0, kSource, "t");
  std::vector<std::int64_t> ints;
  std::vector<float> fl;
  ProtoField f;
  while (r.next(f)) {
    if (f.number == 1) r.int64s(f, ints);
    if (f.number == 4) r.floats(f, fl);
  }
  EXPECT_EQ(ints, (std::vector<std::int64_t>{1, 2, 300, 7}));
  EXPECT_EQ(fl, std::vector<float>{2.5f});
}

Model small_model() {
  Model m;
  m.ir_version = 7;
  m.opsets = {{"", 13}};
  m.producer_name = "p";
  m.metadata = {{"k", "v"}};
  Tensor t;
  t.name = "w";
  t.dims = {2, 2};
  t.floats = {1.0f, -0.0f, std::numeric_limits<float>::denorm_min(), 3.25f};
  m.graph.initializers.push_back(t);
  Node n;
  n.op_type = "Gemm";
  n.name = "g";
  n.inputs = {"x", "w", ""};
  n.outputs = {"y"};
  Attribute a;
  a.name = "transB";
  a.type = kAttrInt;
  a.i = 1;
  n.attributes.push_back(a);
  m.graph.nodes.push_back(n);
  m.graph.inputs.push_back(ValueInfo{"x", kFloat, true, {1, 2}});
  return m;
}

TEST(OnnxWire, ModelRoundTrip) {
  const std::string bytes = serialise_model(small_model());
  const Model m = parse_model(bytes, kSource);
  EXPECT_EQ(m.ir_version, 7);
  ASSERT_EQ(m.opsets.size(), 1u);
  EXPECT_EQ(m.opsets[0].second, 13);
  ASSERT_EQ(m.graph.initializers.size(), 1u);
  const Tensor& t = m.graph.initializers[0];
  EXPECT_EQ(t.dims, (std::vector<std::int64_t>{2, 2}));
  ASSERT_EQ(t.floats.size(), 4u);
  EXPECT_TRUE(std::signbit(t.floats[1]));
  EXPECT_EQ(t.floats[2], std::numeric_limits<float>::denorm_min());
  ASSERT_EQ(m.graph.nodes.size(), 1u);
  EXPECT_EQ(m.graph.nodes[0].inputs, (std::vector<std::string>{"x", "w", ""}));
  ASSERT_NE(m.graph.nodes[0].attribute("transB"), nullptr);
  EXPECT_EQ(m.graph.nodes[0].attribute("transB")->i, 1);
  EXPECT_EQ(m.graph.inputs[0].dims, (std::vector<std::int64_t>{1, 2}));
  EXPECT_EQ(*m.metadata_value("k"), "v");
  EXPECT_EQ(serialise_model(m), bytes);
}

TEST(OnnxWire, EveryTruncationIsRefusedWithItsOffset) {
  const std::string bytes = serialise_model(small_model());
  int refused = 0;
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    const std::string cut = bytes.substr(0, n);
    const std::string e = error_of(cut);
    if (e.empty()) {
      // Read: then the cut fell between two top-level fields (the wire format cannot tell;
      // the policy reader refuses what is missing), and the prefix is whole fields.
      EXPECT_EQ(serialise_model(parse_model(cut, kSource)), cut) << "cut at " << n;
      continue;
    }
    ++refused;
    EXPECT_NE(e.find("test.onnx"), std::string::npos) << "cut at " << n << ": " << e;
    EXPECT_TRUE(e.find("truncated") != std::string::npos || e.find("not an ONNX model") != std::string::npos)
        << "cut at " << n << ": " << e;
  }
  EXPECT_GE(refused, static_cast<int>(bytes.size()) - 3);
}

TEST(OnnxWire, CorruptWireTypesAndLengthsAreRefused) {
  EXPECT_NE(error_of(std::string("\x0b", 1)).find("wire type 3"), std::string::npos);
  EXPECT_NE(error_of(std::string("\x3a\xff\xff\xff\xff\x0f", 6)).find("declares 4294967295 bytes"), std::string::npos);
  EXPECT_NE(error_of(std::string(11, '\xff')).find("longer than 10 bytes"), std::string::npos);
  EXPECT_NE(error_of("PK\x03\x04 not onnx").find("test.onnx"), std::string::npos);
  // A field deep inside (a group in an attribute): the message path and the offset are named
  // (ir_version 2 bytes, then three keys with one-byte lengths, the name field 6 bytes: 14).
  ProtoWriter attribute, node, graph, model;
  attribute.bytes_field(1, "axis");
  std::string inner = attribute.bytes() + std::string("\x0b", 1);
  node.bytes_field(5, inner);
  graph.message_field(1, node);
  model.int_field(1, 7);
  model.message_field(7, graph);
  const std::string e = error_of(model.bytes());
  EXPECT_NE(e.find("test.onnx: ONNX graph.node[0].attribute[0]: corrupt: field 1 has wire type 3"), std::string::npos)
      << e;
  EXPECT_NE(e.find("(byte 14)"), std::string::npos) << e;
}

TEST(OnnxWire, NamesAreShownPrintableAndCut) {
  EXPECT_EQ(printable(std::string("a\x01\xff b", 5)), "a\\x01\\xff b");
  const std::string shown = printable(std::string(100000, 'n'));
  EXPECT_EQ(shown, std::string(80, 'n') + "... (100000 bytes)");
}

}  // namespace
}  // namespace pinpoint::onnx
