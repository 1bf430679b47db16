// The link protocol (see link.hpp for the frame layout). Byte order is explicit, so the
// encoding is the same on every target whatever its endianness.
#include "pinpoint/flight/link.hpp"

#include <cstring>

namespace pinpoint::flight::link {
namespace {

void put_u16(std::uint8_t* p, std::uint16_t v) {
  p[0] = static_cast<std::uint8_t>(v);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}
void put_u32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) {
    p[i] = static_cast<std::uint8_t>(v >> (8 * i));
  }
}
void put_u64(std::uint8_t* p, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) {
    p[i] = static_cast<std::uint8_t>(v >> (8 * i));
  }
}
void put_f32(std::uint8_t* p, float f) {
  std::uint32_t u = 0;
  std::memcpy(&u, &f, 4);
  put_u32(p, u);
}
std::uint16_t get_u16(const std::uint8_t* p) {
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}
std::uint32_t get_u32(const std::uint8_t* p) {
  std::uint32_t v = 0;
  for (int i = 3; i >= 0; --i) {
    v = (v << 8) | p[i];
  }
  return v;
}
std::uint64_t get_u64(const std::uint8_t* p) {
  std::uint64_t v = 0;
  for (int i = 7; i >= 0; --i) {
    v = (v << 8) | p[i];
  }
  return v;
}
float get_f32(const std::uint8_t* p) {
  const std::uint32_t u = get_u32(p);
  float f = 0.0f;
  std::memcpy(&f, &u, 4);
  return f;
}

constexpr std::uint8_t kSyncBytes[4] = {
    static_cast<std::uint8_t>(kSync), static_cast<std::uint8_t>(kSync >> 8),
    static_cast<std::uint8_t>(kSync >> 16), static_cast<std::uint8_t>(kSync >> 24)};

void drop_front(Decoder& d, std::size_t n) {
  if (n >= d.have) {
    d.have = 0;
    return;
  }
  std::memmove(d.buf, d.buf + n, d.have - n);
  d.have -= n;
}

// buf[0 .. min(have, 4)) is a prefix of the sync word.
bool starts_with_sync_prefix(const Decoder& d) {
  const std::size_t n = d.have < 4 ? d.have : 4;
  // cppcheck-suppress knownConditionTrueFalse ; d.have is the decoder's byte count (0 .. buffer size), not 0
  for (std::size_t i = 0; i < n; ++i) {
    if (d.buf[i] != kSyncBytes[i]) {
      return false;
    }
  }
  return true;
}

DecodeResult scan(Decoder& d) {
  if (d.consumed > 0) {
    drop_front(d, d.consumed);
    d.consumed = 0;
  }
  // Align on a sync word: at most `have` single-byte drops.
  for (std::size_t guard = 0; guard < kMaxFrameBytes && d.have > 0 && !starts_with_sync_prefix(d);
       ++guard) {
    drop_front(d, 1);
    ++d.bytes_skipped;
  }
  if (d.have < kHeaderBytes) {
    return DecodeResult::kNeedMore;
  }
  const std::uint16_t length = get_u16(d.buf + 6);
  if (length > kMaxPayload) {
    ++d.bad_lengths;
    drop_front(d, 1);  // look for the next sync after this one
    return DecodeResult::kBadLength;
  }
  const std::size_t total = kHeaderBytes + length + kCrcBytes;
  if (d.have < total) {
    return DecodeResult::kNeedMore;
  }
  const std::uint32_t crc = crc32(d.buf + 4, kHeaderBytes - 4 + length);
  if (crc != get_u32(d.buf + kHeaderBytes + length)) {
    ++d.crc_errors;
    drop_front(d, 1);
    return DecodeResult::kCrcError;
  }
  d.header.type = static_cast<MsgType>(d.buf[4]);
  d.header.flags = d.buf[5];
  d.header.length = length;
  d.header.seq = get_u32(d.buf + 8);
  d.header.t_us = static_cast<std::int64_t>(get_u64(d.buf + 12));
  d.payload = d.buf + kHeaderBytes;
  d.consumed = total;
  return DecodeResult::kFrame;
}

}  // namespace

