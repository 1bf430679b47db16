cmake_minimum_required(VERSION 3.20)
project(pinpoint VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# The flight module builds alone for the cross targets (no simulator, no host libraries).
option(PINPOINT_FLIGHT_ONLY "Build only flight/ (cross-compilation of the guidance module)" OFF)
option(PINPOINT_BUILD_TESTS "Build the test suite" ON)
option(PINPOINT_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(PinpointWarnings)
if(NOT PINPOINT_FLIGHT_ONLY)
  include(PinpointSimd)
endif()

# Optional: the Python module (python/) when Python 3 and pybind11 are found. Decided
# before any library is defined: the module is a shared object linking the static
# libraries, so they are all built position-independent then.
option(PINPOINT_WITH_PYTHON "Build the Python module pinpoint (python/) when Python 3 and pybind11 are found" ON)
if(NOT PINPOINT_FLIGHT_ONLY AND PINPOINT_WITH_PYTHON)
  # Debian's python3-pybind11 and python3-numpy belong to the system interpreter, not to
  # whichever python3 comes first on PATH (a pyenv or a virtualenv).
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The interpreter the Python module is built for")
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module)
  if(Python3_FOUND)
    find_package(pybind11 CONFIG)
  endif()
  if(pybind11_FOUND)
    set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  else()
    message(STATUS "Python module: not built (needs Python 3 with its headers and pybind11: tools/deps.sh test)")
  endif()
endif()

if(PINPOINT_FLIGHT_ONLY AND PINPOINT_BUILD_TESTS)
  enable_testing()  # the flight-only host builds (flight-sanitizers, coverage) run their tests from the top
endif()
add_subdirectory(flight)

if(NOT PINPOINT_FLIGHT_ONLY)
  find_package(Threads REQUIRED)
  find_package(Eigen3 3.4 REQUIRED NO_MODULE)
  find_package(tomlplusplus REQUIRED)
  find_package(nlohmann_json 3 REQUIRED)
  find_package(CLI11 REQUIRED)
  # Optional: with MPI, `mpirun -np N pinpoint eval|train` splits the work over the ranks
  # (common/mpi_processes); without it the same code runs as one process.
  option(PINPOINT_WITH_MPI "Build the MPI split of eval and train when MPI is found" ON)
  if(PINPOINT_WITH_MPI)
    find_package(MPI COMPONENTS CXX)
  endif()
  if(MPI_CXX_FOUND)
    # How the tests launch ranks (Open MPI's mpirun): more ranks than cores, as root in a
    # container, and shared memory without the single-copy mechanism that containers deny.
    set(PINPOINT_MPIRUN ${MPIEXEC_EXECUTABLE} --oversubscribe --allow-run-as-root --mca btl self,vader
        --mca btl_vader_single_copy_mechanism none CACHE STRING "mpirun and its options for the MPI tests")
  endif()
  if(PINPOINT_BUILD_TESTS)
    enable_testing()
    find_package(GTest REQUIRED)
    include(GoogleTest)
    # The repository stands alone: no path outside it, only sections docs/specification.md has.
    add_test(NAME docs_self_contained
             COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -P ${PROJECT_SOURCE_DIR}/tests/check_docs.cmake)
    # Includes run one way: no folder includes one above it (docs/architecture.md's order).
    add_test(NAME include_layers
             COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -P ${PROJECT_SOURCE_DIR}/tests/check_layers.cmake)
    # The C++ sources in the checked-in style (.clang-format; clang-format 14 exactly: other
    # versions format differently).
    find_program(PINPOINT_CLANG_FORMAT NAMES clang-format-14)
    add_test(NAME format_check
             COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DCLANG_FORMAT=${PINPOINT_CLANG_FORMAT}
                     -P ${PROJECT_SOURCE_DIR}/tests/check_format.cmake)
  endif()
  if(PINPOINT_BUILD_BENCHMARKS)
    find_package(benchmark REQUIRED)
  endif()
  include(PinpointTesting)

  add_subdirectory(common)
  add_subdirectory(sim)
  add_subdirectory(nav)
  add_subdirectory(bridge)
  add_subdirectory(ground)
  add_subdirectory(app)
  add_subdirectory(tools)
  if(pybind11_FOUND)
    add_subdirectory(python)
  endif()
  add_subdirectory(tests/fuzz)  # fuzz targets and their ctests fuzz_<name> (tools/fuzz.sh: the long runs)
endif()
