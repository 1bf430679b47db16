// The flight computer of the hardware-in-the-loop rig: the fixed-rate executive behind the
// framed link protocol (link.hpp), on standard input/output by default. Linked only
// against flight/ (no simulator code); hosted POSIX (Linux x86-64, aarch64).
//
//   flight_computer [--arith float|fixed] [--deadline-ms N] [--device PATH]
//                   [--tmax-n F] [--fallback-n F] [--period-us N] [--image-size N]
//                   [--assurance 0|1] [--monitor-* F ...] [--map FILE]
//
// The executive's configuration comes at start-up from the simulator's side (the rig
// derives it from the world's, docs/icd.md §11); unset values keep the flight
// module's defaults. It is checked before the first frame: an image size other than the
// compiled one, or a configuration init() refuses, ends the program with status 2.
//
// Loop: read bytes (poll with the deadline), decode frames, and answer every sensor frame
// with one command frame. Link faults (CRC, length, sequence) are counted and reported in
// the next command's link status; a sensor frame that does not arrive within the deadline
// makes the computer step without inputs (the executive's safe response) and send an
// unsolicited command flagged kLinkTimeout, so it keeps commanding whatever the link does.
// No heap: every buffer below is static and sized at compile time.
#include <fcntl.h>
#include <csignal>
#include <ctime>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "pinpoint/flight/executive.hpp"
#include "pinpoint/flight/link.hpp"
#include "generated/shipped_weights.hpp"

namespace fl = pinpoint::flight;
namespace lk = pinpoint::flight::link;

namespace {

fl::GuidanceF32 g_f32;
fl::GuidanceQ15 g_q15;
lk::Decoder g_decoder;
lk::SensorMsg g_sensor;
fl::FlightCameraFrame g_frame;
std::uint8_t g_payload[lk::kCommandPayloadBytes];
std::uint8_t g_out[lk::kHeaderBytes + lk::kCommandPayloadBytes + lk::kCrcBytes];
std::uint8_t g_in[4096];

struct Session {
  bool fixed = false;
  int in_fd = 0;
  int out_fd = 1;
  int deadline_ms = 2000;
  bool have_seq = false;
  std::uint32_t last_seq = 0;
  std::uint32_t tx_seq = 0;
  std::uint32_t link_status = 0;  // accumulated since the last command sent
  std::uint32_t seq_faults = 0;
  fl::TimeUs last_t_us = 0;
  const fl::TrnMapBlob* map = nullptr;  // --map: the monitor's navigation map
  fl::StepOutput last_output{{0.0f, 0.0f, 0.0f}, 0, {}, 0u};
  bool sensor_accepted = false;  // set by handle_frame: restarts the deadline
};

// Monotonic milliseconds (the deadline never follows the link's own time stamps).
std::int64_t now_ms() {
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000 + ts.tv_nsec / 1000000;
}

// t + dt without overflow at the int64 end (a link may stamp INT64_MAX).
fl::TimeUs add_saturating(fl::TimeUs t, fl::TimeUs dt) {
  return t > INT64_MAX - dt ? INT64_MAX : t + dt;
}

// Writes all n bytes, waiting at most write_timeout_ms in all for a reader that does not
// drain the link (the descriptor is non-blocking): false when the far end is gone or too
// slow, and the computer then stops instead of hanging.
int g_write_timeout_ms = 2000;
bool write_all(int fd, const std::uint8_t* p, std::size_t n) {
  const std::int64_t give_up = now_ms() + g_write_timeout_ms;
  for (std::size_t guard = 0; n > 0 && guard < 1000000; ++guard) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0 && errno == EINTR) {
      continue;
    }
    if (w < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
      const std::int64_t left = give_up - now_ms();
      pollfd q{fd, POLLOUT, 0};
      if (left <= 0 || ::poll(&q, 1, static_cast<int>(left)) <= 0) {
        (void)std::fprintf(
            stderr, "flight_computer: the link has not taken a command for %d ms: stopping\n",
            g_write_timeout_ms);
        return false;
      }
      continue;
    }
    if (w <= 0) {
      return false;  // EPIPE (SIGPIPE is ignored) and the like: the reader is gone
    }
    p += w;
    n -= static_cast<std::size_t>(w);
  }
  return n == 0;
}

