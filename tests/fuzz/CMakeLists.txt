# tests/fuzz/: fuzz targets (libFuzzer's LLVMFuzzerTestOneInput) of the inputs that come
# from outside the program: the rig link byte stream, the flight weight blob, training
# checkpoints, TOML configurations and scenario CSVs. In this build each is linked with
# the plain mutation driver (driver.cpp, no coverage feedback) and run by ctest
# fuzz_<name> for a fixed number of executions with a fixed seed from its seed corpus
# (corpus/<name>/, written by fuzz_make_corpus). The libFuzzer + ASan/UBSan builds of the
# flight targets and the long runs: tools/fuzz.sh.
if(NOT PINPOINT_BUILD_TESTS)
  return()
endif()

set(_fz ${CMAKE_CURRENT_SOURCE_DIR})
set(PINPOINT_FUZZ_CI_RUNS 10000 CACHE STRING "executions per fuzz_<name> ctest")

# pinpoint_fuzz_target(name MAX_LEN bytes LIBS lib...): fuzz_<name> and its ctest.
function(pinpoint_fuzz_target name)
  cmake_parse_arguments(F "" "MAX_LEN" "LIBS" ${ARGN})
  add_executable(fuzz_${name} ${_fz}/fuzz_${name}.cpp ${_fz}/driver.cpp)
  target_link_libraries(fuzz_${name} PRIVATE ${F_LIBS})
  target_include_directories(fuzz_${name} PRIVATE ${_fz} ${PROJECT_SOURCE_DIR})
  pinpoint_warnings(fuzz_${name})
  set_target_properties(fuzz_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set(_crash ${CMAKE_CURRENT_BINARY_DIR}/crashes/${name})
  file(MAKE_DIRECTORY ${_crash})
  add_test(NAME fuzz_${name} COMMAND fuzz_${name} --runs ${PINPOINT_FUZZ_CI_RUNS} --seed 1
    --corpus ${_fz}/corpus/${name} --max-len ${F_MAX_LEN} --crash-dir ${_crash})
  set_tests_properties(fuzz_${name} PROPERTIES TIMEOUT 120
    PASS_REGULAR_EXPRESSION "fuzz done: [0-9]+ executions.* 0 findings")
endfunction()

pinpoint_fuzz_target(link MAX_LEN 4096 LIBS pinpoint_flight_link)
pinpoint_fuzz_target(weight_blob MAX_LEN 1024 LIBS pinpoint_flight pinpoint_flight_weights)
pinpoint_fuzz_target(checkpoint MAX_LEN 8192 LIBS pinpoint_train)
pinpoint_fuzz_target(config MAX_LEN 8192 LIBS pinpoint_train pinpoint_sim)
pinpoint_fuzz_target(scenario MAX_LEN 4096 LIBS pinpoint_sim)

# The seed corpora from the project's encoders (run by hand after a format change).
add_executable(fuzz_make_corpus ${_fz}/make_corpus.cpp)
target_link_libraries(fuzz_make_corpus PRIVATE pinpoint_train pinpoint_sim pinpoint_flight_link)
target_include_directories(fuzz_make_corpus PRIVATE ${PROJECT_SOURCE_DIR})
pinpoint_warnings(fuzz_make_corpus)
set_target_properties(fuzz_make_corpus PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

# The checkpoint target once more with a real-size checkpoint among its seeds (an agent of
# the tiny state configuration, 0.5 MB: generated at test time, not committed), so that
# mutations also reach restore() behind matching sizes.
set(_real ${CMAKE_CURRENT_BINARY_DIR}/corpus_real/checkpoint)
add_test(NAME fuzz_checkpoint_real_seed COMMAND fuzz_make_corpus --real-checkpoint ${_real})
set_tests_properties(fuzz_checkpoint_real_seed PROPERTIES FIXTURES_SETUP fuzz_real_checkpoint)
add_test(NAME fuzz_checkpoint_real COMMAND fuzz_checkpoint --runs ${PINPOINT_FUZZ_CI_RUNS} --seed 1
  --corpus ${_fz}/corpus/checkpoint --corpus ${_real} --max-len 600000
  --crash-dir ${CMAKE_CURRENT_BINARY_DIR}/crashes/checkpoint)
set_tests_properties(fuzz_checkpoint_real PROPERTIES TIMEOUT 120 FIXTURES_REQUIRED fuzz_real_checkpoint
  PASS_REGULAR_EXPRESSION "fuzz done: [0-9]+ executions.* 0 findings")

# Regression tests of the fuzz findings (ctest fuzz_regressions.*), undefined behaviour fatal.
pinpoint_add_test(NAME test_fuzz_regressions SOURCES fuzz/test_fuzz_regressions.cpp
  LIBS pinpoint_flight pinpoint_flight_weights)
target_compile_options(test_fuzz_regressions PRIVATE -fsanitize=signed-integer-overflow -fno-sanitize-recover=all)
target_link_options(test_fuzz_regressions PRIVATE -fsanitize=signed-integer-overflow)
