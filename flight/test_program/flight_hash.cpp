// flight_hash: the plain (no gtest, no heap, no stdio in the logic) test program that
// runs the guidance executive over a fixed 600-step input sequence, in float and in
// fixed point, and prints one FNV-1a 64 hash of all outputs (thrust bits, status words,
// telemetry) per arithmetic. Built for the host, aarch64 (run under qemu-aarch64) and the
// Cortex-M7 image (run on qemu-system-arm -machine mps2-an500 with semihosting); ctest
// compares the lines bit for bit.
//
// Usage: flight_hash -> "flight_hash f32 <hash> q15 <hash> f32mon <hash> q15mon <hash> steps 600"
//          (the *mon runs with the runtime monitor on: monitor.hpp, its navigator on a
//          synthetic terrain-relative navigation map, tests, latch and fallback, which the
//          sequence trips)
//        flight_hash count f32|q15|f32mon|q15mon N -> runs N steps of one of them only
//          (for counting instructions per step: count(N) - count(0); the *mon counts with
//          the fallback latched from step 3)
//        flight_hash count trn N  -> N calls of the map matcher at its costliest
//        flight_hash sizes           -> RAM (state + scratch), weight and map bytes.
//
// The sequence: a descent from 3300 m (altimeter), images of an integer hash texture
// drifting with the step, an episode reset at step 300 and injected faults (NaN and
// out-of-range altimeter, a missing, repeated, blank and saturated frame, an off-rate
// call, a repeated time stamp, a sun direction out of range), so that the fault paths are
// in the hash too; the frames' sun direction drifts, so the network's context does too.
#include <cstdint>
#include <cstring>

#include "pinpoint/flight/executive.hpp"
#include "platform.hpp"
#include "generated/random_seed1.hpp"
#include "generated/trn_map_default.hpp"

namespace {

namespace fl = pinpoint::flight;
namespace gen = pinpoint::flight::generated::random_seed1;
namespace gen_map = pinpoint::flight::generated::trn_map_default;

static_assert(gen::kFormatVersion == fl::kWeightFormatVersion, "weight header version");
static_assert(fl::same_shape(gen::kShape, fl::kShape), "weight header shape");

constexpr int kSteps = 600;

std::uint32_t mix32(std::uint32_t x) {
  x ^= x >> 16;
  x *= 0x7feb352dU;
  x ^= x >> 15;
  x *= 0x846ca68bU;
  x ^= x >> 16;
  return x;
}

class Hash {
 public:
  void add_u32(std::uint32_t v) {
    for (int i = 0; i < 4; ++i) {
      h_ ^= (v >> (8 * i)) & 0xFFu;
      h_ *= 0x100000001b3ULL;
    }
  }
  void add_f32(float v) {
    std::uint32_t u = 0;
    std::memcpy(&u, &v, sizeof u);
    add_u32(u);
  }
  [[nodiscard]] std::uint64_t value() const { return h_; }