fl::StepOutput run_step(const Session& s, const fl::FlightCameraFrame* frame,
                        const fl::FlightAltimeterSample& alt, fl::TimeUs t_us) {
  return s.fixed ? fl::step(g_q15, frame, alt, t_us) : fl::step(g_f32, frame, alt, t_us);
}

const fl::Telemetry& telemetry(const Session& s) {
  return s.fixed ? g_q15.telemetry : g_f32.telemetry;
}

bool send_command(Session& s, const fl::StepOutput& o, std::uint32_t ack_seq, fl::TimeUs t_us) {
  const fl::Telemetry& t = telemetry(s);
  lk::CommandMsg m{};
  for (int i = 0; i < 3; ++i) {
    m.thrust_n[i] = o.thrust_n[i];
  }
  m.status = o.status;
  m.link_status = s.link_status;
  m.ack_seq = ack_seq;
  m.steps = t.steps;
  m.inferences = t.inferences;
  m.holds = t.holds;
  m.fallbacks = t.fallbacks;
  m.crc_errors = g_decoder.crc_errors;
  m.seq_faults = s.seq_faults;
  m.assurance = o.assurance;
  lk::encode_command(m, g_payload);
  const lk::Header h{lk::MsgType::kCommand, 0, static_cast<std::uint16_t>(lk::kCommandPayloadBytes),
                     s.tx_seq++, t_us};
  const std::size_t n = lk::encode_frame(h, g_payload, g_out, sizeof g_out);
  s.link_status = 0;
  return n > 0 && write_all(s.out_fd, g_out, n);
}

// Returns false when the computer should exit (shutdown, or the link's far end closed).
bool handle_frame(Session& s) {
  const lk::Header& h = g_decoder.header;
  switch (h.type) {
    case lk::MsgType::kReset:
      if (s.fixed) {
        fl::reset(g_q15);
      } else {
        fl::reset(g_f32);
      }
      s.have_seq = true;
      s.last_seq = h.seq;
      s.last_t_us = h.t_us;
      s.last_output = fl::StepOutput{{0.0f, 0.0f, 0.0f}, 0, {}, 0u};
      s.sensor_accepted = true;
      // Acknowledge with a zero command so the far end knows the reset took.
      return send_command(s, s.last_output, h.seq, h.t_us);
    case lk::MsgType::kShutdown:
      return false;
    case lk::MsgType::kSensor: {
      if (s.have_seq && h.seq == s.last_seq) {
        // A repeated frame: answer it again with the command already computed, no new step.
        s.link_status |= lk::kLinkSeqDuplicate;
        ++s.seq_faults;
        return send_command(s, s.last_output, h.seq, h.t_us);
      }
      if (s.have_seq && static_cast<std::int32_t>(h.seq - s.last_seq) < 0) {
        s.link_status |= lk::kLinkSeqOutOfOrder;  // stale: discard, keep the newer state
        ++s.seq_faults;
        return true;
      }
      if (s.have_seq && h.seq != s.last_seq + 1) {
        s.link_status |= lk::kLinkSeqGap;
        ++s.seq_faults;
      }
      s.have_seq = true;
      s.last_seq = h.seq;
      if (!lk::decode_sensor(g_decoder.payload, h.length, &g_sensor)) {
        s.link_status |= lk::kLinkBadPayload;
        const fl::FlightAltimeterSample none{0.0f, 0.0f, false};
        s.last_output = run_step(s, nullptr, none, h.t_us);
      } else {
        fl::FlightAltimeterSample alt{};
        const fl::FlightCameraFrame* frame = lk::step_inputs(g_sensor, g_frame, alt);
        s.last_output = run_step(s, frame, alt, h.t_us);
      }
      s.last_t_us = h.t_us;
      s.sensor_accepted = true;
      return send_command(s, s.last_output, h.seq, h.t_us);
    }
    case lk::MsgType::kCommand:
    default:
      s.link_status |= lk::kLinkBadPayload;  // not a message the computer takes
      return true;
  }
}

