// The rig link protocol: CRC, framing, payload codecs and the re-synchronising decoder.
#include "pinpoint/flight/link.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

using namespace pinpoint::flight;
using namespace pinpoint::flight::link;

namespace {
std::vector<std::uint8_t> sensor_frame(std::uint32_t seq, float alt) {
  SensorMsg m{};
  m.frame_t_us = 1000 * seq;
  m.frame_present = true;
  m.altimeter_valid = true;
  m.image_size = kImageSize;
  m.altitude_m = alt;
  m.vertical_velocity_mps = -20.5f;
  for (int i = 0; i < kImagePixels; ++i) m.pixels[i] = static_cast<float>(i) / kImagePixels;
  std::uint8_t payload[kSensorPayloadBytes];
  encode_sensor(m, payload);
  std::vector<std::uint8_t> out(kMaxFrameBytes);
  const Header h{MsgType::kSensor, 0, static_cast<std::uint16_t>(kSensorPayloadBytes), seq, 200000LL * seq};
  out.resize(encode_frame(h, payload, out.data(), out.size()));
  return out;
}

// Feeds bytes, drains after discards, returns the sequence numbers of the frames found.
std::vector<std::uint32_t> feed(Decoder& d, const std::vector<std::uint8_t>& bytes, int* crc = nullptr,
                                int* bad = nullptr) {
  std::vector<std::uint32_t> seqs;
  for (std::uint8_t b : bytes) {
    DecodeResult r = decoder_push(d, b);
    for (int guard = 0; guard < 10000 && r != DecodeResult::kNeedMore; ++guard) {
      if (r == DecodeResult::kFrame) seqs.push_back(d.header.seq);
      if (r == DecodeResult::kCrcError && crc) ++*crc;
      if (r == DecodeResult::kBadLength && bad) ++*bad;
      r = decoder_drain(d);
    }
  }
  return seqs;
}
TEST(FlightLink, EncodeFrameRefusesWhatDoesNotFit) {
  std::uint8_t payload[kMaxPayload + 1] = {};
  std::vector<std::uint8_t> out(kMaxFrameBytes + 16);
  const Header h{MsgType::kSensor, 0, 16, 1, 0};
  const std::size_t total = kHeaderBytes + 16 + kCrcBytes;
  EXPECT_EQ(encode_frame(h, payload, out.data(), total - 1), 0u);  // one byte short
  EXPECT_EQ(encode_frame(h, payload, out.data(), total), total);
  const Header big{MsgType::kSensor, 0, static_cast<std::uint16_t>(kMaxPayload + 1), 1, 0};
  EXPECT_EQ(encode_frame(big, payload, out.data(), out.size()), 0u);
}

TEST(FlightLink, AnEmptyPayloadFrameIsDecoded) {
  std::vector<std::uint8_t> out(kMaxFrameBytes);
  const Header h{MsgType::kCommand, 3, 0, 42, -5};
  out.resize(encode_frame(h, nullptr, out.data(), out.size()));
  ASSERT_EQ(out.size(), kHeaderBytes + kCrcBytes);
  Decoder d;
  decoder_reset(d);
  ASSERT_EQ(feed(d, out), std::vector<std::uint32_t>{42});
  EXPECT_EQ(d.header.length, 0u);
  EXPECT_EQ(d.header.flags, 3u);
  EXPECT_EQ(d.header.t_us, -5);
}

TEST(FlightLink, SensorFlagsRoundTripAndOnlyZeroOrOneIsAccepted) {
  SensorMsg m{};
  m.frame_present = false;
  m.altimeter_valid = false;
  m.image_size = kImageSize;
  std::vector<std::uint8_t> p(kSensorPayloadBytes);
  encode_sensor(m, p.data());
  SensorMsg back{};
  back.frame_present = true;
  back.altimeter_valid = true;
  ASSERT_TRUE(decode_sensor(p.data(), p.size(), &back));
  EXPECT_FALSE(back.frame_present);
  EXPECT_FALSE(back.altimeter_valid);
  EXPECT_FALSE(decode_sensor(p.data(), p.size() - 1, &back));  // wrong length
  p[8] = 2;                                                    // frame_present neither 0 nor 1
  EXPECT_FALSE(decode_sensor(p.data(), p.size(), &back));
  p[8] = 1;
  p[9] = 2;  // altimeter_valid neither 0 nor 1
  EXPECT_FALSE(decode_sensor(p.data(), p.size(), &back));
  p[9] = 1;
  ASSERT_TRUE(decode_sensor(p.data(), p.size(), &back));
  EXPECT_TRUE(back.frame_present);
  EXPECT_TRUE(back.altimeter_valid);
}

// A caller that pushes the next byte without draining: the decoded frame is dropped
// first, and the next frame still decodes with no byte skipped.
TEST(FlightLink, PushAfterAFrameWithoutDrainingDropsIt) {
  Decoder d;
  decoder_reset(d);
  DecodeResult r = DecodeResult::kNeedMore;
  for (std::uint8_t x : sensor_frame(1, 10.0f)) r = decoder_push(d, x);
  ASSERT_EQ(r, DecodeResult::kFrame);
  EXPECT_EQ(d.header.seq, 1u);
  for (std::uint8_t x : sensor_frame(2, 20.0f)) r = decoder_push(d, x);
  ASSERT_EQ(r, DecodeResult::kFrame);
  EXPECT_EQ(d.header.seq, 2u);
  EXPECT_EQ(d.bytes_skipped, 0u);
  SensorMsg m{};
  ASSERT_TRUE(decode_sensor(d.payload, d.header.length, &m));
  EXPECT_EQ(m.altitude_m, 20.0f);
}

}  // namespace