 private:
  std::uint64_t h_ = 0xcbf29ce484222325ULL;
};

struct Inputs {
  fl::FlightCameraFrame frame;
  fl::FlightAltimeterSample alt;
  fl::TimeUs t_us;
  bool frame_present;
  bool reset_before;
};

// The frame of step k: a blocky texture that drifts one pixel every three steps, plus
// per-step fine noise.
void make_pixels(int k, float* pixels) {
  const int shift = k / 3;
  for (int y = 0; y < fl::kImageSize; ++y) {
    for (int x = 0; x < fl::kImageSize; ++x) {
      const std::uint32_t cell =
          mix32(static_cast<std::uint32_t>(((y + shift) / 2) * 977 + ((x + shift) / 2) * 131));
      const std::uint32_t fine = mix32(static_cast<std::uint32_t>(k * 65537 + y * 16 + x));
      const std::uint32_t v = (cell >> 9) + (fine >> 12);  // < 2^23 + 2^20
      pixels[y * fl::kImageSize + x] = static_cast<float>(v) * (1.0f / 9437184.0f);  // [0, 1)
    }
  }
}

// The faults injected at chosen steps: bad altimeter samples, a missing, stale, blank,
// saturated or off-rate frame, a sun direction out of range.
void inject_fault(int k, Inputs& in) {
  switch (k) {
    case 50: {
      std::uint32_t nan_bits = 0x7FC00000u;
      std::memcpy(&in.alt.altitude_m, &nan_bits, sizeof nan_bits);
      break;
    }
    case 51:
      in.alt.vertical_velocity_mps = 900.0f;
      break;
    case 52:
      in.alt.valid = false;
      break;
    case 100:
      in.frame_present = false;
      break;
    case 150:
      in.frame.t_us = in.t_us - 200000 - 15000;
      break;  // the previous frame's
    case 200:
      for (float& p : in.frame.pixels) {
        p = 0.25f;  // blank
      }
      break;
    case 201:
      for (float& p : in.frame.pixels) {
        p = 1.0f;  // saturated
      }
      break;
    case 250:
      in.t_us += 60000;
      in.frame.t_us += 60000;
      break;  // off rate
    case 260:
      in.frame.sun_dir[2] = 1.5f;
      break;  // a sun direction out of range
    default:
      break;
  }
}

// The input of step k (deterministic, integer-derived; floats from exact operations).
void make_inputs(int k, Inputs& in) {
  in.t_us = static_cast<fl::TimeUs>(k) * 200000;
  in.frame.t_us = in.t_us - 15000;
  in.frame_present = true;
  in.reset_before = (k == 300);
  make_pixels(k, in.frame.pixels);
  // The sun drifts in azimuth over the run (exact dyadic values within [-1, 1]).
  in.frame.sun_dir[0] = 0.5f - 0.0009765625f * static_cast<float>(k % 512);
  in.frame.sun_dir[1] = -0.25f + 0.0009765625f * static_cast<float>(k % 256);
  in.frame.sun_dir[2] = 0.75f;
  in.alt.altitude_m = 3300.0f - 5.5f * static_cast<float>(k);
  in.alt.vertical_velocity_mps = -27.5f + 0.03125f * static_cast<float>(k);
  in.alt.valid = true;
  inject_fault(k, in);
  if (k >= 400 && k < 410) {
    in.frame_present = false;  // a long outage: hold, then fallback
  }
}

// The monitored runs navigate on the default world's map (`pinpoint map`), a generated
// header like the weights: the cross targets compile it and hash what the matcher does.
const fl::TrnMapBlob& g_map = gen_map::kMap;

// The frame a nadir camera at (cx, cy) with ground pixel s [m] sees of the map's finest
// level (nearest pixel): a frame the matcher locates, for counting its costliest path.
void map_frame(float cx, float cy, float s, float* pixels) {
  const fl::TrnMapLevel& lv = g_map.level[0];
  const float half = 0.5f * static_cast<float>(fl::kImageSize);
  for (int r = 0; r < fl::kImageSize; ++r) {
    for (int c = 0; c < fl::kImageSize; ++c) {
      const float x = cx + (static_cast<float>(c) + 0.5f - half) * s;
      const float y = cy + (half - static_cast<float>(r) - 0.5f) * s;
      const auto q = static_cast<std::uint32_t>((x - lv.x0_m) / lv.res_m);
      const auto p = static_cast<std::uint32_t>((y - lv.y0_m) / lv.res_m);
      pixels[r * fl::kImageSize + c] =
          static_cast<float>(g_map.radiance[lv.offset + p * lv.cols + q]) * (1.0f / 255.0f);
    }
  }
}

// n calls of the matcher at its costliest: a 32-pixel template (the camera 730 m up,
// 32 m frame pixels on the 16 m level) over a window of +-4 pixels (a 15 m sigma: the
// widest search kTrnMaxCorrelation lets a 32-pixel template have), on a frame of the map
// itself (so the peak is refined); the fixes hashed.
std::uint64_t run_trn(int n) {
  static fl::TrnScratch scratch;
  static float pixels[fl::kImagePixels];
  Hash h;
  const fl::TrnConfig c;
  const float cam_z = fl::trn_ground_z(g_map, 3, 100.0f, -50.0f) + 730.0f;
  map_frame(100.0f, -50.0f, 0.72f * 730.0f / static_cast<float>(fl::kImageSize), pixels);
  for (int k = 0; k < n; ++k) {
    const fl::TrnFix f =
        fl::trn_locate(g_map, c, pixels, 110.0f, -60.0f, 225.0f, 225.0f, cam_z, scratch);
    h.add_u32(f.reason);
    h.add_u32(static_cast<std::uint32_t>(f.level));
    h.add_f32(f.x_m);
    h.add_f32(f.y_m);
    h.add_f32(f.cov_xx);
  }
  return h.value();
}

// The monitor: off, on (the sequence trips its consistency test at step 56, and at 52
// after the reset; its navigator fuses 19 and 90 fixes on the default world's map), or on
// with a hair trigger (latched from step 3, without the map: for counting the fallback's
// steps in a short run; the matcher's cost is counted on its own, run_trn).
enum class Monitor { kOff, kOn, kLatchAtOnce };

template <class A>
std::uint64_t run(const typename A::Blob& weights, int steps, Monitor monitor) {
  static fl::FlightGuidance<A> g;
  static Inputs in;
  Hash h;
  fl::FlightConfig cfg;
  cfg.monitor.enabled = monitor != Monitor::kOff;
  cfg.monitor.target_height_m = 0.0f;  // the sequence's altitude is the height above the target
  if (monitor == Monitor::kLatchAtOnce) {
    cfg.monitor.settle_steps = 0u;
    cfg.monitor.chi2_limit = 1.0e-30f;
    // The fallback at its costliest: a one-step probe at any height that always finds a
    // cap (the sequence never delivers full thrust), so from the step after it the
    // capped time to go scans its whole grid (checked after the run).
    cfg.monitor.fallback_probe_steps = 1u;
    cfg.monitor.fallback_probe_min_z_m = -1.0e30f;
    cfg.monitor.fallback_reveal_share = 1.0f;
  }
  // Every accepted frame is matched (a low peak threshold: the sequence's frames are not
  // views of the map).
  cfg.monitor.trn.min_peak = 0.05f;
  const fl::TrnMapBlob* map = monitor == Monitor::kOn ? &g_map : nullptr;
  if (fl::init(g, cfg, weights, map) != fl::InitStatus::kOk) {
    pinpoint::flight::platform::write("flight_hash: init failed\n");
    pinpoint::flight::platform::exit(2);
  }
  for (int k = 0; k < steps; ++k) {
    make_inputs(k, in);
    if (in.reset_before) {
      fl::reset(g);
    }
    const fl::StepOutput out = fl::step(g, in.frame_present ? &in.frame : nullptr, in.alt, in.t_us);
    for (float t : out.thrust_n) {
      h.add_f32(t);
    }
    h.add_u32(out.status);
    h.add_u32(out.assurance);
  }
  if (monitor == Monitor::kLatchAtOnce && steps > 4 && !(g.monitor.fallback_cap_n > 0.0f)) {
    pinpoint::flight::platform::write("flight_hash: the count did not fly the capped fallback\n");
    pinpoint::flight::platform::exit(2);
  }
  const fl::Telemetry& tm = g.telemetry;
  h.add_u32(tm.steps);
  h.add_u32(tm.inferences);
  h.add_u32(tm.saturations);
  h.add_u32(tm.holds);
  h.add_u32(tm.fallbacks);
  for (std::uint32_t c : tm.fault_counts) {
    h.add_u32(c);
  }
  return h.value();
}

void hex64(std::uint64_t v, char* out) {
  const char* digits = "0123456789abcdef";
  for (int i = 0; i < 16; ++i) {
    out[i] = digits[(v >> (60 - 4 * i)) & 0xFu];
  }
  out[16] = '\0';
}

void write_number(const char* label, unsigned long v) {
  char buf[24];
  int n = 0;
  char rev[24];
  do {
    rev[n++] = static_cast<char>('0' + v % 10);
    v /= 10;
  } while (v != 0 && n < 20);
  for (int i = 0; i < n; ++i) {
    buf[i] = rev[n - 1 - i];
  }
  buf[n] = '\0';
  pinpoint::flight::platform::write(label);
  pinpoint::flight::platform::write(buf);
  pinpoint::flight::platform::write("\n");
}

int parse_int(const char* s) {
  int v = 0;
  for (int i = 0; i < 9 && s[i] != '\0'; ++i) {
    if (s[i] < '0' || s[i] > '9') {
      return -1;
    }
    v = v * 10 + (s[i] - '0');
  }
  return v;
}

}  // namespace