bool process(Session& s, lk::DecodeResult r) {
  // Bounded: each iteration either reports a frame or drops at least one buffered byte.
  for (std::size_t guard = 0; guard <= lk::kMaxFrameBytes; ++guard) {
    switch (r) {
      case lk::DecodeResult::kNeedMore:
        return true;
      case lk::DecodeResult::kFrame:
        if (!handle_frame(s)) {
          return false;
        }
        break;
      case lk::DecodeResult::kCrcError:
        s.link_status |= lk::kLinkCrcError;
        break;
      case lk::DecodeResult::kBadLength:
        s.link_status |= lk::kLinkBadLength;
        break;
    }
    r = lk::decoder_drain(g_decoder);
  }
  return true;
}

int usage() {
  (void)std::fprintf(
      stderr,
      "usage: flight_computer [--arith float|fixed] [--deadline-ms N] [--device PATH]\n"
      "                       [--tmax-n F] [--fallback-n F] [--period-us N] [--image-size N]\n"
      "                       [--assurance 0|1] [--monitor-mass-kg F] [--monitor-ve-mps F]\n"
      "                       [--monitor-gravity F] [--monitor-target-height-m F]\n"
      "                       [--monitor-target-vz F] [--monitor-dry-mass-kg F]\n"
      "                       [--monitor-glide-tan F] [--monitor-glide-min-z-m F]\n"
      "                       [--monitor-prior-*, --monitor-fix-gate,\n"
      "                        --monitor-camera-k, --monitor-search-sigmas, --monitor-min-peak,\n"
      "                        --monitor-min-contrast, --monitor-fix-sigma-scale F,\n"
      "                        --monitor-fix-sigma-floor-px F] [--map FILE]\n");
  return 2;
}

// A whole-string number, or false.
bool parse_float(const char* s, float* out) {
  char* end = nullptr;
  *out = std::strtof(s, &end);
  return end != s && *end == '\0';
}
bool parse_int(const char* s, long long* out) {
  char* end = nullptr;
  *out = std::strtoll(s, &end, 10);
  return end != s && *end == '\0';
}

}  // namespace

// The loop: the deadline runs from the last accepted sensor frame (or reset), not from
// the last byte, so a link that drips noise or repeats stale frames still gets the
// timeout's safe command on time.
int serve(Session& s, const fl::FlightConfig& config) {
  std::int64_t deadline = now_ms() + s.deadline_ms;
  for (;;) {
    const std::int64_t left = deadline - now_ms();
    if (left <= 0) {
      // Deadline: no sensor frame. Step without inputs (safe response) and say so.
      s.link_status |= lk::kLinkTimeout;
      const fl::FlightAltimeterSample none{0.0f, 0.0f, false};
      s.last_t_us = add_saturating(s.last_t_us, config.period_us);
      s.last_output = run_step(s, nullptr, none, s.last_t_us);
      if (!send_command(s, s.last_output, s.last_seq, s.last_t_us)) {
        return 0;  // far end gone
      }
      deadline = now_ms() + s.deadline_ms;
      continue;
    }
    pollfd p{s.in_fd, POLLIN, 0};
    const int ready = ::poll(&p, 1, static_cast<int>(left));
    if (ready <= 0) {
      continue;  // EINTR, or the deadline (handled above)
    }
    const ssize_t n = ::read(s.in_fd, g_in, sizeof g_in);
    if (n < 0 && (errno == EINTR || errno == EAGAIN || errno == EWOULDBLOCK)) {
      continue;
    }
    if (n <= 0) {
      return 0;  // end of stream: the simulator closed the link
    }
    for (ssize_t i = 0; i < n; ++i) {
      s.sensor_accepted = false;
      if (!process(s, lk::decoder_push(g_decoder, g_in[i]))) {
        return 0;
      }
      if (s.sensor_accepted) {
        deadline = now_ms() + s.deadline_ms;
      }
    }
  }
}

// Opens the rig's serial line or pseudo-terminal: raw bytes, no echo, no line editing.
// Returns 0, or the exit status after saying why.
int open_device(const char* path, Session& s) {
  const int fd = ::open(path, O_RDWR | O_NOCTTY);
  if (fd < 0) {
    (void)std::fprintf(stderr, "flight_computer: cannot open %s: %s\n", path, std::strerror(errno));
    return 2;
  }
  termios t{};
  if (::isatty(fd) != 0 && ::tcgetattr(fd, &t) == 0) {
    ::cfmakeraw(&t);
    if (::tcsetattr(fd, TCSANOW, &t) != 0) {
      (void)std::fprintf(stderr, "flight_computer: cannot set %s to raw mode: %s\n", path,
                         std::strerror(errno));
      return 2;
    }
  }
  s.in_fd = fd;
  s.out_fd = fd;
  return 0;
}

