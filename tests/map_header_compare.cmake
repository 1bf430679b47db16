# The committed TRN map header is reproducible: `pinpoint map` with the command its
# provenance line names, run in a fresh working folder, writes the same bytes.
#   cmake -DPINPOINT=... -DSRC=<source dir> -DOUT=<work dir> -DHEADER=flight/generated/X.hpp -P map_header_compare.cmake
file(REMOVE_RECURSE "${OUT}")
file(MAKE_DIRECTORY "${OUT}/flight/generated")
execute_process(COMMAND ${PINPOINT} map --out ${HEADER}
  WORKING_DIRECTORY "${OUT}" RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "pinpoint map failed (${rc}):\n${out}${err}")
endif()
file(READ "${SRC}/${HEADER}" committed)
file(READ "${OUT}/${HEADER}" fresh)
if(NOT committed STREQUAL fresh)
  message(FATAL_ERROR "the map written by `pinpoint map --out ${HEADER}` (${OUT}/${HEADER}) differs from the "
    "committed ${SRC}/${HEADER}; diff them to see where")
endif()
string(LENGTH "${committed}" n)
message(STATUS "pinpoint map reproduces ${HEADER} (${n} bytes)")
