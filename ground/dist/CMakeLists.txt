# ground/dist/: the processes of a run over MPI (common/processes.hpp's interface), built
# only when MPI is found; the rest of the code sees the interface only.
add_library(pinpoint_dist STATIC mpi_processes.cpp)
target_include_directories(pinpoint_dist PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pinpoint_dist PUBLIC MPI::MPI_CXX)
target_compile_definitions(pinpoint_dist PUBLIC PINPOINT_HAVE_MPI=1)
pinpoint_warnings(pinpoint_dist)

# Run under mpirun with 1, 2 and 3 ranks (not gtest_discover_tests: the ranks must start together).
if(PINPOINT_BUILD_TESTS)
  add_executable(test_mpi_processes ${PROJECT_SOURCE_DIR}/tests/test_mpi_processes.cpp)
  target_link_libraries(test_mpi_processes PRIVATE pinpoint_dist GTest::gtest GTest::gtest_main)
  pinpoint_warnings(test_mpi_processes)
  foreach(n 1 2 3)
    add_test(NAME mpi.processes_np${n} COMMAND ${PINPOINT_MPIRUN} -np ${n} $<TARGET_FILE:test_mpi_processes>)
    set_tests_properties(mpi.processes_np${n} PROPERTIES TIMEOUT 120 PROCESSORS ${n})
  endforeach()
endif()

# The communication term of the scaling model: run under mpirun (never by ctest).
if(PINPOINT_BUILD_BENCHMARKS)
  add_executable(bench_mpi ${PROJECT_SOURCE_DIR}/tests/bench_mpi.cpp)
  target_link_libraries(bench_mpi PRIVATE pinpoint_dist)
  pinpoint_warnings(bench_mpi)
  set_target_properties(bench_mpi PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
endif()
