#include <cstdio>
#include <cstdlib>

#include "platform.hpp"

namespace pinpoint::flight::platform {

// A line that cannot be written is a failed run (the hash line is the test's result).
void write(const char* text) {
  if (std::fputs(text, stdout) < 0 || std::fflush(stdout) != 0) {
    std::exit(1);
  }
}

void exit(int code) { std::exit(code); }

}  // namespace pinpoint::flight::platform
