#include "ground/onnx/onnx_model.hpp"

#include "common/error.hpp"
#include "ground/onnx/protobuf.hpp"

namespace pinpoint::onnx {

std::int64_t Tensor::elements() const {
  std::int64_t n = 1;
  for (const std::int64_t d : dims) {
    if (d < 0 || (d > 0 && n > (std::int64_t{1} << 40) / d)) return -1;  // no tensor of ours comes near
    n *= d;
  }
  return n;
}

const Attribute* Node::attribute(const std::string& attr_name) const {
  for (const Attribute& a : attributes) {
    if (a.name == attr_name) return &a;
  }
  return nullptr;
}

const Tensor* Graph::initializer(const std::string& tensor_name) const {
  for (const Tensor& t : initializers) {
    if (t.name == tensor_name) return &t;
  }
  return nullptr;
}

const std::string* Model::metadata_value(const std::string& key) const {
  for (const auto& kv : metadata) {
    if (kv.first == key) return &kv.second;
  }
  return nullptr;
}

std::string printable(const std::string& s) {
  std::string out;
  for (const char c : s) {
    if (out.size() >= 80) return out + "... (" + std::to_string(s.size()) + " bytes)";
    const auto u = static_cast<unsigned char>(c);
    if (u >= 0x20 && u < 0x7f) {
      out.push_back(c);
    } else {
      const char* hex = "0123456789abcdef";
      out += std::string("\\x") + hex[u >> 4] + hex[u & 15];
    }
  }
  return out;
}

namespace {

// ---- writing -------------------------------------------------------------------------

ProtoWriter tensor_proto(const Tensor& t) {
  ProtoWriter w;
  if (!t.dims.empty()) w.packed_int64s(1, t.dims);
  w.int_field(2, t.data_type);
  w.bytes_field(8, t.name);
  std::string raw;
  if (t.data_type == kFloat) {
    raw.reserve(t.floats.size() * 4);
    for (const float v : t.floats) append_float_le(raw, v);
  } else {
    for (const std::int64_t v : t.ints) {
      for (int i = 0; i < 8; ++i) raw.push_back(static_cast<char>((static_cast<std::uint64_t>(v) >> (8 * i)) & 0xff));
    }
  }
  w.bytes_field(9, raw);
  return w;
}

ProtoWriter attribute_proto(const Attribute& a) {
  ProtoWriter w;
  w.bytes_field(1, a.name);
  switch (a.type) {
    case kAttrFloat:
      w.float_field(2, a.f);
      break;
    case kAttrInt:
      w.int_field(3, a.i);
      break;
    case kAttrString:
      w.bytes_field(4, a.s);
      break;
    case kAttrTensor:
      w.message_field(5, tensor_proto(*a.t));
      break;
    case kAttrInts:
      for (const std::int64_t v : a.ints) w.int_field(8, v);
      break;
    default:
      throw std::logic_error("onnx: attribute type " + std::to_string(a.type) + " is not written");
  }
  w.int_field(20, a.type);
  return w;
}

ProtoWriter node_proto(const Node& n) {
  ProtoWriter w;
  for (const std::string& s : n.inputs) w.bytes_field(1, s);
  for (const std::string& s : n.outputs) w.bytes_field(2, s);
  w.bytes_field(3, n.name);
  w.bytes_field(4, n.op_type);
  for (const Attribute& a : n.attributes) w.message_field(5, attribute_proto(a));
  if (!n.domain.empty()) w.bytes_field(7, n.domain);
  return w;
}

ProtoWriter value_info_proto(const ValueInfo& v) {
  ProtoWriter shape;
  for (const std::int64_t d : v.dims) {
    ProtoWriter dim;
    dim.int_field(1, d);
    shape.message_field(1, dim);
  }
  ProtoWriter tensor_type;
  tensor_type.int_field(1, v.elem_type);
  tensor_type.message_field(2, shape);
  ProtoWriter type;
  type.message_field(1, tensor_type);
  ProtoWriter w;
  w.bytes_field(1, v.name);
  w.message_field(2, type);
  return w;
}

ProtoWriter graph_proto(const Graph& g) {
  ProtoWriter w;
  for (const Node& n : g.nodes) w.message_field(1, node_proto(n));
  w.bytes_field(2, g.name);
  for (const Tensor& t : g.initializers) w.message_field(5, tensor_proto(t));
  for (const ValueInfo& v : g.inputs) w.message_field(11, value_info_proto(v));
  for (const ValueInfo& v : g.outputs) w.message_field(12, value_info_proto(v));
  return w;
}

}  // namespace

std::string serialise_model(const Model& m) {
  ProtoWriter w;
  w.int_field(1, m.ir_version);
  w.bytes_field(2, m.producer_name);
  w.bytes_field(3, m.producer_version);
  if (!m.doc_string.empty()) w.bytes_field(6, m.doc_string);
  w.message_field(7, graph_proto(m.graph));
  for (const auto& [domain, version] : m.opsets) {
    ProtoWriter o;
    o.bytes_field(1, domain);
    o.int_field(2, version);
    w.message_field(8, o);
  }
  for (const auto& [key, value] : m.metadata) {
    ProtoWriter kv;
    kv.bytes_field(1, key);
    kv.bytes_field(2, value);
    w.message_field(14, kv);
  }
  return w.bytes();
}

namespace {

// ---- reading -------------------------------------------------------------------------

void tensor_raw_data(const ProtoReader& r, const ProtoField& raw, Tensor& t) {
  const std::string_view b = raw.bytes;
  if (t.data_type == kFloat) {
    if (b.size() % 4 != 0) r.fail("raw_data of " + std::to_string(b.size()) + " bytes is not whole floats", raw.offset);
    for (std::size_t i = 0; i < b.size(); i += 4) t.floats.push_back(float_le(b.data() + i));
  } else if (t.data_type == kInt64) {
    if (b.size() % 8 != 0) r.fail("raw_data of " + std::to_string(b.size()) + " bytes is not whole int64s", raw.offset);
    for (std::size_t i = 0; i < b.size(); i += 8) t.ints.push_back(int64_le(b.data() + i));
  }
}

Tensor read_tensor(ProtoReader r) {
  Tensor t;
  ProtoField f;
  std::optional<ProtoField> raw;
  while (r.next(f)) {
    if (f.number == 1) r.int64s(f, t.dims);
    if (f.number == 2) t.data_type = static_cast<int>(r.integer(f));
    if (f.number == 4) r.floats(f, t.floats);
    if (f.number == 7) r.int64s(f, t.ints);
    if (f.number == 8) t.name = r.text(f);
    if (f.number == 9) raw = f;
    if (f.number == 14) t.external = r.integer(f) == 1;
  }
  if (raw) tensor_raw_data(r, *raw, t);  // data_type may follow raw_data in the file
  return t;
}

Attribute read_attribute(ProtoReader r) {
  Attribute a;
  ProtoField f;
  while (r.next(f)) {
    if (f.number == 1) a.name = r.text(f);
    if (f.number == 2) a.f = r.real(f);
    if (f.number == 3) a.i = r.integer(f);
    if (f.number == 4) a.s = r.text(f);
    if (f.number == 5) a.t = read_tensor(r.nested(f, r.where() + ".t"));
    if (f.number == 7) r.floats(f, a.floats);
    if (f.number == 8) r.int64s(f, a.ints);
    if (f.number == 9) a.strings.push_back(r.text(f));
    if (f.number == 20) a.type = static_cast<int>(r.integer(f));
  }
  return a;
}

Node read_node(ProtoReader r) {
  Node n;
  ProtoField f;
  while (r.next(f)) {
    if (f.number == 1) n.inputs.push_back(r.text(f));
    if (f.number == 2) n.outputs.push_back(r.text(f));
    if (f.number == 3) n.name = r.text(f);
    if (f.number == 4) n.op_type = r.text(f);
    if (f.number == 5) {
      n.attributes.push_back(
          read_attribute(r.nested(f, r.where() + ".attribute[" + std::to_string(n.attributes.size()) + "]")));
    }
    if (f.number == 7) n.domain = r.text(f);
  }
  return n;
}

// TypeProto.tensor_type (1) -> elem_type (1), shape (2) -> dim (1) -> dim_value (1).
void read_type(ProtoReader r, ValueInfo& v) {
  ProtoField f;
  while (r.next(f)) {
    if (f.number != 1) continue;
    ProtoReader tt = r.nested(f, r.where() + ".tensor_type");
    ProtoField g;
    while (tt.next(g)) {
      if (g.number == 1) v.elem_type = static_cast<int>(tt.integer(g));
      if (g.number != 2) continue;
      v.has_shape = true;
      ProtoReader shape = tt.nested(g, tt.where() + ".shape");
      ProtoField d;
      while (shape.next(d)) {
        if (d.number != 1) continue;
        ProtoReader dim = shape.nested(d, shape.where() + ".dim[" + std::to_string(v.dims.size()) + "]");
        std::int64_t value = -1;
        ProtoField e;
        while (dim.next(e)) {
          if (e.number == 1) value = dim.integer(e);
        }
        v.dims.push_back(value);
      }
    }
  }
}

ValueInfo read_value_info(ProtoReader r) {
  ValueInfo v;
  ProtoField f;
  while (r.next(f)) {
    if (f.number == 1) v.name = r.text(f);
    if (f.number == 2) read_type(r.nested(f, r.where() + ".type"), v);
  }
  return v;
}

std::string indexed(const std::string& base, const char* field, std::size_t i) {
  return base + "." + field + "[" + std::to_string(i) + "]";
}

Graph read_graph(ProtoReader r) {
  Graph g;
  ProtoField f;
  while (r.next(f)) {
    if (f.number == 1) g.nodes.push_back(read_node(r.nested(f, indexed(r.where(), "node", g.nodes.size()))));
    if (f.number == 2) g.name = r.text(f);
    if (f.number == 5) {
      g.initializers.push_back(read_tensor(r.nested(f, indexed(r.where(), "initializer", g.initializers.size()))));
    }
    if (f.number == 11) g.inputs.push_back(read_value_info(r.nested(f, indexed(r.where(), "input", g.inputs.size()))));
    if (f.number == 12) {
      g.outputs.push_back(read_value_info(r.nested(f, indexed(r.where(), "output", g.outputs.size()))));
    }
  }
  return g;
}

std::pair<std::string, std::string> read_pair(ProtoReader r, int first, int second, std::int64_t* number) {
  std::pair<std::string, std::string> p;
  ProtoField f;
  while (r.next(f)) {
    if (f.number == first) p.first = r.text(f);
    if (f.number == second && number == nullptr) p.second = r.text(f);
    if (f.number == second && number != nullptr) *number = r.integer(f);
  }
  return p;
}

}  // namespace

Model parse_model(const std::string& bytes, const std::string& source) {
  Model m;
  ProtoReader r(bytes, 0, source, "");
  ProtoField f;
  bool has_graph = false;
  while (r.next(f)) {
    if (f.number == 1) m.ir_version = r.integer(f);
    if (f.number == 2) m.producer_name = r.text(f);
    if (f.number == 3) m.producer_version = r.text(f);
    if (f.number == 6) m.doc_string = r.text(f);
    if (f.number == 7) {
      m.graph = read_graph(r.nested(f, "graph"));
      has_graph = true;
    }
    if (f.number == 8) {
      std::int64_t version = 0;
      const std::string domain = read_pair(r.nested(f, "opset_import"), 1, 2, &version).first;
      m.opsets.emplace_back(domain, version);
    }
    if (f.number == 14) m.metadata.push_back(read_pair(r.nested(f, "metadata_props"), 1, 2, nullptr));
  }
  if (!has_graph || m.ir_version == 0) {
    throw InputError(source + ": not an ONNX model (" + (has_graph ? "no ir_version" : "no graph") + ", " +
                     std::to_string(bytes.size()) + " bytes)");
  }
  return m;
}

}  // namespace pinpoint::onnx
