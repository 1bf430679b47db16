// Values by their bits between processes: what is written reads back bit for bit, and a
// short message is refused with the caller's words, never read past its end.
#include "common/wire_bytes.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace pinpoint;

TEST(WireBytes, RoundTripsBitsStringsAndRawBytes) {
  std::string b;
  WireWriter w{b};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const float grads[3] = {1.5f, -0.0f, 3e-38f};
  w.pod(nan);
  w.pod(std::int64_t{-7});
  w.str("a,b\nc");
  w.bytes(grads, sizeof grads);
  WireReader r(b, "test: short");
  double d = 0.0;
  std::int64_t i = 0;
  std::string s;
  float g[3] = {0, 0, 0};
  r.pod(d);
  r.pod(i);
  r.str(s);
  r.bytes(g, sizeof g);
  EXPECT_TRUE(std::isnan(d));
  EXPECT_EQ(i, -7);
  EXPECT_EQ(s, "a,b\nc");
  EXPECT_EQ(std::signbit(g[1]), true);
  EXPECT_EQ(g[2], 3e-38f);
  EXPECT_TRUE(r.at_end());
}

TEST(WireBytes, ShortMessagesAreRefusedWithTheCallersWords) {
  std::string b;
  WireWriter w{b};
  w.str("hello");
  b.resize(b.size() - 1);  // the string's last byte lost
  WireReader r(b, "record_wire: truncated record bytes");
  std::string s;
  try {
    r.str(s);
    FAIL() << "read past the end";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "record_wire: truncated record bytes");
  }
  std::string huge;
  WireWriter{huge}.pod(std::uint64_t{1} << 62);  // a length no message has
  WireReader h(huge, "short");
  EXPECT_THROW(h.str(s), std::runtime_error);
}
