// tests/fuzz/fuzz_link.cpp - fuzz target of the rig link's stream decoder
// (flight/src/link.cpp): the flight computer feeds it every byte the simulator sends, so
// no byte sequence may crash it, overrun its buffer or leave it looping, and every frame
// it reports must be one that passed its CRC. Rejections (kCrcError, kBadLength, a
// payload decode_sensor/decode_command refuse) are expected outcomes.
// Properties checked: buffer fill <= kMaxFrameBytes; a reported frame has a length <=
// kMaxPayload, its payload inside the buffer and a CRC that verifies; a payload the
// decoders accept re-encodes to the same bytes; decoder_drain terminates.
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "fuzz_check.hpp"
#include "pinpoint/flight/link.hpp"

namespace lk = pinpoint::flight::link;

namespace {

std::uint32_t le32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}

void check_frame(const lk::Decoder& d) {
  const std::size_t len = d.header.length;
  FUZZ_CHECK(len <= lk::kMaxPayload, "frame longer than kMaxPayload");
  FUZZ_CHECK(d.payload == d.buf + lk::kHeaderBytes, "payload not behind the header");
  FUZZ_CHECK(lk::kHeaderBytes + len + lk::kCrcBytes <= d.have, "frame beyond the buffered bytes");
  FUZZ_CHECK(le32(d.buf) == lk::kSync, "frame without sync word");
  const std::uint32_t crc = lk::crc32(d.buf + 4, lk::kHeaderBytes - 4 + len);
  FUZZ_CHECK(crc == le32(d.buf + lk::kHeaderBytes + len), "frame reported with a wrong CRC");
  static lk::SensorMsg sensor;
  static std::uint8_t again[lk::kSensorPayloadBytes];
  if (lk::decode_sensor(d.payload, len, &sensor)) {
    lk::encode_sensor(sensor, again);
    FUZZ_CHECK(std::memcmp(again, d.payload, lk::kSensorPayloadBytes) == 0, "sensor payload does not round-trip");
  }
  lk::CommandMsg command{};
  if (lk::decode_command(d.payload, len, &command)) {
    lk::encode_command(command, again);
    FUZZ_CHECK(std::memcmp(again, d.payload, lk::kCommandPayloadBytes) == 0, "command payload does not round-trip");
  }
}

void after(lk::Decoder& d, lk::DecodeResult r) {
  // After a discard the buffer may already hold the next frame: drain, boundedly (each
  // call drops at least one byte or reports kNeedMore / a frame).
  for (std::size_t guard = 0; r == lk::DecodeResult::kCrcError || r == lk::DecodeResult::kBadLength; ++guard) {
    FUZZ_CHECK(guard <= lk::kMaxFrameBytes, "decoder_drain does not terminate");
    r = lk::decoder_drain(d);
  }
  FUZZ_CHECK(d.have <= lk::kMaxFrameBytes, "decoder buffer overfilled");
  if (r == lk::DecodeResult::kFrame) check_frame(d);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static lk::Decoder d;
  lk::decoder_reset(d);
  for (std::size_t i = 0; i < size; ++i) {
    after(d, lk::decoder_push(d, data[i]));
  }
  return 0;
}
