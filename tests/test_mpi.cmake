# The MPI tests of `pinpoint` (included by tools/CMakeLists.txt when MPI is found): eval
# over 1, 2 and 3 ranks gives the same files, train over 2 ranks the run of one process
# with the same update_shards (with a --resume), and a killed rank stops the run with the
# checkpoint whole, and ranks started with different arguments are refused. Small
# batches: seconds each.
if(PINPOINT_BUILD_TESTS AND MPI_CXX_FOUND)
  string(JOIN ";" _mpirun ${PINPOINT_MPIRUN})
  foreach(what eval train)
    add_test(NAME mpi.${what}_matches_one_process COMMAND ${CMAKE_COMMAND} -DPINPOINT=$<TARGET_FILE:pinpoint>
      "-DMPIRUN=${_mpirun}" -DOUT=${PROJECT_BINARY_DIR}/mpi_test_out/${what} -DSRC=${PROJECT_SOURCE_DIR}
      -DWHAT=${what} -P ${PROJECT_SOURCE_DIR}/tests/mpi_compare.cmake)
    set_tests_properties(mpi.${what}_matches_one_process PROPERTIES TIMEOUT 300 PROCESSORS 2)
  endforeach()
  add_test(NAME mpi.train_rank_killed COMMAND bash ${PROJECT_SOURCE_DIR}/tests/mpi_kill.sh $<TARGET_FILE:pinpoint>
    ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/mpi_test_out/kill ${PINPOINT_MPIRUN})
  set_tests_properties(mpi.train_rank_killed PROPERTIES TIMEOUT 180 PROCESSORS 2)
  add_test(NAME mpi.ranks_with_other_arguments_refused COMMAND bash ${PROJECT_SOURCE_DIR}/tests/mpi_mismatch.sh
    $<TARGET_FILE:pinpoint> ${PROJECT_BINARY_DIR}/mpi_test_out/mismatch ${PINPOINT_MPIRUN})
  set_tests_properties(mpi.ranks_with_other_arguments_refused PROPERTIES TIMEOUT 60 PROCESSORS 2)
endif()
