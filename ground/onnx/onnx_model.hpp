// ground/onnx/onnx_model.hpp - the subset of an ONNX model (onnx.proto) that a policy
// graph of one step needs, written and read by hand on the protocol-buffer wire format
// (protobuf.hpp): ModelProto (ir_version 1, opset_import 8, producer 2/3, doc 6, graph 7,
// metadata_props 14), GraphProto (node 1, name 2, initializer 5, input 11, output 12),
// NodeProto (input 1, output 2, name 3, op_type 4, attribute 5, domain 7),
// AttributeProto (name 1, f 2, i 3, s 4, t 5, floats 7, ints 8, type 20), TensorProto
// (dims 1, data_type 2, float_data 4, int64_data 7, name 8, raw_data 9,
// data_location 14), ValueInfoProto / TypeProto / TensorShapeProto for the graph's
// inputs and outputs. Every other field is skipped when read (sub-graphs included).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace pinpoint::onnx {

inline constexpr int kFloat = 1;  // TensorProto.DataType FLOAT
inline constexpr int kInt64 = 7;  // TensorProto.DataType INT64
enum AttributeType : int { kAttrFloat = 1, kAttrInt = 2, kAttrString = 3, kAttrTensor = 4, kAttrInts = 7 };

struct Tensor {
  std::string name;
  std::vector<std::int64_t> dims;
  int data_type = kFloat;
  std::vector<float> floats;       // FLOAT data
  std::vector<std::int64_t> ints;  // INT64 data
  bool external = false;           // data_location EXTERNAL: the data is in another file
  std::int64_t elements() const;   // the product of dims (1 for a scalar; -1 if negative or above 2^40)
};

struct Attribute {
  std::string name;
  int type = 0;
  float f = 0.0f;
  std::int64_t i = 0;
  std::string s;
  std::vector<float> floats;
  std::vector<std::int64_t> ints;
  std::vector<std::string> strings;
  std::optional<Tensor> t;
};

struct Node {
  std::string name, op_type, domain;
  std::vector<std::string> inputs, outputs;
  std::vector<Attribute> attributes;
  const Attribute* attribute(const std::string& attr_name) const;
};

// A graph input or output: elem_type and dims (-1 for a symbolic or unknown dimension).
struct ValueInfo {
  std::string name;
  int elem_type = 0;
  bool has_shape = false;
  std::vector<std::int64_t> dims;
};

struct Graph {
  std::string name;
  std::vector<Node> nodes;
  std::vector<Tensor> initializers;
  std::vector<ValueInfo> inputs, outputs;
  const Tensor* initializer(const std::string& tensor_name) const;
};

struct Model {
  std::int64_t ir_version = 0;
  std::vector<std::pair<std::string, std::int64_t>> opsets;  // (domain, version)
  std::string producer_name, producer_version, doc_string;
  Graph graph;
  std::vector<std::pair<std::string, std::string>> metadata;
  const std::string* metadata_value(const std::string& key) const;
};

// A string of the file as an error message shows it: bytes outside printable ASCII as
// \xNN, cut after 80 characters (a name may be any bytes, of any length).
std::string printable(const std::string& s);

std::string serialise_model(const Model& m);
// Throws InputError naming `source`, the message path and the byte offset when the bytes
// are not a well-formed ModelProto (truncated, corrupt wire format, no graph).
Model parse_model(const std::string& bytes, const std::string& source);

}  // namespace pinpoint::onnx
