# The shipped weight header is reproducible: re-exports the committed checkpoint with the
# command its provenance line names, from a working folder laid out like the repository
# (docs/ linked, flight/generated/ fresh), and compares the result with the committed
# header byte for byte - all but the `// source commit:` line, which names the commit
# that ran the export and so changes with every commit.
#   cmake -DPINPOINT=... -DSRC=<source dir> -DOUT=<work dir> -DCHECKPOINT=docs/... -DHEADER=flight/generated/X.hpp
#         -DSIMD=<this build's instruction set: x86-64-v3 or baseline>
#         -P reexport_compare.cmake
file(REMOVE_RECURSE "${OUT}")
file(MAKE_DIRECTORY "${OUT}/flight/generated")
file(CREATE_LINK "${SRC}/docs" "${OUT}/docs" SYMBOLIC)
execute_process(COMMAND ${PINPOINT} export --checkpoint ${CHECKPOINT} --out ${HEADER} --arith fixed
  WORKING_DIRECTORY "${OUT}" RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "export failed (${rc}):\n${out}${err}")
endif()
file(READ "${SRC}/${HEADER}" committed)
file(READ "${OUT}/${HEADER}" fresh)
string(REGEX REPLACE "// source commit: [^\n]*\n" "" committed_cut "${committed}")
string(REGEX REPLACE "// source commit: [^\n]*\n" "" fresh_cut "${fresh}")
# The measured action errors come from the trainer's and simulator's floating point,
# whose bits depend on the host instruction set (cmake/PinpointSimd.cmake): compared
# only when this build has the set the header was measured with (SIMD).
set(note "")
if(NOT committed MATCHES "host instruction set ${SIMD}\\)")
  string(REGEX REPLACE "// measured on [^\n]*\n" "" committed_cut "${committed_cut}")
  string(REGEX REPLACE "// measured on [^\n]*\n" "" fresh_cut "${fresh_cut}")
  set(note "; the measured-errors line not compared: the header was measured on another instruction set than this build's ${SIMD}")
endif()
if(NOT committed_cut STREQUAL fresh_cut)
  message(FATAL_ERROR "re-exported header ${OUT}/${HEADER} differs from the committed ${SRC}/${HEADER} "
    "(source commit line excluded); diff them to see where")
endif()
string(LENGTH "${committed}" n)
message(STATUS "re-export of ${CHECKPOINT} reproduces ${HEADER} (${n} bytes, the source commit line aside${note})")
