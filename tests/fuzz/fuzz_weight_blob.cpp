// tests/fuzz/fuzz_weight_blob.cpp - fuzz target of the flight module's weight-blob
// validation (validate_blob through init(), flight/include/pinpoint/flight/weights.hpp):
// a blob in flash may be corrupt or built for another network, and init() is the only
// check before step() trusts it. The input is a patch of the shipped blob (a whole blob
// is 105-209 KB, too big for a corpus; the seeds here are patches, the blob comes from
// flight/generated/shipped_weights.hpp):
//   byte 0: bit 0 = fixed-point blob (else float), bit 1 = restamp the content hash
//           after patching (so that the checks behind the hash are reached), bit 2 = fly
//           two steps when init() accepts
//   then records [offset: 3 bytes LE, taken modulo the blob size][n: 1 byte][n bytes].
// Rejections (any InitStatus but kOk) are expected. Properties: init() agrees with
// validate_blob(); a blob init() accepts flies: step() returns a finite command with
// ||T|| <= Tmax and exactly one of inferred / hold / fallback.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "fuzz_check.hpp"
#include "generated/shipped_weights.hpp"
#include "pinpoint/flight/executive.hpp"

namespace fl = pinpoint::flight;

namespace {

struct Patch {
  std::size_t offset, n;
};

// Applies the records to blob (bytes), remembering the ranges to undo.
template <class Blob>
void apply(Blob& blob, const std::uint8_t* data, std::size_t size, std::vector<Patch>& undo) {
  auto* bytes = reinterpret_cast<std::uint8_t*>(&blob);
  std::size_t i = 1;
  while (i + 4 <= size) {
    const std::size_t off =
        (data[i] | (data[i + 1] << 8) | (static_cast<std::size_t>(data[i + 2]) << 16)) % sizeof(Blob);
    std::size_t n = data[i + 3];
    i += 4;
    n = n < size - i ? n : size - i;
    n = n < sizeof(Blob) - off ? n : sizeof(Blob) - off;
    std::memcpy(bytes + off, data + i, n);
    undo.push_back(Patch{off, n});
    i += n;
  }
}

template <class A>
void fly(fl::FlightGuidance<A>& g) {
  static fl::FlightCameraFrame frame;
  for (int i = 0; i < fl::kImagePixels; ++i) {
    frame.pixels[i] = static_cast<float>((i * 37) % 101) / 100.0f;
  }
  fl::reset(g);
  for (int k = 0; k < 2; ++k) {
    const fl::TimeUs t = fl::TimeUs{1000000} + k * fl::kGuidancePeriodUs;
    frame.t_us = t - 1000;
    const fl::FlightAltimeterSample alt{1500.0f - 10.0f * static_cast<float>(k), -20.0f, true};
    const fl::StepOutput o = fl::step(g, &frame, alt, t);
    double n2 = 0.0;
    for (float v : o.thrust_n) {
      FUZZ_CHECK(std::isfinite(v), "accepted blob: non-finite thrust command");
      n2 += double{v} * double{v};
    }
    FUZZ_CHECK(std::sqrt(n2) <= double{g.config.tmax_n} * (1.0 + 1e-6), "accepted blob: ||T|| above Tmax");
    const std::uint32_t kinds = o.status & (fl::kStatusInferred | fl::kStatusHold | fl::kStatusFallback);
    FUZZ_CHECK(kinds != 0 && (kinds & (kinds - 1)) == 0, "accepted blob: not exactly one output kind");
  }
}

template <class A>
void run(const typename A::Blob& base, const std::uint8_t* data, std::size_t size) {
  static typename A::Blob blob = base;  // static: 105-209 KB, not on the stack
  static fl::FlightGuidance<A> g;
  static std::vector<Patch> undo;
  undo.clear();
  apply(blob, data, size, undo);
  if ((data[0] & 2u) != 0) blob.content_hash = fl::blob_hash(blob);
  const fl::InitStatus st = fl::init(g, fl::FlightConfig{}, blob);
  FUZZ_CHECK(st == fl::validate_blob(blob), "init() disagrees with validate_blob()");
  FUZZ_CHECK((st == fl::InitStatus::kOk) == g.initialised, "initialised flag disagrees with init()");
  if (st == fl::InitStatus::kOk && (data[0] & 4u) != 0) fly(g);
  auto* bytes = reinterpret_cast<std::uint8_t*>(&blob);
  const auto* orig = reinterpret_cast<const std::uint8_t*>(&base);
  for (const Patch& p : undo) std::memcpy(bytes + p.offset, orig + p.offset, p.n);
  blob.content_hash = base.content_hash;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  if ((data[0] & 1u) != 0) {
    run<fl::ArithQ15>(fl::shipped::kWeightsQ15, data, size);
  } else {
    run<fl::ArithF32>(fl::shipped::kWeightsF32, data, size);
  }
  return 0;
}
