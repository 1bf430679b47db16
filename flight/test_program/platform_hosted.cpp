#include <cstdio>
#include <cstdlib>

#include "platform.hpp"

namespace pinpoint::flight::platform {

void write(const char* text) {
  std::fputs(text, stdout);
  std::fflush(stdout);
}

void exit(int code) { std::exit(code); }

}  // namespace pinpoint::flight::platform
