#include "ground/onnx/policy_graph.hpp"

#include <cmath>
#include <map>
#include <set>

#include "common/error.hpp"
#include "pinpoint/flight/policy.hpp"

namespace pinpoint::onnx {

namespace fl = pinpoint::flight;

namespace {

constexpr int kHidden = fl::kGruHidden;
constexpr int kGates = 3 * fl::kGruHidden;

// ---- building ------------------------------------------------------------------------

Tensor float_tensor(const std::string& name, std::vector<std::int64_t> dims, std::vector<float> v) {
  Tensor t;
  t.name = name;
  t.dims = std::move(dims);
  t.data_type = kFloat;
  t.floats = std::move(v);
  return t;
}

Tensor int_tensor(const std::string& name, std::vector<std::int64_t> v) {
  Tensor t;
  t.name = name;
  t.dims = {static_cast<std::int64_t>(v.size())};
  t.data_type = kInt64;
  t.ints = std::move(v);
  return t;
}

Attribute attr_int(const std::string& name, std::int64_t v) {
  Attribute a;
  a.name = name;
  a.type = kAttrInt;
  a.i = v;
  return a;
}

Attribute attr_ints(const std::string& name, std::vector<std::int64_t> v) {
  Attribute a;
  a.name = name;
  a.type = kAttrInts;
  a.ints = std::move(v);
  return a;
}

void add_node(Graph& g, const std::string& op, const std::string& name, std::vector<std::string> in,
              std::vector<std::string> out, std::vector<Attribute> attrs = {}) {
  Node n;
  n.op_type = op;
  n.name = name;
  n.inputs = std::move(in);
  n.outputs = std::move(out);
  n.attributes = std::move(attrs);
  g.nodes.push_back(std::move(n));
}

// Row-major [rows][cols] of an Eigen matrix (column-major storage).
std::vector<float> row_major(const nn::Mat<float>& W) {
  std::vector<float> v;
  v.reserve(static_cast<std::size_t>(W.size()));
  for (Eigen::Index o = 0; o < W.rows(); ++o) {
    for (Eigen::Index i = 0; i < W.cols(); ++i) v.push_back(W(o, i));
  }
  return v;
}

std::vector<float> values(const nn::Vec<float>& b) { return std::vector<float>(b.data(), b.data() + b.size()); }

void add_conv(Graph& g, const nn::Conv3x3<float>& c, const std::string& name, const std::string& in,
              const std::string& out) {
  g.initializers.push_back(float_tensor(name + ".weight", {c.out_c, c.in_c, 3, 3}, row_major(c.W)));
  g.initializers.push_back(float_tensor(name + ".bias", {c.out_c}, values(c.b)));
  add_node(g, "Conv", name, {in, name + ".weight", name + ".bias"}, {name + ".pre"},
           {attr_ints("dilations", {1, 1}), attr_int("group", 1), attr_ints("kernel_shape", {3, 3}),
            attr_ints("pads", {1, 1, 1, 1}), attr_ints("strides", {c.stride, c.stride})});
  add_node(g, "Tanh", name + ".tanh", {name + ".pre"}, {out});
}

void add_dense(Graph& g, const nn::Dense<float>& d, const std::string& name, const std::string& in,
               const std::string& out, bool tanh) {
  g.initializers.push_back(float_tensor(name + ".weight", {d.out(), d.in()}, row_major(d.W)));
  g.initializers.push_back(float_tensor(name + ".bias", {d.out()}, values(d.b)));
  const std::string pre = tanh ? name + ".pre" : out;
  add_node(g, "Gemm", name, {in, name + ".weight", name + ".bias"}, {pre},
           {attr_int("transA", 0), attr_int("transB", 1)});
  if (tanh) add_node(g, "Tanh", name + ".tanh", {pre}, {out});
}

// PyTorch's gate blocks [r; z; n] -> ONNX's [z; r; h], each H rows.
constexpr int kTorchBlockOfOnnx[3] = {1, 0, 2};

void add_gru(Graph& g, const nn::Gru<float>& gru, const std::string& in, const std::string& h0,
             const std::string& h_out) {
  std::vector<float> W, R, B;
  for (const int blk : kTorchBlockOfOnnx) {
    for (int o = blk * kHidden; o < (blk + 1) * kHidden; ++o) {
      for (Eigen::Index i = 0; i < gru.W_ih.cols(); ++i) W.push_back(gru.W_ih(o, i));
      for (Eigen::Index i = 0; i < gru.W_hh.cols(); ++i) R.push_back(gru.W_hh(o, i));
    }
  }
  for (const nn::Vec<float>* b : {&gru.b_ih, &gru.b_hh}) {
    for (const int blk : kTorchBlockOfOnnx) {
      for (int o = blk * kHidden; o < (blk + 1) * kHidden; ++o) B.push_back((*b)[o]);
    }
  }
  g.initializers.push_back(float_tensor("gru.W", {1, kGates, gru.W_ih.cols()}, std::move(W)));
  g.initializers.push_back(float_tensor("gru.R", {1, kGates, kHidden}, std::move(R)));
  g.initializers.push_back(float_tensor("gru.B", {1, 2 * kGates}, std::move(B)));
  add_node(g, "GRU", "gru", {in, "gru.W", "gru.R", "gru.B", "", h0}, {"gru.Y", h_out},
           {attr_int("hidden_size", kHidden), attr_int("linear_before_reset", 1)});
}

ValueInfo float_value(const std::string& name, std::vector<std::int64_t> dims) {
  ValueInfo v;
  v.name = name;
  v.elem_type = kFloat;
  v.has_shape = true;
  v.dims = std::move(dims);
  return v;
}

// The vector input is always the flight module's kVectorInputs wide; a network whose
// vector branch reads fewer (an older weight format) takes a slice of the first ones.
// One that reads all takes the terminal altitude (the last) through a Tanh.
void add_normalisation(Graph& g, const fl::Normalisation& n, int vector_inputs) {
  std::vector<float> off(fl::kVectorInputs, 0.0f), scale(fl::kVectorInputs, 1.0f);
  off[0] = n.altitude_offset;
  off[1] = n.vz_offset;
  scale[0] = n.altitude_scale;
  scale[1] = n.vz_scale;
  if (vector_inputs == fl::kVectorInputs) {
    off[fl::kTerminalInput] = n.terminal_offset;
    scale[fl::kTerminalInput] = n.terminal_scale;
  }
  g.initializers.push_back(float_tensor("norm.image_offset", {}, {n.image_offset}));
  g.initializers.push_back(float_tensor("norm.image_scale", {}, {n.image_scale}));
  g.initializers.push_back(float_tensor("norm.vector_offset", {fl::kVectorInputs}, off));
  g.initializers.push_back(float_tensor("norm.vector_scale", {fl::kVectorInputs}, scale));
  add_node(g, "Sub", "norm.image_sub", {"frame", "norm.image_offset"}, {"image.centred"});
  add_node(g, "Mul", "norm.image_mul", {"image.centred", "norm.image_scale"}, {"image.u"});
  add_node(g, "Sub", "norm.vector_sub", {"vector", "norm.vector_offset"}, {"vector.centred"});
  add_node(g, "Mul", "norm.vector_mul", {"vector.centred", "norm.vector_scale"}, {"vector.u"});
  const bool whole = vector_inputs == fl::kVectorInputs;
  g.initializers.push_back(int_tensor("slice.starts", {0}));
  g.initializers.push_back(int_tensor("slice.ends", {whole ? fl::kTerminalInput : vector_inputs}));
  g.initializers.push_back(int_tensor("slice.axes", {1}));
  add_node(g, "Slice", "vector.altimeter", {"vector.u", "slice.starts", "slice.ends", "slice.axes"},
           {whole ? "vector.head" : "vec.in"});
  if (!whole) return;
  g.initializers.push_back(int_tensor("slice.terminal_starts", {fl::kTerminalInput}));
  g.initializers.push_back(int_tensor("slice.terminal_ends", {fl::kVectorInputs}));
  add_node(g, "Slice", "vector.terminal_slice",
           {"vector.u", "slice.terminal_starts", "slice.terminal_ends", "slice.axes"}, {"vector.terminal_lin"});
  add_node(g, "Tanh", "vector.terminal_tanh", {"vector.terminal_lin"}, {"vector.terminal"});
  add_node(g, "Concat", "vector.concat", {"vector.head", "vector.terminal"}, {"vec.in"}, {attr_int("axis", 1)});
}

}  // namespace

Model policy_model(const nn::PolicyNet<float>& net, const fl::Normalisation& norm,
                   std::vector<std::pair<std::string, std::string>> metadata) {
  Model m;
  m.ir_version = kIrVersion;
  m.opsets = {{"", kOpset}};
  m.producer_name = "pinpoint";
  m.producer_version = std::to_string(fl::kWeightFormatVersion);
  m.doc_string = "pinpoint flight network, one step (docs/python.md, ONNX)";
  Graph& g = m.graph;
  g.name = "pinpoint_policy_step";
  const std::int64_t S = fl::kImageSize;
  g.inputs = {float_value("frame", {1, 1, S, S}), float_value("vector", {1, fl::kVectorInputs}),
              float_value("h", {1, kHidden})};
  g.outputs = {float_value("action", {1, fl::kActions}), float_value("h_next", {1, kHidden})};
  add_normalisation(g, norm, net.vec.in());
  add_conv(g, net.conv1, "conv1", "image.u", "conv1.out");
  add_conv(g, net.conv2, "conv2", "conv1.out", "conv2.out");
  add_conv(g, net.conv3, "conv3", "conv2.out", "conv3.out");
  add_conv(g, net.conv4, "conv4", "conv3.out", "conv4.out");
  g.initializers.push_back(int_tensor("shape.image_features", {1, fl::kImageFeatures}));
  add_node(g, "Reshape", "image.flatten", {"conv4.out", "shape.image_features"}, {"image.features"});
  add_dense(g, net.vec, "vec", "vec.in", "vector.features", true);
  add_node(g, "Concat", "gru.concat", {"image.features", "vector.features"}, {"gru.x"}, {attr_int("axis", 1)});
  g.initializers.push_back(int_tensor("shape.gru_x", {1, 1, fl::kGruInputs}));
  g.initializers.push_back(int_tensor("shape.gru_h", {1, 1, kHidden}));
  g.initializers.push_back(int_tensor("shape.h", {1, kHidden}));
  add_node(g, "Reshape", "gru.x_seq", {"gru.x", "shape.gru_x"}, {"gru.x_seq"});
  add_node(g, "Reshape", "gru.h0", {"h", "shape.gru_h"}, {"gru.h0"});
  add_gru(g, net.gru, "gru.x_seq", "gru.h0", "gru.Y_h");
  add_node(g, "Reshape", "h_next", {"gru.Y_h", "shape.h"}, {"h_next"});
  add_dense(g, net.fc1, "fc1", "h_next", "fc1.out", true);
  add_dense(g, net.fc2, "fc2", "fc1.out", "fc2.out", true);
  add_dense(g, net.fc3, "fc3", "fc2.out", "action", false);
  metadata.emplace_back(kFrameNormKey, fl::standardises(norm) ? "standardise" : "none");
  m.metadata = std::move(metadata);
  return m;
}

namespace {

// ---- reading -------------------------------------------------------------------------

std::string dims_text(const std::vector<std::int64_t>& d) {
  std::string s = "[";
  for (std::size_t i = 0; i < d.size(); ++i)
    s += (i ? ", " : "") + (d[i] < 0 ? std::string("?") : std::to_string(d[i]));
  return s + "]";
}

std::string ints_text(const std::vector<std::int64_t>& d) { return dims_text(d); }

void check_opset(const Model& m, const std::string& source) {
  bool found = false;
  for (const auto& [domain, version] : m.opsets) {
    if (domain != "" && domain != "ai.onnx") continue;
    found = true;
    if (version < 9 || version > 21) {
      throw InputError(source + ": ONNX opset_import: ai.onnx version " + std::to_string(version) +
                       " is not supported (9 to 21; pinpoint writes " + std::to_string(kOpset) + ")");
    }
  }
  if (!found) throw InputError(source + ": ONNX opset_import: no ai.onnx (default domain) opset");
}

// The graph's inputs that are not initializers (before IR version 4 every initializer
// was listed as an input too), then its outputs: names, float, the step's shapes.
void check_io(const Graph& g, const std::string& source) {
  const std::int64_t S = fl::kImageSize;
  const std::vector<std::pair<std::string, std::vector<std::int64_t>>> ins = {
      {"frame", {1, 1, S, S}}, {"vector", {1, fl::kVectorInputs}}, {"h", {1, kHidden}}};
  const std::vector<std::pair<std::string, std::vector<std::int64_t>>> outs = {{"action", {1, fl::kActions}},
                                                                               {"h_next", {1, kHidden}}};
  std::vector<const ValueInfo*> inputs;
  for (const ValueInfo& v : g.inputs) {
    if (g.initializer(v.name) == nullptr) inputs.push_back(&v);
  }
  auto check = [&](const char* what, const std::vector<const ValueInfo*>& have,
                   const std::vector<std::pair<std::string, std::vector<std::int64_t>>>& want) {
    if (have.size() != want.size()) {
      throw InputError(source + ": ONNX graph." + what + ": " + std::to_string(have.size()) + " tensors, expected " +
                       std::to_string(want.size()) + " (" + want[0].first + ", ...)");
    }
    for (std::size_t i = 0; i < want.size(); ++i) {
      const ValueInfo& v = *have[i];
      const std::string at =
          source + ": ONNX graph." + what + "[" + std::to_string(i) + "] '" + printable(v.name) + "'";
      if (v.name != want[i].first) throw InputError(at + ": expected the name '" + want[i].first + "'");
      if (v.elem_type != kFloat)
        throw InputError(at + ": element type " + std::to_string(v.elem_type) + ", expected 1 (float)");
      bool same = v.dims.size() == want[i].second.size();
      for (std::size_t k = 0; same && k < v.dims.size(); ++k) same = v.dims[k] < 0 || v.dims[k] == want[i].second[k];
      if (v.has_shape && !same) {
        throw InputError(at + ": shape " + dims_text(v.dims) + ", expected " + dims_text(want[i].second));
      }
    }
  };
  check("input", inputs, ins);
  std::vector<const ValueInfo*> outputs;
  for (const ValueInfo& v : g.outputs) outputs.push_back(&v);
  check("output", outputs, outs);
}

const std::set<std::string>& supported_ops() {
  static const std::set<std::string> ops = {"Sub",    "Mul", "Conv",  "Tanh",     "Reshape",  "Flatten", "Gemm",
                                            "Concat", "GRU", "Slice", "Constant", "Identity", "Squeeze", "Unsqueeze"};
  return ops;
}

std::string node_text(const Graph& g, const Node& n) {
  return "graph.node[" + std::to_string(&n - g.nodes.data()) + "] '" + printable(n.name) + "' (" +
         printable(n.op_type) + ")";
}

// The op census: only supported ops in the default domain, each of the network's as often
// as it has it (one GRU; 4 Conv; 7 Tanh: conv1..4, vec, fc1, fc2; 4 Gemm; 2 Sub and 2 Mul:
// the input normalisation; one Concat; at most one Slice: the altimeter of the vector).
// A network with the terminal altitude input has one more Tanh, Concat and Slice each.
const Node& check_ops(const Graph& g, bool terminal, const std::string& source) {
  const Node* gru = nullptr;
  std::map<std::string, int> count;
  for (const Node& n : g.nodes) {
    if ((!n.domain.empty() && n.domain != "ai.onnx") || supported_ops().count(n.op_type) == 0) {
      throw InputError(source + ": ONNX " + node_text(g, n) + ": unsupported op '" +
                       printable(n.domain.empty() ? n.op_type : n.domain + "." + n.op_type) +
                       "' (the flight network uses Conv, Gemm, GRU, Tanh, Sub, Mul and shape ops only)");
    }
    if (n.op_type == "GRU" && gru == nullptr) gru = &n;
    ++count[n.op_type];
  }
  const int t = terminal ? 1 : 0;
  const std::map<std::string, int> want = {{"GRU", 1}, {"Conv", 4}, {"Tanh", 7 + t},  {"Gemm", 4},
                                           {"Sub", 2}, {"Mul", 2},  {"Concat", 1 + t}};
  for (const auto& [op, n] : want) {
    if (count[op] != n) {
      throw InputError(source + ": ONNX graph: " + std::to_string(count[op]) + " " + op + " node(s), expected " +
                       std::to_string(n) + " (conv1..conv4, vec, gru, fc1..fc3 and the input normalisation)");
    }
  }
  if (count["Slice"] > 1 + t) {
    throw InputError(source + ": ONNX graph: " + std::to_string(count["Slice"]) + " Slice nodes, expected at most " +
                     std::to_string(1 + t));
  }
  return *gru;
}

// An initializer `name` of float type and shape `dims` (any shape of that many elements
// when dims is empty and want_elements > 0), finite.
const Tensor& float_init(const Graph& g, const std::string& name, const std::vector<std::int64_t>& dims,
                         const std::string& source, std::int64_t want_elements = -1) {
  const Tensor* t = g.initializer(name);
  const std::string at = source + ": ONNX initializer '" + printable(name) + "'";
  if (t == nullptr) throw InputError(at + ": missing (a float tensor " + dims_text(dims) + ")");
  if (t->external) throw InputError(at + ": its data is in an external file (not supported)");
  if (t->data_type != kFloat) {
    throw InputError(at + ": data type " + std::to_string(t->data_type) + ", expected 1 (float)");
  }
  const bool shape_ok = want_elements >= 0 ? t->elements() == want_elements : t->dims == dims;
  if (!shape_ok) {
    throw InputError(at + ": shape " + dims_text(t->dims) + ", expected " +
                     (want_elements >= 0 ? std::to_string(want_elements) + " element(s)" : dims_text(dims)));
  }
  if (static_cast<std::int64_t>(t->floats.size()) != t->elements()) {
    throw InputError(at + ": " + std::to_string(t->floats.size()) + " values for shape " + dims_text(t->dims) +
                     " (truncated data?)");
  }
  for (std::size_t i = 0; i < t->floats.size(); ++i) {
    if (!std::isfinite(t->floats[i])) {
      throw InputError(at + ": element " + std::to_string(i) + " is " +
                       (std::isnan(t->floats[i]) ? "NaN" : "infinite"));
    }
  }
  return *t;
}

void fill(const std::vector<float>& v, nn::Mat<float>& W) {
  std::size_t k = 0;
  for (Eigen::Index o = 0; o < W.rows(); ++o) {
    for (Eigen::Index i = 0; i < W.cols(); ++i) W(o, i) = v[k++];
  }
}

void fill(const std::vector<float>& v, nn::Vec<float>& b) {
  for (Eigen::Index o = 0; o < b.size(); ++o) b[o] = v[static_cast<std::size_t>(o)];
}

std::int64_t int_attr(const Node& n, const char* name, std::int64_t dflt) {
  const Attribute* a = n.attribute(name);
  return a == nullptr ? dflt : a->i;
}

void expect_attr(const Graph& g, const Node& n, const std::string& source, const char* name,
                 const std::vector<std::int64_t>& want, bool absent_ok) {
  const Attribute* a = n.attribute(name);
  if (a == nullptr && absent_ok) return;
  const std::vector<std::int64_t> have = a == nullptr ? std::vector<std::int64_t>{} : a->ints;
  if (have != want) {
    throw InputError(source + ": ONNX " + node_text(g, n) + ": attribute " + name + " = " +
                     (a == nullptr ? std::string("(absent)") : ints_text(have)) + ", expected " + ints_text(want));
  }
}

void read_conv(const Graph& g, nn::Conv3x3<float>& c, const std::string& name, const std::string& source) {
  const Node* node = nullptr;
  for (const Node& n : g.nodes) {
    if (n.op_type == "Conv" && n.inputs.size() >= 2 && n.inputs[1] == name + ".weight") node = &n;
  }
  if (node == nullptr) throw InputError(source + ": ONNX graph: no Conv node takes '" + name + ".weight'");
  if (node->inputs.size() != 3 || node->inputs[2] != name + ".bias") {
    throw InputError(source + ": ONNX " + node_text(g, *node) + ": expected the bias '" + name + ".bias' as input 2");
  }
  expect_attr(g, *node, source, "kernel_shape", {3, 3}, true);
  expect_attr(g, *node, source, "pads", {1, 1, 1, 1}, false);
  expect_attr(g, *node, source, "strides", {c.stride, c.stride}, c.stride == 1);
  expect_attr(g, *node, source, "dilations", {1, 1}, true);
  const Attribute* pad = node->attribute("auto_pad");
  if (int_attr(*node, "group", 1) != 1 || (pad != nullptr && pad->s != "NOTSET")) {
    throw InputError(
        source + ": ONNX " + node_text(g, *node) + ": group " + std::to_string(int_attr(*node, "group", 1)) +
        (pad ? ", auto_pad " + printable(pad->s) : std::string()) + "; expected group 1 and explicit pads");
  }
  fill(float_init(g, name + ".weight", {c.out_c, c.in_c, 3, 3}, source).floats, c.W);
  fill(float_init(g, name + ".bias", {c.out_c}, source).floats, c.b);
}

void read_dense(const Graph& g, nn::Dense<float>& d, const std::string& name, const std::string& source) {
  for (const Node& n : g.nodes) {
    if (n.inputs.size() < 2 || n.inputs[1] != name + ".weight") continue;
    const Attribute* alpha = n.attribute("alpha");
    const Attribute* beta = n.attribute("beta");
    if (n.op_type != "Gemm" || int_attr(n, "transA", 0) != 0 || int_attr(n, "transB", 0) != 1 ||
        (alpha != nullptr && alpha->f != 1.0f) || (beta != nullptr && beta->f != 1.0f) || n.inputs.size() != 3 ||
        n.inputs[2] != name + ".bias") {
      throw InputError(
          source + ": ONNX " + node_text(g, n) + ": '" + name +
          ".weight' must be input 1 of a Gemm with transB = 1, transA = 0, alpha = beta = 1 and the bias '" + name +
          ".bias' (PyTorch's nn.Linear on a [1, in] tensor)");
    }
  }
  fill(float_init(g, name + ".weight", {d.out(), d.in()}, source).floats, d.W);
  fill(float_init(g, name + ".bias", {d.out()}, source).floats, d.b);
}

void check_gru_node(const Graph& g, const Node& n, const std::string& source) {
  const std::string at = source + ": ONNX " + node_text(g, n);
  auto bad = [&](const std::string& what) { throw InputError(at + ": " + what); };
  if (int_attr(n, "hidden_size", -1) != kHidden) {
    bad("hidden_size " + std::to_string(int_attr(n, "hidden_size", -1)) + ", expected " + std::to_string(kHidden));
  }
  if (int_attr(n, "linear_before_reset", 0) != 1) {
    bad("linear_before_reset " + std::to_string(int_attr(n, "linear_before_reset", 0)) +
        ", expected 1 (PyTorch's GRU: the reset gate multiplies R h + Rb)");
  }
  if (int_attr(n, "layout", 0) != 0) bad("layout " + std::to_string(int_attr(n, "layout", 0)) + ", expected 0");
  const Attribute* dir = n.attribute("direction");
  if (dir != nullptr && dir->s != "forward") bad("direction '" + printable(dir->s) + "', expected 'forward'");
  if (n.attribute("clip") != nullptr) bad("attribute clip is not supported");
  const Attribute* act = n.attribute("activations");
  if (act != nullptr && act->strings != std::vector<std::string>{"Sigmoid", "Tanh"}) {
    bad("activations other than the default (Sigmoid, Tanh)");
  }
  if (n.inputs.size() < 6 || n.inputs[3].empty() || n.inputs[5].empty() || !n.inputs[4].empty()) {
    bad("expected the inputs X, W, R, B, no sequence_lens, initial_h (one step from the state h)");
  }
}

void read_gru(const Graph& g, const Node& n, nn::Gru<float>& gru, const std::string& source) {
  check_gru_node(g, n, source);
  const std::int64_t In = gru.W_ih.cols();
  const std::vector<float>& W = float_init(g, n.inputs[1], {1, kGates, In}, source).floats;
  const std::vector<float>& R = float_init(g, n.inputs[2], {1, kGates, kHidden}, source).floats;
  const std::vector<float>& B = float_init(g, n.inputs[3], {1, 2 * kGates}, source).floats;
  for (int k = 0; k < 3; ++k) {
    const int blk = kTorchBlockOfOnnx[k];
    for (int j = 0; j < kHidden; ++j) {
      const int o = blk * kHidden + j;
      const std::size_t src = static_cast<std::size_t>(k * kHidden + j);
      for (Eigen::Index i = 0; i < In; ++i)
        gru.W_ih(o, i) = W[src * static_cast<std::size_t>(In) + static_cast<std::size_t>(i)];
      for (int i = 0; i < kHidden; ++i) gru.W_hh(o, i) = R[src * kHidden + static_cast<std::size_t>(i)];
      gru.b_ih[o] = B[src];
      gru.b_hh[o] = B[static_cast<std::size_t>(kGates) + src];
    }
  }
}

// The terminal altitude's offset and scale are read only for a network that takes it;
// the context's entries must be 0 / 1 (it enters the network as it is).
fl::Normalisation read_normalisation(const Graph& g, bool terminal, const std::string& source) {
  fl::Normalisation n{};
  n.image_offset = float_init(g, "norm.image_offset", {}, source, 1).floats[0];
  n.image_scale = float_init(g, "norm.image_scale", {}, source, 1).floats[0];
  const std::vector<float>& off = float_init(g, "norm.vector_offset", {fl::kVectorInputs}, source).floats;
  const std::vector<float>& scale = float_init(g, "norm.vector_scale", {fl::kVectorInputs}, source).floats;
  for (int i = fl::kAltimeterInputs; i < fl::kTerminalInput; ++i) {
    if (off[static_cast<std::size_t>(i)] != 0.0f || scale[static_cast<std::size_t>(i)] != 1.0f) {
      throw InputError(source + ": ONNX initializers 'norm.vector_offset' / 'norm.vector_scale': element " +
                       std::to_string(i) + " is " + std::to_string(off[static_cast<std::size_t>(i)]) + " / " +
                       std::to_string(scale[static_cast<std::size_t>(i)]) +
                       ", expected 0 / 1 (the context enters the network as it is)");
    }
  }
  n.altitude_offset = off[0];
  n.vz_offset = off[1];
  n.altitude_scale = scale[0];
  n.vz_scale = scale[1];
  if (terminal) {
    const float s = scale[fl::kTerminalInput];
    if (s != 0.0f && !fl::scale_ok(s)) {
      throw InputError(source + ": ONNX initializer 'norm.vector_scale': element " +
                       std::to_string(fl::kTerminalInput) + " (the terminal altitude's scale) is " + std::to_string(s) +
                       ", expected 0 (off) or 1e-6 .. 1e6 [1/m]");
    }
    n.terminal_offset = off[fl::kTerminalInput];
    n.terminal_scale = s;
  }
  return n;
}

}  // namespace

std::unique_ptr<PolicyWeights> read_policy_model(const Model& m, const std::string& source) {
  check_opset(m, source);
  const Graph& g = m.graph;
  check_io(g, source);
  const Tensor* vw = g.initializer("vec.weight");
  const bool known = vw != nullptr && vw->dims.size() == 2 && nn::PolicyNet<float>::valid_vector_width(vw->dims[1]);
  if (vw != nullptr && !known) {
    const std::string f = "[" + std::to_string(fl::kVectorFeatures) + ", ";
    throw InputError(source + ": ONNX initializer 'vec.weight': shape " + dims_text(vw->dims) + ", expected " + f +
                     std::to_string(fl::kVectorInputs) + "] (the context and the terminal altitude), " + f +
                     std::to_string(nn::PolicyNet<float>::kWithoutTerminal) + "] (the context), " + f +
                     std::to_string(nn::PolicyNet<float>::kWithoutResidual) +
                     "] (the context without the residual) or " + f + std::to_string(fl::kAltimeterInputs) + "]");
  }
  const int width = known ? static_cast<int>(vw->dims[1]) : fl::kAltimeterInputs;
  const Node& gru = check_ops(g, width == fl::kVectorInputs, source);
  auto w = std::make_unique<PolicyWeights>(width);
  nn::PolicyNet<float>& net = w->net;
  read_conv(g, net.conv1, "conv1", source);
  read_conv(g, net.conv2, "conv2", source);
  read_conv(g, net.conv3, "conv3", source);
  read_conv(g, net.conv4, "conv4", source);
  read_dense(g, net.vec, "vec", source);
  read_gru(g, gru, net.gru, source);
  read_dense(g, net.fc1, "fc1", source);
  read_dense(g, net.fc2, "fc2", source);
  read_dense(g, net.fc3, "fc3", source);
  w->norm = read_normalisation(g, width == fl::kVectorInputs, source);
  if (const std::string* fn = m.metadata_value(kFrameNormKey)) {
    if (*fn != "none" && *fn != "standardise") {
      throw InputError(source + ": ONNX metadata_props '" + kFrameNormKey + "' = '" + printable(*fn) +
                       "', expected 'none' or 'standardise'");
    }
    w->frame_norm = *fn;
  }
  return w;
}

}  // namespace pinpoint::onnx
