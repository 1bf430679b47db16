// Writes the damaged inputs of the command-line tests (tests/test_cli.cmake) at test
// time, from a checkpoint and a weight blob of the tests' own tiny training run:
//   make_bad_inputs OUTDIR CHECKPOINT BLOB
// flipped.bin (one byte of a checkpoint flipped), nan.bin (a NaN parameter, valid
// checksum), hugecount.bin (an array count of 2^62), blob_flipped.blob (one weight byte
// of the blob flipped), binary_header.csv (a 50 MB line of binary bytes).
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>

#include "ground/train/checkpoint.hpp"
#include "ground/train/serial.hpp"
#include "corpus_files.hpp"

namespace {
std::string read(const std::string& p) { return corpus_files::read(p); }
void write(const std::string& p, const std::string& b) { corpus_files::write("make_bad_inputs", p, b); }
}  // namespace

int main(int argc, char** argv) {
  using namespace pinpoint::train;
  if (argc != 4) {
    std::fprintf(stderr, "usage: make_bad_inputs OUTDIR CHECKPOINT BLOB\n");
    return 1;
  }
  const std::string dir = argv[1];
  const std::string ck_bytes = read(argv[2]);
  std::string b = ck_bytes;
  b[b.size() / 2] = static_cast<char>(b[b.size() / 2] ^ 0x01);
  write(dir + "/flipped.bin", b);
  Checkpoint ck = parse_checkpoint(ck_bytes, argv[2]);
  ck.params[0] = std::numeric_limits<float>::quiet_NaN();
  write(dir + "/nan.bin", serialise_checkpoint(ck));
  ByteWriter w;
  w.str("PINPOINT-TRAIN-CHECKPOINT");
  w.u64(kCheckpointVersion);
  w.str(ck.mode), w.str(ck.config_toml), w.str(ck.train_toml);
  w.u64(ck.seed), w.i64(0), w.i64(0), w.i64(0), w.f64(0.0), w.u64(0);
  w.u64(std::uint64_t{1} << 62);  // the parameter count: n * 4 wraps to 0
  write(dir + "/hugecount.bin", w.bytes());
  std::string blob = read(argv[3]);
  blob[blob.size() / 2] = static_cast<char>(blob[blob.size() / 2] ^ 0x01);
  write(dir + "/blob_flipped.blob", blob);
  std::string line(50u * 1000u * 1000u, '\0');
  std::uint64_t s = 0x9E3779B97F4A7C15ULL;
  for (char& c : line) {
    s ^= s << 13, s ^= s >> 7, s ^= s << 17;
    c = static_cast<char>(s % 255 == '\n' ? 0 : s % 255);
  }
  write(dir + "/binary_header.csv", line + "\n0,1,2,3\n");
  return 0;
}
