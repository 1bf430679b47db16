// Writes the damaged ONNX graphs of the command-line tests (tests/test_cli.cmake) at test
// time, from the graph `pinpoint export --onnx` wrote of the tests' own tiny run:
//   make_bad_onnx OUTDIR GOOD.onnx
// truncated.onnx (cut in half), relu.onnx (conv2's Tanh replaced by Relu),
// missing_init.onnx (fc2.bias removed), wrong_shape.onnx (conv1.weight 4x1x5x5),
// no_frame_norm.onnx (the metadata entry saying which frame normalisation the input has had
// removed), lbr0.onnx (the GRU's linear_before_reset 0).
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>

#include "ground/onnx/onnx_model.hpp"
#include "ground/onnx/policy_graph.hpp"
#include "corpus_files.hpp"

namespace {
using pinpoint::onnx::Model;

std::string read(const std::string& p) { return corpus_files::read(p); }
void write(const std::string& p, const std::string& b) { corpus_files::write("make_bad_onnx", p, b); }

template <class Edit>
void variant(const std::string& path, const Model& good, Edit edit) {
  Model m = good;
  edit(m);
  write(path, pinpoint::onnx::serialise_model(m));
}
}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: make_bad_onnx OUTDIR GOOD.onnx\n");
    return 1;
  }
  const std::string dir = argv[1];
  const std::string bytes = read(argv[2]);
  write(dir + "/truncated.onnx", bytes.substr(0, bytes.size() / 2));
  const Model good = pinpoint::onnx::parse_model(bytes, argv[2]);
  variant(dir + "/relu.onnx", good, [](Model& m) {
    for (auto& n : m.graph.nodes) n.op_type = n.name == "conv2.tanh" ? "Relu" : n.op_type;
  });
  variant(dir + "/missing_init.onnx", good, [](Model& m) {
    auto& in = m.graph.initializers;
    for (auto it = in.begin(); it != in.end(); ++it) {
      if (it->name == "fc2.bias") {
        in.erase(it);
        break;
      }
    }
  });
  variant(dir + "/wrong_shape.onnx", good, [](Model& m) {
    for (auto& t : m.graph.initializers) {
      if (t.name != "conv1.weight") continue;
      t.dims = {4, 1, 5, 5};
      t.floats.assign(100, 0.01f);
    }
  });
  variant(dir + "/no_frame_norm.onnx", good, [](Model& m) {
    auto& md = m.metadata;
    for (auto it = md.begin(); it != md.end(); ++it) {
      if (it->first == pinpoint::onnx::kFrameNormKey) {
        md.erase(it);
        break;
      }
    }
  });
  variant(dir + "/lbr0.onnx", good, [](Model& m) {
    for (auto& n : m.graph.nodes) {
      for (auto& a : n.attributes) a.i = n.op_type == "GRU" && a.name == "linear_before_reset" ? 0 : a.i;
    }
  });
  return 0;
}
