# common/: what every host module uses - the random generator, the input error, number
# formatting, reading a whole file, writing files and output folders atomically, the CSV
# dialect, the TOML parameter tables. Depends on nothing else in the repository.
add_library(pinpoint_common STATIC rng.cpp format.cpp file.cpp output_files.cpp csv.cpp toml_table.cpp)
target_include_directories(pinpoint_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pinpoint_common PRIVATE tomlplusplus::tomlplusplus)
pinpoint_warnings(pinpoint_common)

pinpoint_add_test(NAME test_rng SOURCES test_rng.cpp LIBS pinpoint_common)
pinpoint_add_test(NAME test_common SOURCES test_common.cpp LIBS pinpoint_common)
pinpoint_add_test(NAME test_output_files SOURCES test_output_files.cpp LIBS pinpoint_common)
pinpoint_add_test(NAME test_csv SOURCES test_csv.cpp LIBS pinpoint_common)
pinpoint_add_test(NAME test_wire_bytes SOURCES test_wire_bytes.cpp LIBS pinpoint_common)

# The processes of a run over MPI (processes.hpp's interface, beside it: eval, train and
# select use it alike), built only when MPI is found; the rest of the code sees the
# interface only.
if(MPI_CXX_FOUND)
  add_library(pinpoint_mpi_processes STATIC mpi_processes.cpp)
  target_include_directories(pinpoint_mpi_processes PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(pinpoint_mpi_processes PUBLIC MPI::MPI_CXX)
  target_compile_definitions(pinpoint_mpi_processes PUBLIC PINPOINT_HAVE_MPI=1)
  pinpoint_warnings(pinpoint_mpi_processes)

  # Run under mpirun with 1, 2 and 3 ranks (not gtest_discover_tests: the ranks must start together).
  if(PINPOINT_BUILD_TESTS)
    add_executable(test_mpi_processes ${PROJECT_SOURCE_DIR}/tests/test_mpi_processes.cpp)
    target_link_libraries(test_mpi_processes PRIVATE pinpoint_mpi_processes GTest::gtest GTest::gtest_main)
    pinpoint_warnings(test_mpi_processes)
    foreach(n 1 2 3)
      add_test(NAME mpi.processes_np${n} COMMAND ${PINPOINT_MPIRUN} -np ${n} $<TARGET_FILE:test_mpi_processes>)
      set_tests_properties(mpi.processes_np${n} PROPERTIES TIMEOUT 120 PROCESSORS ${n})
    endforeach()
  endif()

  # The communication term of the scaling model: run under mpirun (never by ctest).
  if(PINPOINT_BUILD_BENCHMARKS)
    add_executable(bench_mpi ${PROJECT_SOURCE_DIR}/tests/bench_mpi.cpp)
    target_link_libraries(bench_mpi PRIVATE pinpoint_mpi_processes)
    pinpoint_warnings(bench_mpi)
    set_target_properties(bench_mpi PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
  endif()
endif()
