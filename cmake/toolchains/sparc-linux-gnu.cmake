# Cross toolchain: 32-bit big-endian SPARC V8 Linux, the LEON3/LEON4 cores of ESA's flight
# computers: Debian's sparc64-linux-gnu-g++ in 32-bit mode (-m32, from
# g++-12-multilib-sparc64-linux-gnu) with -mcpu=leon3, run by qemu-sparc32plus.
# Used for the flight module only (-DPINPOINT_FLIGHT_ONLY=ON); test programs are linked
# statically so that qemu runs them without a sysroot.
# What is LEON and what is not: the flight objects are compiled for LEON3 (SPARC V8, no
# V9 instructions: ctest flight_sparc_objects_are_v8 checks the objects);
# Debian's 32-bit SPARC C library is built for V8+ (V9 instructions in 32-bit mode), so
# the linked test program is a SPARC32PLUS image that qemu-sparc32plus, not qemu-sparc,
# runs. A LEON board needs a bare-metal runtime (Gaisler's BCC), which Debian does not
# package.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR sparc)
set(CMAKE_C_COMPILER sparc64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER sparc64-linux-gnu-g++)
set(CMAKE_C_FLAGS_INIT "-m32 -mcpu=leon3")
set(CMAKE_CXX_FLAGS_INIT "-m32 -mcpu=leon3")
set(CMAKE_FIND_ROOT_PATH /usr/sparc64-linux-gnu)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
set(CMAKE_EXE_LINKER_FLAGS_INIT "-m32 -static")
set(CMAKE_CROSSCOMPILING_EMULATOR qemu-sparc32plus)
