# The flight objects of the SPARC build are SPARC V8 (LEON3) code: ELF e_machine EM_SPARC
# (2). The assembler marks an object EM_SPARC32PLUS (18) as soon as it holds one V9
# instruction, which a LEON cannot execute (the C library linked for qemu is V8+:
# cmake/toolchains/sparc-linux-gnu.cmake).
#   cmake -DDIR=<flight-sparc>/flight -P check_sparc_v8.cmake
file(GLOB_RECURSE objs ${DIR}/CMakeFiles/pinpoint_flight.dir/*.o ${DIR}/CMakeFiles/pinpoint_flight_link.dir/*.o)
if(NOT objs)
  message(FATAL_ERROR "no flight objects under ${DIR} (build flight_sparc first)")
endif()
foreach(o ${objs})
  file(READ ${o} machine OFFSET 18 LIMIT 2 HEX)
  if(NOT machine STREQUAL "0002")
    message(FATAL_ERROR "${o}: ELF e_machine 0x${machine}, not EM_SPARC (V8): it holds code a LEON cannot run")
  endif()
  message(STATUS "${o}: EM_SPARC (V8)")
endforeach()
