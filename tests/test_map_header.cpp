// The TRN map's generated header and raw blob (ground/export/map_header.hpp): the
// committed header compiles into a map the flight module accepts; the raw bytes are the
// blob; the header text names its namespace, levels and CRC.
#include "map_header.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <memory>
#include <string>

#include "generated/trn_map_default.hpp"

namespace fl = pinpoint::flight;
namespace mx = pinpoint::ground::map_export;

TEST(MapHeader, CommittedHeaderIsAMapTheFlightModuleAccepts) {
  const fl::TrnMapBlob& m = pinpoint::flight::generated::trn_map_default::kMap;
  EXPECT_EQ(fl::trn_map_valid(m), fl::TrnMapStatus::kOk);
  EXPECT_EQ(m.levels, 4u);
  EXPECT_FLOAT_EQ(m.level[0].res_m, 16.0f);
  // Near the target the finest level has texture (not a blank or constant image).
  const fl::TrnMapLevel& lv = m.level[0];
  int lo = 255, hi = 0;
  for (std::uint32_t i = 0; i < lv.cols * lv.rows; ++i) {
    lo = std::min<int>(lo, m.radiance[lv.offset + i]);
    hi = std::max<int>(hi, m.radiance[lv.offset + i]);
  }
  EXPECT_GT(hi - lo, 40);
}

TEST(MapHeader, RawBytesAndHeaderTextCarryTheBlob) {
  auto m = std::make_unique<fl::TrnMapBlob>(pinpoint::flight::generated::trn_map_default::kMap);
  const std::string bytes = mx::trn_map_bytes(*m);
  ASSERT_EQ(bytes.size(), sizeof(fl::TrnMapBlob));
  EXPECT_EQ(std::memcmp(bytes.data(), m.get(), bytes.size()), 0);
  const std::string text = mx::trn_map_header_text(*m, "my_map", "a test");
  EXPECT_NE(text.find("namespace pinpoint::flight::generated::my_map"), std::string::npos);
  EXPECT_NE(text.find("// provenance: a test"), std::string::npos);
  EXPECT_NE(text.find("/* crc */ " + std::to_string(m->crc) + "u};"), std::string::npos);
  // Every pixel of both arrays is written.
  const size_t arrays = text.find("/* radiance */");
  size_t commas = 0;
  for (size_t i = arrays; i < text.size(); ++i) commas += text[i] == ',' ? 1 : 0;
  EXPECT_EQ(commas, 2u * (fl::kTrnMapCapacity - 1) + 2u);
}
