// pinpoint/flight/link.hpp - the framed byte-stream protocol between the simulator and
// the flight computer (docs/icd.md, "Link protocol").
//
// Frame on the wire (all integers little-endian, floats IEEE-754 binary32 little-endian):
//   offset  size  field
//   0       4     sync word 0x1ACFFC1D (the CCSDS attached sync marker)
//   4       1     message type (MsgType)
//   5       1     flags (0; reserved)
//   6       2     payload length L in bytes (<= kMaxPayload)
//   8       4     sequence number (sender's counter, +1 per frame sent)
//   12      8     simulation time [us] (int64)
//   20      L     payload (per type, below)
//   20+L    4     CRC-32 (IEEE 802.3, reflected, init and final xor 0xFFFFFFFF) of
//                 bytes 4 .. 20+L-1 (everything after the sync word, before the CRC)
// No heap, bounded loops; the decoder takes one byte at a time and re-synchronises after
// a CRC failure, an impossible length or a truncated frame by hunting for the next sync
// word inside what it already buffered.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>

#include "pinpoint/flight/crc32.hpp"
#include "pinpoint/flight/executive.hpp"
#include "pinpoint/flight/shapes.hpp"

namespace pinpoint::flight::link {

inline constexpr std::uint32_t kSync = 0x1ACFFC1Du;
inline constexpr std::size_t kHeaderBytes = 20;
inline constexpr std::size_t kCrcBytes = 4;

enum class MsgType : std::uint8_t {
  kReset = 1,     // sim -> FC: start of an episode (zero the hidden state)
  kSensor = 2,    // sim -> FC: one guidance period's inputs
  kCommand = 3,   // FC -> sim: thrust command and status
  kShutdown = 4,  // sim -> FC: end of the run, the FC exits 0
};

// Sensor payload: frame time stamp [us] (int64), frame present (u8), altimeter valid
// (u8), image size N (u16), altitude [m] (f32), vertical velocity [m/s] (f32), the sun
// direction of the frame x, y, z (3 x f32), then N*N pixels (f32, row-major, row 0 =
// image top).
inline constexpr std::size_t kSensorFixedBytes = 8 + 1 + 1 + 2 + 4 + 4 + 3 * 4;
inline constexpr std::size_t kSensorPayloadBytes =
    kSensorFixedBytes + std::size_t{4} * kImagePixels;
// Command payload: thrust [N] x, y, z (3 x f32), status word (u32, StatusBit of the
// executive), link status (u32, LinkBit), sequence number of the sensor frame answered
// (u32), telemetry: steps, inferences, holds, fallbacks, CRC errors, sequence faults
// (6 x u32), the runtime monitor's reasons (u32, StepOutput::assurance).
inline constexpr std::size_t kCommandPayloadBytes = 12 + 4 + 4 + 4 + 6 * 4 + 4;
inline constexpr std::size_t kMaxPayload = kSensorPayloadBytes;
inline constexpr std::size_t kMaxFrameBytes = kHeaderBytes + kMaxPayload + kCrcBytes;

// Link status bits of a command (faults the flight computer saw on the link since its
// previous command).
enum LinkBit : std::uint32_t {
  kLinkCrcError = 1u << 0,       // a frame failed its CRC (discarded)
  kLinkBadLength = 1u << 1,      // a header announced an impossible length (discarded)
  kLinkSeqGap = 1u << 2,         // sensor sequence number skipped ahead (frames lost)
  kLinkSeqDuplicate = 1u << 3,   // same sequence number as the last sensor frame
  kLinkSeqOutOfOrder = 1u << 4,  // older than the last sensor frame (discarded)
  kLinkBadPayload = 1u << 5,     // payload of the wrong size or image size for its type
  kLinkTimeout = 1u << 6,        // no sensor frame within the deadline (stepped without)
};

struct Header {
  MsgType type;
  std::uint8_t flags;
  std::uint16_t length;
  std::uint32_t seq;
  std::int64_t t_us;
};

struct SensorMsg {
  std::int64_t frame_t_us;
  bool frame_present;
  bool altimeter_valid;
  std::uint16_t image_size;
  float altitude_m;
  float vertical_velocity_mps;
  float sun_dir[3];
  float pixels[kImagePixels];
};

struct CommandMsg {
  float thrust_n[3];
  std::uint32_t status;
  std::uint32_t link_status;
  std::uint32_t ack_seq;
  std::uint32_t steps;
  std::uint32_t inferences;
  std::uint32_t holds;
  std::uint32_t fallbacks;
  std::uint32_t crc_errors;
  std::uint32_t seq_faults;
  std::uint32_t assurance;  // MonitorReason bits once the monitor has latched (0: not)
};

// CRC-32 (IEEE) of n bytes, continuing from `crc` (0 for a fresh CRC): crc32.hpp's.
using ::pinpoint::flight::crc32;

// Writes a whole frame into out (capacity cap); returns its size, or 0 if it does not fit
// or the payload is longer than kMaxPayload.
std::size_t encode_frame(const Header& h, const std::uint8_t* payload, std::uint8_t* out,
                         std::size_t cap);

void encode_sensor(const SensorMsg& m, std::uint8_t* payload);    // kSensorPayloadBytes
void encode_command(const CommandMsg& m, std::uint8_t* payload);  // kCommandPayloadBytes
// False when the payload has the wrong size (or a wrong image size for a sensor frame).
bool decode_sensor(const std::uint8_t* payload, std::size_t n, SensorMsg* m);

// The executive's inputs a sensor message carries: fills `frame` (time stamp, sun, pixels)
// and `altimeter`; returns &frame, or nullptr when the message holds no frame. The one
// copy of the message into step()'s arguments, for the flight computer and the in-process
// flight policy alike.
inline const FlightCameraFrame* step_inputs(const SensorMsg& m, FlightCameraFrame& frame,
                                            FlightAltimeterSample& altimeter) {
  altimeter = FlightAltimeterSample{m.altitude_m, m.vertical_velocity_mps, m.altimeter_valid};
  frame.t_us = m.frame_t_us;
  // Bytes, not float assignments: a NaN's payload reaches the executive's checks as sent.
  std::memcpy(frame.sun_dir, m.sun_dir, sizeof frame.sun_dir);
  std::memcpy(frame.pixels, m.pixels, sizeof frame.pixels);
  return m.frame_present ? &frame : nullptr;
}
bool decode_command(const std::uint8_t* payload, std::size_t n, CommandMsg* m);

enum class DecodeResult : std::uint8_t {
  kNeedMore,   // no complete frame yet
  kFrame,      // a frame passed its CRC: header and payload in the decoder
  kCrcError,   // a complete frame failed its CRC and was discarded
  kBadLength,  // a header announced a length above kMaxPayload; discarded
};

struct Decoder {
  std::uint8_t buf[kMaxFrameBytes];
  std::size_t have;             // bytes in buf (buf starts with the sync word once have >= 4)
  std::size_t consumed;         // bytes of the last reported frame, dropped on the next call
  Header header;                // valid after kFrame
  const std::uint8_t* payload;  // valid after kFrame until the next push
  std::uint32_t crc_errors;
  std::uint32_t bad_lengths;
  std::uint64_t bytes_skipped;  // bytes dropped while hunting for a sync word
};

void decoder_reset(Decoder& d);
// Feeds one byte. After kFrame, header/payload describe the frame.
DecodeResult decoder_push(Decoder& d, std::uint8_t byte);
// After kCrcError or kBadLength the decoder may hold bytes that contain the start of the
// next frame; call decoder_drain() until it returns kNeedMore to process them.
DecodeResult decoder_drain(Decoder& d);

}  // namespace pinpoint::flight::link
