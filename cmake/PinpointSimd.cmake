# The instruction set of the host build (the trainer, the simulator, the tools, the
# host copy of the flight module; the cross targets have their own toolchain files).
#
# PINPOINT_SIMD:
#   auto      x86-64-v3 (AVX2 + FMA) when this machine runs it, else the baseline
#   x86-64-v3 AVX2 + FMA, whatever the build machine (the binaries need such a CPU)
#   baseline  the compiler's default (x86-64: SSE2)
# Why: the trainer's networks are thin (1-8 channel convolutions, a 73-unit GRU) and
# their update is compute-bound; AVX2 + FMA doubles the width of Eigen's kernels and of
# the vectorised tanh/sigmoid loops (docs/results.md, "Speed of training").
# One setting for every host object: Eigen is header-only, and objects built for two
# instruction sets would share inline functions the linker picks one of.
# The flight code keeps its bits under any setting (-ffp-contract=off, no reassociation:
# the cross targets' tests compare them); floating-point results of the trainer and the
# simulator differ between settings (FMA, packet widths), so the same configuration and
# seed give the same bits on the same build setting.
set(PINPOINT_SIMD "auto" CACHE STRING "Host instruction set: auto, x86-64-v3 or baseline")
set_property(CACHE PINPOINT_SIMD PROPERTY STRINGS auto x86-64-v3 baseline)

set(_pinpoint_simd_flags "")
if(NOT PINPOINT_SIMD MATCHES "^(auto|x86-64-v3|baseline)$")
  message(FATAL_ERROR "PINPOINT_SIMD=${PINPOINT_SIMD}: expected auto, x86-64-v3 or baseline")
endif()
if(PINPOINT_SIMD STREQUAL "x86-64-v3")
  set(_pinpoint_simd_flags -march=x86-64-v3)
elseif(PINPOINT_SIMD STREQUAL "auto" AND CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$"
       AND NOT CMAKE_CROSSCOMPILING)
  include(CheckCXXSourceRuns)
  include(CMakePushCheckState)
  cmake_push_check_state(RESET)
  set(CMAKE_REQUIRED_FLAGS -march=x86-64-v3)
  set(CMAKE_REQUIRED_QUIET ON)
  check_cxx_source_runs("int main() { __builtin_cpu_init(); return __builtin_cpu_supports(\"x86-64-v3\") ? 0 : 1; }"
                        PINPOINT_HOST_RUNS_X86_64_V3)
  cmake_pop_check_state()
  if(PINPOINT_HOST_RUNS_X86_64_V3)
    set(_pinpoint_simd_flags -march=x86-64-v3)
  endif()
endif()
if(_pinpoint_simd_flags)
  add_compile_options(${_pinpoint_simd_flags})
  message(STATUS "pinpoint: host instruction set ${_pinpoint_simd_flags} (PINPOINT_SIMD=${PINPOINT_SIMD})")
else()
  message(STATUS "pinpoint: host instruction set: the compiler's baseline (PINPOINT_SIMD=${PINPOINT_SIMD})")
endif()
# What the build was made with, for run records and benchmark reports.
if(_pinpoint_simd_flags)
  set(PINPOINT_SIMD_EFFECTIVE "x86-64-v3")
else()
  set(PINPOINT_SIMD_EFFECTIVE "baseline")
endif()