std::size_t encode_frame(const Header& h, const std::uint8_t* payload, std::uint8_t* out,
                         std::size_t cap) {
  const std::size_t total = kHeaderBytes + h.length + kCrcBytes;
  if (h.length > kMaxPayload || total > cap) {
    return 0;
  }
  put_u32(out, kSync);
  out[4] = static_cast<std::uint8_t>(h.type);
  out[5] = h.flags;
  put_u16(out + 6, h.length);
  put_u32(out + 8, h.seq);
  put_u64(out + 12, static_cast<std::uint64_t>(h.t_us));
  if (h.length > 0) {
    std::memcpy(out + kHeaderBytes, payload, h.length);
  }
  put_u32(out + kHeaderBytes + h.length, crc32(out + 4, kHeaderBytes - 4 + h.length));
  return total;
}

void encode_sensor(const SensorMsg& m, std::uint8_t* p) {
  put_u64(p, static_cast<std::uint64_t>(m.frame_t_us));
  p[8] = m.frame_present ? 1 : 0;
  p[9] = m.altimeter_valid ? 1 : 0;
  put_u16(p + 10, m.image_size);
  put_f32(p + 12, m.altitude_m);
  put_f32(p + 16, m.vertical_velocity_mps);
  for (int i = 0; i < 3; ++i) {
    put_f32(p + 20 + 4 * static_cast<std::size_t>(i), m.sun_dir[i]);
  }
  for (int i = 0; i < kImagePixels; ++i) {
    put_f32(p + kSensorFixedBytes + 4 * static_cast<std::size_t>(i), m.pixels[i]);
  }
}

bool decode_sensor(const std::uint8_t* p, std::size_t n, SensorMsg* m) {
  if (n != kSensorPayloadBytes || get_u16(p + 10) != kImageSize || p[8] > 1 || p[9] > 1) {
    return false;
  }
  m->frame_t_us = static_cast<std::int64_t>(get_u64(p));
  m->frame_present = p[8] == 1;
  m->altimeter_valid = p[9] == 1;
  m->image_size = get_u16(p + 10);
  m->altitude_m = get_f32(p + 12);
  m->vertical_velocity_mps = get_f32(p + 16);
  for (int i = 0; i < 3; ++i) {
    m->sun_dir[i] = get_f32(p + 20 + 4 * static_cast<std::size_t>(i));
  }
  for (int i = 0; i < kImagePixels; ++i) {
    m->pixels[i] = get_f32(p + kSensorFixedBytes + 4 * static_cast<std::size_t>(i));
  }
  return true;
}

void encode_command(const CommandMsg& m, std::uint8_t* p) {
  for (int i = 0; i < 3; ++i) {
    put_f32(p + 4 * static_cast<std::size_t>(i), m.thrust_n[i]);
  }
  const std::uint32_t words[10] = {m.status,     m.link_status, m.ack_seq,   m.steps,
                                   m.inferences, m.holds,       m.fallbacks, m.crc_errors,
                                   m.seq_faults, m.assurance};
  for (int i = 0; i < 10; ++i) {
    put_u32(p + 12 + 4 * static_cast<std::size_t>(i), words[i]);
  }
}

bool decode_command(const std::uint8_t* p, std::size_t n, CommandMsg* m) {
  if (n != kCommandPayloadBytes) {
    return false;
  }
  for (int i = 0; i < 3; ++i) {
    m->thrust_n[i] = get_f32(p + 4 * static_cast<std::size_t>(i));
  }
  std::uint32_t* words[10] = {&m->status,     &m->link_status, &m->ack_seq,   &m->steps,
                              &m->inferences, &m->holds,       &m->fallbacks, &m->crc_errors,
                              &m->seq_faults, &m->assurance};
  for (int i = 0; i < 10; ++i) {
    *words[i] = get_u32(p + 12 + 4 * static_cast<std::size_t>(i));
  }
  return true;
}

void decoder_reset(Decoder& d) {
  d.have = 0;
  d.consumed = 0;
  d.header = Header{MsgType::kReset, 0, 0, 0, 0};
  d.payload = nullptr;
  d.crc_errors = 0;
  d.bad_lengths = 0;
  d.bytes_skipped = 0;
}

DecodeResult decoder_push(Decoder& d, std::uint8_t byte) {
  if (d.consumed > 0) {
    drop_front(d, d.consumed);
    d.consumed = 0;
  }
  if (d.have == kMaxFrameBytes) {
    drop_front(d, 1);  // cannot happen for a consistent length check; stay bounded anyway
    ++d.bytes_skipped;
  }
  d.buf[d.have++] = byte;
  return scan(d);
}

DecodeResult decoder_drain(Decoder& d) { return scan(d); }

}  // namespace pinpoint::flight::link
