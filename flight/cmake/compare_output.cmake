# cmake -DREFERENCE=<host program> -DCANDIDATE=<command;args> -P compare_output.cmake
# Runs both, fails unless both succeed and print the same "flight_hash ..." line.
execute_process(COMMAND ${REFERENCE} OUTPUT_VARIABLE ref ERROR_VARIABLE ref_err
  RESULT_VARIABLE ref_rc TIMEOUT 120)
execute_process(COMMAND ${CANDIDATE} OUTPUT_VARIABLE cand ERROR_VARIABLE cand_err
  RESULT_VARIABLE cand_rc TIMEOUT 280)
string(REGEX MATCH "flight_hash f32 [0-9a-f]+ q15 [0-9a-f]+ f32mon [0-9a-f]+ q15mon [0-9a-f]+ steps [0-9]+" ref_line "${ref}")
string(REGEX MATCH "flight_hash f32 [0-9a-f]+ q15 [0-9a-f]+ f32mon [0-9a-f]+ q15mon [0-9a-f]+ steps [0-9]+" cand_line
  "${cand}${cand_err}")
message(STATUS "reference (host): rc=${ref_rc} ${ref_line}")
message(STATUS "candidate       : rc=${cand_rc} ${cand_line}")
if(NOT ref_rc EQUAL 0 OR ref_line STREQUAL "")
  message(FATAL_ERROR "host reference run failed: ${ref}${ref_err}")
endif()
if(NOT cand_rc EQUAL 0 OR cand_line STREQUAL "")
  message(FATAL_ERROR "cross run failed (rc=${cand_rc}): ${cand}${cand_err}")
endif()
if(NOT ref_line STREQUAL cand_line)
  message(FATAL_ERROR "hash mismatch:\n  host:  ${ref_line}\n  cross: ${cand_line}")
endif()
message(STATUS "bit-identical")
