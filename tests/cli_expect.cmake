# Runs one command line and checks its exit status and output.
#   cmake -DPROG=prog -DARGS="arg@@arg@@..." -DEXPECT_EXIT=2 -DEXPECT_REGEX="..." [-DEXPECT_FILE=path]
#         [-DEXPECT_NO_FILE=path] -P cli_expect.cmake
string(REPLACE "@@" ";" args "${ARGS}")
execute_process(COMMAND ${PROG} ${args} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
set(all "${out}${err}")
if(DEFINED EXPECT_EXIT AND NOT rc EQUAL EXPECT_EXIT)
  message(FATAL_ERROR "exit status ${rc}, expected ${EXPECT_EXIT}\n--- output ---\n${all}")
endif()
if(DEFINED EXPECT_REGEX AND NOT all MATCHES "${EXPECT_REGEX}")
  message(FATAL_ERROR "output does not match '${EXPECT_REGEX}'\n--- output ---\n${all}")
endif()
if(DEFINED EXPECT_FILE AND NOT EXISTS "${EXPECT_FILE}")
  message(FATAL_ERROR "expected file ${EXPECT_FILE} was not written\n--- output ---\n${all}")
endif()
if(DEFINED EXPECT_NO_FILE AND EXISTS "${EXPECT_NO_FILE}")
  message(FATAL_ERROR "file ${EXPECT_NO_FILE} must not exist after this run\n--- output ---\n${all}")
endif()