int flight_hash_main(int argc, char** argv) {
  char a[17];
  if (argc == 2 && std::strcmp(argv[1], "sizes") == 0) {
    write_number("ram_bytes_f32 ", sizeof(fl::GuidanceF32));
    write_number("ram_bytes_q15 ", sizeof(fl::GuidanceQ15));
    write_number("int16_weight_bytes ", fl::kWeightCount * sizeof(std::int16_t));
    write_number("int32_bias_bytes ", fl::kBiasCount * sizeof(std::int32_t));
    write_number("q15_blob_bytes ", sizeof(fl::WeightBlobQ15));
    write_number("f32_blob_bytes ", sizeof(fl::WeightBlobF32));
    write_number("trn_map_bytes ", sizeof(fl::TrnMapBlob));
    write_number("trn_scratch_bytes ", sizeof(fl::TrnScratch));
    return 0;
  }
  if (argc == 4 && std::strcmp(argv[1], "count") == 0 && std::strcmp(argv[2], "trn") == 0) {
    hex64(run_trn(parse_int(argv[3])), a);
    pinpoint::flight::platform::write(a);
    pinpoint::flight::platform::write("\n");
    return 0;
  }
  if (argc == 4 && std::strcmp(argv[1], "count") == 0) {
    const int n = parse_int(argv[3]);
    const bool fixed = std::strncmp(argv[2], "q15", 3) == 0;
    // f32mon / q15mon: with the monitor latched from step 3, the fallback flying beside the
    // network (the costliest step).
    const Monitor mon = std::strlen(argv[2]) == 6 && std::strcmp(argv[2] + 3, "mon") == 0
                            ? Monitor::kLatchAtOnce
                            : Monitor::kOff;
    const std::uint64_t v = fixed ? run<fl::ArithQ15>(gen::kWeightsQ15, n, mon)
                                  : run<fl::ArithF32>(gen::kWeightsF32, n, mon);
    hex64(v, a);
    pinpoint::flight::platform::write(a);
    pinpoint::flight::platform::write("\n");
    return 0;
  }
  const char* labels[4] = {"flight_hash f32 ", " q15 ", " f32mon ", " q15mon "};
  for (int i = 0; i < 4; ++i) {
    const Monitor mon = i >= 2 ? Monitor::kOn : Monitor::kOff;
    hex64(i % 2 == 0 ? run<fl::ArithF32>(gen::kWeightsF32, kSteps, mon)
                     : run<fl::ArithQ15>(gen::kWeightsQ15, kSteps, mon),
          a);
    pinpoint::flight::platform::write(labels[i]);
    pinpoint::flight::platform::write(a);
  }
  pinpoint::flight::platform::write(" steps 600\n");
  return 0;
}

int main(int argc, char** argv) { return flight_hash_main(argc, argv); }