TEST(FlightLink, Crc32CheckValue) {
  const char* s = "123456789";
  EXPECT_EQ(crc32(reinterpret_cast<const std::uint8_t*>(s), 9), 0xCBF43926u);
  // Continuing a CRC over two pieces equals the CRC of the whole.
  const std::uint32_t a = crc32(reinterpret_cast<const std::uint8_t*>(s), 4);
  EXPECT_EQ(crc32(reinterpret_cast<const std::uint8_t*>(s) + 4, 5, a), 0xCBF43926u);
}

TEST(FlightLink, FrameLayoutIsLittleEndianWithSync) {
  const auto f = sensor_frame(0x01020304u, 100.0f);
  ASSERT_EQ(f.size(), kHeaderBytes + kSensorPayloadBytes + kCrcBytes);
  EXPECT_EQ(f[0], 0x1D);
  EXPECT_EQ(f[3], 0x1A);
  EXPECT_EQ(f[4], static_cast<std::uint8_t>(MsgType::kSensor));
  EXPECT_EQ(f[6] | (f[7] << 8), static_cast<int>(kSensorPayloadBytes));
  EXPECT_EQ(f[8], 0x04);
  EXPECT_EQ(f[11], 0x01);
}

TEST(FlightLink, SensorAndCommandRoundTrip) {
  Decoder d;
  decoder_reset(d);
  const auto f = sensor_frame(7, 3210.25f);
  ASSERT_EQ(feed(d, f), std::vector<std::uint32_t>{7});
  SensorMsg m{};
  ASSERT_TRUE(decode_sensor(d.payload, d.header.length, &m));
  EXPECT_EQ(m.altitude_m, 3210.25f);
  EXPECT_EQ(m.vertical_velocity_mps, -20.5f);
  EXPECT_EQ(m.frame_t_us, 7000);
  EXPECT_TRUE(m.frame_present);
  EXPECT_EQ(m.pixels[kImagePixels - 1], static_cast<float>(kImagePixels - 1) / kImagePixels);
  EXPECT_EQ(d.header.t_us, 1400000);

  CommandMsg c{{1.5f, -2.0f, 3000.0f}, 0x10001u, 0x5u, 9, 10, 11, 12, 13, 14, 15, 0x24u};
  std::uint8_t p[kCommandPayloadBytes];
  encode_command(c, p);
  CommandMsg back{};
  ASSERT_TRUE(decode_command(p, sizeof p, &back));
  EXPECT_EQ(std::memcmp(&c, &back, sizeof c), 0);
  EXPECT_FALSE(decode_command(p, sizeof p - 1, &back));
}

