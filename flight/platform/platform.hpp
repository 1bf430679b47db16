// flight/platform/platform.hpp - the few platform services the plain test program needs:
// text out and exit.
// Hosted targets (x86-64, aarch64 Linux): stdio. Cortex-M7 bare metal: Arm semihosting.
#pragma once

namespace pinpoint::flight::platform {

void write(const char* text);
[[noreturn]] void exit(int code);

}  // namespace pinpoint::flight::platform

// The program's entry (main forwards to it; the bare-metal start-up calls it directly).
int flight_hash_main(int argc, char** argv);