bool parse_arith(const char* a, bool* fixed) {
  *fixed = std::strcmp(a, "fixed") == 0;
  return *fixed || std::strcmp(a, "float") == 0;
}

// A whole-string positive int (the deadline in milliseconds).
bool parse_positive_int(const char* a, int* out) {
  long long v = 0;
  if (!parse_int(a, &v) || v <= 0 || v > INT32_MAX) {
    return false;
  }
  *out = static_cast<int>(v);
  return true;
}

// The runtime monitor's options (docs/icd.md §12): on/off and the vehicle model.
bool parse_monitor_option(const char* opt, const char* val, fl::MonitorConfig& m) {
  if (std::strcmp(opt, "--assurance") == 0) {
    m.enabled = std::strcmp(val, "1") == 0;
    return m.enabled || std::strcmp(val, "0") == 0;
  }
  struct Field {
    const char* name;
    float* value;
  };
  const Field fields[] = {{"--monitor-mass-kg", &m.wet_mass_kg},
                          {"--monitor-ve-mps", &m.exhaust_velocity_mps},
                          {"--monitor-gravity", &m.gravity_mps2},
                          {"--monitor-target-height-m", &m.target_height_m},
                          {"--monitor-target-vz", &m.target_vz_mps},
                          {"--monitor-dry-mass-kg", &m.dry_mass_kg},
                          {"--monitor-glide-tan", &m.glide_tan},
                          {"--monitor-glide-min-z-m", &m.glide_min_z_m},
                          {"--monitor-prior-x-m", &m.prior_r_m[0]},
                          {"--monitor-prior-y-m", &m.prior_r_m[1]},
                          {"--monitor-prior-z-m", &m.prior_r_m[2]},
                          {"--monitor-prior-x-sigma-m", &m.prior_r_sigma_m[0]},
                          {"--monitor-prior-y-sigma-m", &m.prior_r_sigma_m[1]},
                          {"--monitor-prior-z-sigma-m", &m.prior_r_sigma_m[2]},
                          {"--monitor-prior-vx-mps", &m.prior_v_mps[0]},
                          {"--monitor-prior-vy-mps", &m.prior_v_mps[1]},
                          {"--monitor-prior-vz-mps", &m.prior_v_mps[2]},
                          {"--monitor-prior-vx-sigma-mps", &m.prior_v_sigma_mps[0]},
                          {"--monitor-prior-vy-sigma-mps", &m.prior_v_sigma_mps[1]},
                          {"--monitor-prior-vz-sigma-mps", &m.prior_v_sigma_mps[2]},
                          {"--monitor-fix-gate", &m.fix_gate_chi2},
                          {"--monitor-camera-k", &m.trn.camera_k},
                          {"--monitor-search-sigmas", &m.trn.search_sigmas},
                          {"--monitor-min-peak", &m.trn.min_peak},
                          {"--monitor-min-contrast", &m.trn.min_contrast},
                          {"--monitor-fix-sigma-scale", &m.trn.fix_sigma_scale},
                          {"--monitor-fix-sigma-floor-px", &m.trn.fix_sigma_floor_px}};
  for (const Field& f : fields) {
    if (std::strcmp(opt, f.name) == 0) {
      return parse_float(val, f.value);
    }
  }
  return false;
}

// The terrain-relative navigation map (`pinpoint map --out FILE`: the blob's raw bytes),
// read once into static memory; init() validates it. Returns 0, or the exit status.
fl::TrnMapBlob g_map;
int load_map(const char* path, Session& s) {
  std::FILE* f = std::fopen(path, "rb");
  if (f == nullptr) {
    (void)std::fprintf(stderr, "flight_computer: --map %s: %s\n", path, std::strerror(errno));
    return 2;
  }
  const std::size_t n = std::fread(&g_map, 1, sizeof g_map, f);
  const bool longer = std::fgetc(f) != EOF;
  (void)std::fclose(f);
  if (n != sizeof g_map || longer) {
    (void)std::fprintf(stderr,
                       "flight_computer: --map %s: not a map blob (%zu%s bytes, a blob has %zu)\n",
                       path, n, longer ? "+" : "", sizeof g_map);
    return 2;
  }
  s.map = &g_map;
  return 0;
}