TEST(FlightLink, WrongImageSizeIsRefused) {
  Decoder d;
  decoder_reset(d);
  auto f = sensor_frame(1, 1.0f);
  f[kHeaderBytes + 10] = static_cast<std::uint8_t>(kImageSize + 1);  // image size field
  // Fix the CRC so only the payload check can refuse it.
  const std::uint32_t crc = crc32(f.data() + 4, f.size() - 8);
  for (int i = 0; i < 4; ++i) f[f.size() - 4 + i] = static_cast<std::uint8_t>(crc >> (8 * i));
  ASSERT_EQ(feed(d, f).size(), 1u);
  SensorMsg m{};
  EXPECT_FALSE(decode_sensor(d.payload, d.header.length, &m));
}

TEST(FlightLink, GarbageBeforeAFrameIsSkipped) {
  Decoder d;
  decoder_reset(d);
  std::vector<std::uint8_t> bytes = {0x00, 0x1D, 0xFC, 0x13, 0xFF, 0x1D, 0xFC, 0xCF};  // false starts
  const auto f = sensor_frame(3, 1.0f);
  bytes.insert(bytes.end(), f.begin(), f.end());
  EXPECT_EQ(feed(d, bytes), std::vector<std::uint32_t>{3});
  EXPECT_GT(d.bytes_skipped, 0u);
}

TEST(FlightLink, CorruptedFrameIsDiscardedAndTheNextOneDecoded) {
  Decoder d;
  decoder_reset(d);
  auto a = sensor_frame(1, 1.0f);
  a[kHeaderBytes + 30] ^= 0x01;
  const auto b = sensor_frame(2, 2.0f);
  std::vector<std::uint8_t> bytes = a;
  bytes.insert(bytes.end(), b.begin(), b.end());
  int crc = 0;
  EXPECT_EQ(feed(d, bytes, &crc), std::vector<std::uint32_t>{2});
  EXPECT_EQ(crc, 1);
  EXPECT_EQ(d.crc_errors, 1u);
}

TEST(FlightLink, TruncatedFrameDoesNotHideTheNextOne) {
  Decoder d;
  decoder_reset(d);
  const auto a = sensor_frame(1, 1.0f);
  const auto b = sensor_frame(2, 2.0f);
  const auto c = sensor_frame(3, 3.0f);
  std::vector<std::uint8_t> bytes(a.begin(), a.begin() + static_cast<long>(a.size() / 2));
  bytes.insert(bytes.end(), b.begin(), b.end());
  bytes.insert(bytes.end(), c.begin(), c.end());
  int crc = 0;
  EXPECT_EQ(feed(d, bytes, &crc), (std::vector<std::uint32_t>{2, 3}));
  EXPECT_GE(crc, 1);
}

TEST(FlightLink, ImpossibleLengthIsRefused) {
  Decoder d;
  decoder_reset(d);
  auto a = sensor_frame(1, 1.0f);
  a[6] = 0xFF;
  a[7] = 0xFF;
  const auto b = sensor_frame(2, 2.0f);
  std::vector<std::uint8_t> bytes = a;
  bytes.insert(bytes.end(), b.begin(), b.end());
  int bad = 0;
  EXPECT_EQ(feed(d, bytes, nullptr, &bad), std::vector<std::uint32_t>{2});
  EXPECT_EQ(bad, 1);
}

TEST(FlightLink, RandomBytesNeverCrashAndNeverFakeAFrame) {
  Decoder d;
  decoder_reset(d);
  std::uint64_t x = 88172645463325252ULL;
  std::vector<std::uint8_t> bytes(200000);
  for (auto& b : bytes) {
    x ^= x << 13;
    x ^= x >> 7;
    x ^= x << 17;
    b = static_cast<std::uint8_t>(x);
    if ((x >> 20) % 97 == 0) b = 0x1D;  // plenty of sync-word starts
  }
  const auto seqs = feed(d, bytes);
  EXPECT_TRUE(seqs.empty());  // a random frame would need a 32-bit CRC match
  // And the decoder still works afterwards.
  EXPECT_EQ(feed(d, sensor_frame(9, 1.0f)), std::vector<std::uint32_t>{9});
}
