# flight/: the embedded guidance module (CNN-GRU policy inference, float32 and fixed point).
# Includes nothing from the rest of the repository; builds for the host, aarch64 Linux and
# bare-metal Cortex-M7 (cmake/toolchains/). Interface: docs/icd.md.

# Header-only part (kernels, arithmetics, weight blob, quantiser, activations): also used
# by ground/export and the trainer. -ffp-contract=off travels with it so that every user
# of the float code computes the same bits (no FMA fusion).
add_library(pinpoint_flight_headers INTERFACE)
target_include_directories(pinpoint_flight_headers INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(pinpoint_flight_headers INTERFACE cxx_std_17)
target_compile_options(pinpoint_flight_headers INTERFACE -ffp-contract=off)

# The generated weight headers: a target of their own, included by qualified path
# ("generated/shipped_weights.hpp"), so only code that flies stored weights sees them.
add_library(pinpoint_flight_weights INTERFACE)
target_include_directories(pinpoint_flight_weights INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pinpoint_flight_weights INTERFACE pinpoint_flight_headers)

# The executive (init/reset/step) compiled as flight code.
set(PINPOINT_FLIGHT_CODE_FLAGS -fno-exceptions -fno-rtti -fno-threadsafe-statics)
add_library(pinpoint_flight STATIC src/executive.cpp src/monitor.cpp src/trn.cpp)
target_link_libraries(pinpoint_flight PUBLIC pinpoint_flight_headers)
target_compile_options(pinpoint_flight PRIVATE ${PINPOINT_FLIGHT_CODE_FLAGS})
pinpoint_warnings(pinpoint_flight)

# The plain test program: a fixed 600-step sequence -> one hash per arithmetic.
if(CMAKE_SYSTEM_NAME STREQUAL "Generic")
  add_executable(flight_hash test_program/flight_hash.cpp platform/cortex_m7/startup.cpp)
  target_link_options(flight_hash PRIVATE
    -T${CMAKE_CURRENT_SOURCE_DIR}/platform/cortex_m7/mps2_an500.ld
    -Wl,-Map=${CMAKE_CURRENT_BINARY_DIR}/flight_hash.map)
  set_target_properties(flight_hash PROPERTIES SUFFIX .elf
    LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/platform/cortex_m7/mps2_an500.ld)
else()
  add_executable(flight_hash test_program/flight_hash.cpp platform/hosted/platform_hosted.cpp)
endif()
target_include_directories(flight_hash PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/platform)
target_link_libraries(flight_hash PRIVATE pinpoint_flight pinpoint_flight_weights)
target_compile_options(flight_hash PRIVATE ${PINPOINT_FLIGHT_CODE_FLAGS})
pinpoint_warnings(flight_hash)

# The rig link protocol (framing, CRC-32, stream decoder) and the flight-computer
# program of the hardware-in-the-loop harness (hosted targets only: it talks POSIX I/O).
add_library(pinpoint_flight_link STATIC src/link.cpp)
target_link_libraries(pinpoint_flight_link PUBLIC pinpoint_flight_headers)
target_compile_options(pinpoint_flight_link PRIVATE ${PINPOINT_FLIGHT_CODE_FLAGS})
pinpoint_warnings(pinpoint_flight_link)
if(NOT CMAKE_SYSTEM_NAME STREQUAL "Generic")
  add_executable(flight_computer fc/flight_computer.cpp)
  target_link_libraries(flight_computer PRIVATE pinpoint_flight pinpoint_flight_link pinpoint_flight_weights)
  target_compile_options(flight_computer PRIVATE ${PINPOINT_FLIGHT_CODE_FLAGS})
  pinpoint_warnings(flight_computer)
  set_target_properties(flight_computer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
endif()

# ---- host tests, benchmarks and the cross checks ----------------------------------------
option(PINPOINT_FLIGHT_HOST_TESTS
  "With PINPOINT_FLIGHT_ONLY on the host: still build the flight tests (needs GTest)" OFF)
if(CMAKE_CROSSCOMPILING OR NOT PINPOINT_BUILD_TESTS)
  return()
endif()
if(PINPOINT_FLIGHT_ONLY AND NOT PINPOINT_FLIGHT_HOST_TESTS)
  return()
endif()

# The top level finds these after add_subdirectory(flight); finding them here first is
# harmless (same packages, same functions).
enable_testing()
find_package(GTest REQUIRED)
include(GoogleTest)
include(PinpointTesting)

pinpoint_add_test(NAME test_flight_fixed_point SOURCES test_flight_fixed_point.cpp
  LIBS pinpoint_flight)
pinpoint_add_test(NAME test_flight_kernels SOURCES test_flight_kernels.cpp
  LIBS pinpoint_flight)
pinpoint_add_test(NAME test_flight_gru SOURCES test_flight_gru.cpp LIBS pinpoint_flight)
pinpoint_add_test(NAME test_flight_policy SOURCES test_flight_policy.cpp
  LIBS pinpoint_flight pinpoint_flight_weights)
pinpoint_add_test(NAME test_flight_weights SOURCES test_flight_weights.cpp
  LIBS pinpoint_flight pinpoint_flight_weights)
pinpoint_add_test(NAME test_flight_executive SOURCES test_flight_executive.cpp
  LIBS pinpoint_flight pinpoint_flight_weights)
pinpoint_add_test(NAME test_flight_context SOURCES test_flight_context.cpp LIBS pinpoint_flight)
pinpoint_add_test(NAME test_flight_monitor SOURCES test_flight_monitor.cpp
  LIBS pinpoint_flight pinpoint_flight_weights)
pinpoint_add_test(NAME test_flight_trn SOURCES test_flight_trn.cpp LIBS pinpoint_flight pinpoint_flight_weights)
pinpoint_add_test(NAME test_flight_link SOURCES test_flight_link.cpp LIBS pinpoint_flight_link)
pinpoint_add_test(NAME test_flight_icd SOURCES test_flight_icd.cpp
  LIBS pinpoint_flight pinpoint_flight_weights)
pinpoint_add_test(NAME test_flight_noalloc SOURCES test_flight_noalloc.cpp
  LIBS pinpoint_flight pinpoint_flight_weights)
if(TARGET test_flight_noalloc)
  target_link_options(test_flight_noalloc PRIVATE
    -Wl,--wrap=malloc -Wl,--wrap=calloc -Wl,--wrap=realloc -Wl,--wrap=free)
endif()

find_package(benchmark QUIET)
if(PINPOINT_BUILD_BENCHMARKS AND benchmark_FOUND)
  include(PinpointTesting)
  pinpoint_add_benchmark(NAME bench_flight SOURCES bench_flight.cpp LIBS pinpoint_flight pinpoint_flight_weights)
endif()

set(_compare ${CMAKE_CURRENT_SOURCE_DIR}/cmake/compare_output.cmake)

# A flight-only build (the sanitizer build below) runs its host tests and stops here.
if(PINPOINT_FLIGHT_ONLY)
  add_test(NAME flight_hash_host COMMAND flight_hash)
  return()
endif()

# The host run of the test program (its line is the reference of the cross runs).
add_test(NAME flight_hash_host COMMAND flight_hash)
set_tests_properties(flight_hash_host PROPERTIES
  PASS_REGULAR_EXPRESSION "^flight_hash f32 [0-9a-f]+ q15 [0-9a-f]+ f32mon [0-9a-f]+ q15mon [0-9a-f]+ steps 600")

# No heap symbol may be referenced by the flight library (static check of the objects).
find_program(PINPOINT_NM NAMES nm)
add_test(NAME flight_no_heap_symbols COMMAND ${CMAKE_COMMAND}
  -DNM=${PINPOINT_NM} -DFILES=$<TARGET_FILE:pinpoint_flight>
  -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/check_no_heap.cmake)

# Static analysis of the flight module with cppcheck (when installed): warnings, style,
# performance and portability, every finding an error. Suppressed in the code, each with
# its reason (cppcheck-suppress ... ; why); here only useStlAlgorithm: flight code keeps
# plain bounded loops and does not include <algorithm>.
find_program(PINPOINT_CPPCHECK cppcheck)
if(PINPOINT_CPPCHECK)
  add_test(NAME flight_cppcheck COMMAND ${PINPOINT_CPPCHECK} --enable=warning,style,performance,portability
    --std=c++17 --language=c++ --inline-suppr --suppress=useStlAlgorithm --error-exitcode=1 -q
    -I ${CMAKE_CURRENT_SOURCE_DIR}/include ${CMAKE_CURRENT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR}/include
    -I ${CMAKE_CURRENT_SOURCE_DIR}/platform ${CMAKE_CURRENT_SOURCE_DIR}/fc ${CMAKE_CURRENT_SOURCE_DIR}/test_program
    ${CMAKE_CURRENT_SOURCE_DIR}/platform/hosted)
else()
  message(STATUS "flight: cppcheck not found: no flight_cppcheck test")
endif()

# Static analysis with clang-tidy (when installed): the checks of the repository's
# .clang-tidy (bugprone, cert, clang-analyzer, performance, modernize, readability, each
# exclusion with its reason there) over every flight translation unit and flight/'s
# headers, every finding an error. The flags are given here, after `--`, so the test needs
# no compile database; suppressions sit in the code, NOLINT(check): reason.
find_program(PINPOINT_CLANG_TIDY NAMES clang-tidy clang-tidy-14)
if(PINPOINT_CLANG_TIDY)
  file(GLOB _tidy_sources ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/fc/*.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/test_program/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/platform/hosted/*.cpp)
  add_test(NAME flight_clang_tidy COMMAND ${PINPOINT_CLANG_TIDY} --quiet
    --config-file=${PROJECT_SOURCE_DIR}/.clang-tidy -warnings-as-errors=* ${_tidy_sources}
    -- -std=c++17 -I${CMAKE_CURRENT_SOURCE_DIR}/include -I${CMAKE_CURRENT_SOURCE_DIR}
    -I${CMAKE_CURRENT_SOURCE_DIR}/platform ${PINPOINT_FLIGHT_CODE_FLAGS} -ffp-contract=off)
  set_tests_properties(flight_clang_tidy PROPERTIES TIMEOUT 300)
else()
  message(STATUS "flight: clang-tidy not found: no flight_clang_tidy test")
endif()

# The flight tests under AddressSanitizer + UndefinedBehaviorSanitizer (a flight-only host
# build of the same sources, every finding fatal): out-of-bounds and use-after-scope
# accesses of the static buffers and stack arrays, leaks, signed overflow, shifts,
# misaligned loads. ctest flight_tests_sanitizers runs its whole suite, test_flight_noalloc
# included (its -Wl,--wrap of malloc sits in front of ASan's allocator, and its trap test
# proves the wrap still fires under ASan).
include(ExternalProject)
option(PINPOINT_FLIGHT_SANITIZERS
  "Build the flight tests once more under ASan + UBSan (ctest flight_tests_sanitizers)" ON)
if(PINPOINT_FLIGHT_SANITIZERS)
  # The sub-build's own jobs (its ninja would otherwise start cores + 2 compilers).
  set(PINPOINT_FLIGHT_SANITIZERS_JOBS 2 CACHE STRING "Parallel jobs of the flight-sanitizers sub-build")
  set(_dir ${CMAKE_BINARY_DIR}/flight-sanitizers)
  set(_san "-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer")
  ExternalProject_Add(flight_sanitizers
    SOURCE_DIR ${PROJECT_SOURCE_DIR}
    BINARY_DIR ${_dir}
    CMAKE_ARGS -DPINPOINT_FLIGHT_ONLY=ON -DPINPOINT_FLIGHT_HOST_TESTS=ON -DPINPOINT_BUILD_BENCHMARKS=OFF
               -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS=${_san}
               -DCMAKE_EXE_LINKER_FLAGS=-fsanitize=address,undefined
    BUILD_COMMAND ${CMAKE_COMMAND} --build ${_dir} --parallel ${PINPOINT_FLIGHT_SANITIZERS_JOBS}
    INSTALL_COMMAND ""
    BUILD_ALWAYS ON)
  add_test(NAME flight_tests_sanitizers COMMAND ${CMAKE_CTEST_COMMAND} --test-dir ${_dir} --output-on-failure --no-tests=error)
  set_tests_properties(flight_tests_sanitizers PROPERTIES TIMEOUT 900 ENVIRONMENT
    "ASAN_OPTIONS=detect_leaks=1:halt_on_error=1:abort_on_error=1:strict_string_checks=1;UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")
endif()

# Cross builds of the same sources (this repository, flight only) and their hash checks.
# A missing cross compiler or emulator does not skip the check: the test is registered
# as failing, with the reason.
set(_toolchains ${PROJECT_SOURCE_DIR}/cmake/toolchains)

# A hosted Linux cross target under qemu-user: its flight-only sub-build (flight_hash,
# flight_computer) in flight-<id>, the test flight_hash_<id> against the host's hash, and
# PINPOINT_<ID>_FLIGHT_COMPUTER for the rig's test (tools/CMakeLists.txt). The compiler
# and emulator are cached as PINPOINT_<ID>_CXX and PINPOINT_QEMU_<ID>.
function(pinpoint_flight_linux_target id cxx qemu packages)
  string(TOUPPER ${id} ID)
  find_program(PINPOINT_${ID}_CXX ${cxx})
  find_program(PINPOINT_QEMU_${ID} ${qemu})
  if(NOT (PINPOINT_${ID}_CXX AND PINPOINT_QEMU_${ID}))
    message(WARNING "flight: ${cxx} or ${qemu} not found: flight_hash_${id} is registered as a "
      "FAILING test (install ${packages})")
    add_test(NAME flight_hash_${id} COMMAND ${CMAKE_COMMAND} -E echo "${id} cross compiler or ${qemu} missing")
    set_tests_properties(flight_hash_${id} PROPERTIES WILL_FAIL ON)
    return()
  endif()
  set(_dir ${CMAKE_BINARY_DIR}/flight-${id})
  ExternalProject_Add(flight_${id}
    SOURCE_DIR ${PROJECT_SOURCE_DIR}
    BINARY_DIR ${_dir}
    CMAKE_ARGS -DPINPOINT_FLIGHT_ONLY=ON -DCMAKE_BUILD_TYPE=${CMAKE_BUILD_TYPE}
               -DCMAKE_TOOLCHAIN_FILE=${_toolchains}/${id}-linux-gnu.cmake
    BUILD_COMMAND ${CMAKE_COMMAND} --build ${_dir} --target flight_hash flight_computer
    INSTALL_COMMAND ""
    BUILD_ALWAYS ON
    BUILD_BYPRODUCTS ${_dir}/flight/flight_hash ${_dir}/bin/flight_computer)
  set(PINPOINT_${ID}_FLIGHT_COMPUTER ${_dir}/bin/flight_computer CACHE INTERNAL "")
  add_test(NAME flight_hash_${id} COMMAND ${CMAKE_COMMAND}
    -DREFERENCE=$<TARGET_FILE:flight_hash>
    "-DCANDIDATE=${PINPOINT_QEMU_${ID}};${_dir}/flight/flight_hash"
    -P ${_compare})
endfunction()

pinpoint_flight_linux_target(aarch64 aarch64-linux-gnu-g++ qemu-aarch64 "g++-aarch64-linux-gnu qemu-user")
# Big-endian: 32-bit PowerPC (-mcpu=750, the RAD750's core) under qemu-ppc.
pinpoint_flight_linux_target(powerpc powerpc-linux-gnu-g++ qemu-ppc "g++-powerpc-linux-gnu qemu-user")
# Big-endian: 32-bit SPARC V8 (-mcpu=leon3, the LEON3/LEON4 of ESA missions) under
# qemu-sparc32plus (cmake/toolchains/sparc-linux-gnu.cmake: what is V8 and what is not).
pinpoint_flight_linux_target(sparc sparc64-linux-gnu-g++ qemu-sparc32plus
  "g++-sparc64-linux-gnu g++-12-multilib-sparc64-linux-gnu qemu-user")
if(TARGET flight_sparc)
  add_test(NAME flight_sparc_objects_are_v8 COMMAND ${CMAKE_COMMAND}
    -DDIR=${CMAKE_BINARY_DIR}/flight-sparc/flight -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/check_sparc_v8.cmake)
endif()

find_program(PINPOINT_ARM_EABI_CXX arm-none-eabi-g++)
find_program(PINPOINT_QEMU_SYSTEM_ARM qemu-system-arm)
if(PINPOINT_ARM_EABI_CXX AND PINPOINT_QEMU_SYSTEM_ARM)
  set(_dir ${CMAKE_BINARY_DIR}/flight-cortex-m7)
  ExternalProject_Add(flight_cortex_m7
    SOURCE_DIR ${PROJECT_SOURCE_DIR}
    BINARY_DIR ${_dir}
    CMAKE_ARGS -DPINPOINT_FLIGHT_ONLY=ON -DCMAKE_BUILD_TYPE=${CMAKE_BUILD_TYPE}
               -DCMAKE_TOOLCHAIN_FILE=${_toolchains}/cortex-m7.cmake
    BUILD_COMMAND ${CMAKE_COMMAND} --build ${_dir} --target flight_hash
    INSTALL_COMMAND ""
    BUILD_ALWAYS ON
    BUILD_BYPRODUCTS ${_dir}/flight/flight_hash.elf)
  add_test(NAME flight_hash_cortex_m7 COMMAND ${CMAKE_COMMAND}
    -DREFERENCE=$<TARGET_FILE:flight_hash>
    "-DCANDIDATE=${PINPOINT_QEMU_SYSTEM_ARM};-machine;mps2-an500;-cpu;cortex-m7;-nographic;-monitor;none;-serial;none;-semihosting-config;enable=on,target=native;-kernel;${_dir}/flight/flight_hash.elf"
    -P ${_compare})
  set_tests_properties(flight_hash_cortex_m7 PROPERTIES TIMEOUT 300)
else()
  message(WARNING "flight: arm-none-eabi-g++ or qemu-system-arm not found: "
    "flight_hash_cortex_m7 is registered as a FAILING test (install gcc-arm-none-eabi "
    "libnewlib-arm-none-eabi qemu-system-arm)")
  add_test(NAME flight_hash_cortex_m7 COMMAND ${CMAKE_COMMAND} -E echo
    "arm-none-eabi toolchain or qemu-system-arm missing")
  set_tests_properties(flight_hash_cortex_m7 PROPERTIES WILL_FAIL ON)
endif()

# Worst-case stack depth of init/reset/step (and the link's decoder) on aarch64 and
# Cortex-M7 from GCC's -fstack-usage/-fcallgraph-info call graphs (tools/stack_usage.sh:
# its own flight-only builds stack-aarch64 and stack-cortex-m7, about 20 s; budget
# 32 KiB - sizeof(GuidanceF32), spec §11.1). Fails on recursion, dynamic frames,
# unresolved indirect calls or a chain over the budget.
find_program(PINPOINT_PYTHON3 python3)
if(PINPOINT_AARCH64_CXX AND PINPOINT_QEMU_AARCH64 AND PINPOINT_ARM_EABI_CXX AND PINPOINT_PYTHON3)
  add_test(NAME flight_stack_bounds
    COMMAND bash ${PROJECT_SOURCE_DIR}/tools/stack_usage.sh ${CMAKE_BINARY_DIR})
  set_tests_properties(flight_stack_bounds PROPERTIES TIMEOUT 600)
else()
  add_test(NAME flight_stack_bounds COMMAND ${CMAKE_COMMAND} -E echo
    "aarch64-linux-gnu-g++, qemu-aarch64, arm-none-eabi-g++ or python3 missing")
  set_tests_properties(flight_stack_bounds PROPERTIES WILL_FAIL ON)
endif()