// One option and its value. Returns 0, or the exit status (after the usage or the reason).
int parse_option(const char* opt, const char* val, Session& s, fl::FlightConfig& config,
                 long long& image_size) {
  bool ok = false;
  if (std::strcmp(opt, "--arith") == 0) {
    ok = parse_arith(val, &s.fixed);
  } else if (std::strcmp(opt, "--deadline-ms") == 0) {
    ok = parse_positive_int(val, &s.deadline_ms);
  } else if (std::strcmp(opt, "--tmax-n") == 0) {
    ok = parse_float(val, &config.tmax_n);
  } else if (std::strcmp(opt, "--fallback-n") == 0) {
    ok = parse_float(val, &config.fallback_thrust_up_n);
  } else if (std::strcmp(opt, "--period-us") == 0) {
    long long v = 0;
    ok = parse_int(val, &v);
    config.period_us = v;
  } else if (std::strcmp(opt, "--image-size") == 0) {
    ok = parse_int(val, &image_size);
  } else if (std::strncmp(opt, "--monitor-", 10) == 0 || std::strcmp(opt, "--assurance") == 0) {
    ok = parse_monitor_option(opt, val, config.monitor);
  } else if (std::strcmp(opt, "--device") == 0) {
    return open_device(val, s);
  } else if (std::strcmp(opt, "--map") == 0) {
    return load_map(val, s);
  }
  return ok ? 0 : usage();
}

// The configuration checks before the first frame. Returns 0, or the exit status.
int check_config(const fl::FlightConfig& config, long long image_size) {
  if (image_size != fl::kImageSize) {
    (void)std::fprintf(stderr,
                       "flight_computer: --image-size %lld: this build takes %d x %d frames\n",
                       image_size, fl::kImageSize, fl::kImageSize);
    return 2;
  }
  if (!fl::config_valid(config)) {
    (void)std::fprintf(
        stderr,
        "flight_computer: configuration refused (tmax %g N, fallback %g N, period %lld us; this "
        "build "
        "flies a %lld us period with 0 <= fallback <= tmax, and a valid monitor model)\n",
        static_cast<double>(config.tmax_n), static_cast<double>(config.fallback_thrust_up_n),
        static_cast<long long>(config.period_us), static_cast<long long>(fl::kGuidancePeriodUs));
    return 2;
  }
  return 0;
}

// A dead reader must not kill the computer by a signal, nor a full pipe block it.
// Returns 0, or the exit status after saying why.
int setup_link(Session& s) {
  lk::decoder_reset(g_decoder);
  if (std::signal(SIGPIPE, SIG_IGN) == SIG_ERR) {
    (void)std::fprintf(stderr, "flight_computer: cannot ignore SIGPIPE\n");
    return 2;
  }
  g_write_timeout_ms = s.deadline_ms;
  const int flags = ::fcntl(s.out_fd, F_GETFL);
  if (flags < 0 || ::fcntl(s.out_fd, F_SETFL, flags | O_NONBLOCK) < 0) {
    (void)std::fprintf(stderr, "flight_computer: cannot make the link non-blocking: %s\n",
                       std::strerror(errno));
    return 2;
  }
  return 0;
}

int main(int argc, char** argv) {
  Session s;
  fl::FlightConfig config;
  long long image_size = fl::kImageSize;
  for (int i = 1; i < argc; i += 2) {
    if (i + 1 >= argc) {
      return usage();  // every option takes a value
    }
    const int rc = parse_option(argv[i], argv[i + 1], s, config, image_size);
    if (rc != 0) {
      return rc;
    }
  }
  const int rc = check_config(config, image_size);
  if (rc != 0) {
    return rc;
  }
  const fl::InitStatus st =
      s.fixed ? fl::init(g_q15, config, pinpoint::flight::shipped::kWeightsQ15, s.map)
              : fl::init(g_f32, config, pinpoint::flight::shipped::kWeightsF32, s.map);
  if (st != fl::InitStatus::kOk) {
    (void)std::fprintf(stderr, "flight_computer: weight table rejected (init status %u: %s)\n",
                       static_cast<unsigned>(st), fl::to_string(st));
    return 3;
  }
  const int link_rc = setup_link(s);
  return link_rc != 0 ? link_rc : serve(s, config);
}
