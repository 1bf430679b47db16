# Cross toolchain: 32-bit big-endian PowerPC Linux (Debian g++-powerpc-linux-gnu), the
# RAD750 family's instruction set: -mcpu=750 (the PowerPC 750 core of the RAD750).
# Used for the flight module only (-DPINPOINT_FLIGHT_ONLY=ON); test programs are linked
# statically so that qemu-ppc runs them without a sysroot. The flight module's byte
# order independence (link framing, hashes) is checked here: every other target is
# little-endian.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR powerpc)
set(CMAKE_C_COMPILER powerpc-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER powerpc-linux-gnu-g++)
set(CMAKE_C_FLAGS_INIT "-mcpu=750")
set(CMAKE_CXX_FLAGS_INIT "-mcpu=750")
set(CMAKE_FIND_ROOT_PATH /usr/powerpc-linux-gnu)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
set(CMAKE_EXE_LINKER_FLAGS_INIT "-static")
set(CMAKE_CROSSCOMPILING_EMULATOR qemu-ppc)
