// tests/fuzz/fuzz_check.hpp - the one assertion of the fuzz harnesses: a broken property
// is a finding, reported as a crash (abort) so that libFuzzer and the plain driver
// (driver.cpp) both save the input. Kept separate from assert(): active in every build.
#pragma once

#include <cstdio>
#include <cstdlib>

#define FUZZ_CHECK(cond, what)                                                                 \
  do {                                                                                         \
    if (!(cond)) {                                                                             \
      std::fprintf(stderr, "fuzz finding: %s (%s:%d: %s)\n", what, __FILE__, __LINE__, #cond); \
      std::abort();                                                                            \
    }                                                                                          \
  } while (0)
