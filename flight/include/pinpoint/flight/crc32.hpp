// pinpoint/flight/crc32.hpp - CRC-32 (IEEE 802.3: reflected polynomial 0xEDB88320, init
// and final xor 0xFFFFFFFF), table-driven: the link's frame check and the executive's
// weight-memory scrub.
#pragma once

#include <cstddef>
#include <cstdint>

namespace pinpoint::flight {

struct Crc32Table {
  std::uint32_t v[256];
};

constexpr Crc32Table make_crc32_table() {
  Crc32Table t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) {
      c = ((c & 1u) != 0u) ? (0xEDB88320u ^ (c >> 1)) : (c >> 1);
    }
    t.v[i] = c;
  }
  return t;
}
inline constexpr Crc32Table kCrc32Table = make_crc32_table();

// CRC-32 of n bytes, continuing from `crc` (0 for a fresh CRC): crc32(b, m + n) ==
// crc32(b + m, n, crc32(b, m)).
inline std::uint32_t crc32(const std::uint8_t* data, std::size_t n, std::uint32_t crc = 0) {
  std::uint32_t c = ~crc;
  for (std::size_t i = 0; i < n; ++i) {
    c = kCrc32Table.v[(c ^ data[i]) & 0xFFu] ^ (c >> 8);
  }
  return ~c;
}

}  // namespace pinpoint::flight
