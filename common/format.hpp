// Number formatting for files people and programs read back: shortest text that
// round-trips to the same double (std::to_chars), so CSV and JSON lose no bits.
#pragma once
#include <string>

namespace pinpoint {
std::string format_double(double v);
}  // namespace pinpoint
