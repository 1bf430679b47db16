// Reading and writing whole files for the generators of bad-input corpora
// (make_bad_inputs, make_bad_onnx): a generator that cannot write its corpus stops at once
// with the path, so a test never runs on a half-written set.
#pragma once
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>

namespace corpus_files {

inline std::string read(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

inline void write(const char* program, const std::string& p, const std::string& b) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << b;
  if (!out) {
    std::fprintf(stderr, "%s: cannot write %s\n", program, p.c_str());
    std::exit(1);
  }
}

}  // namespace corpus_files
