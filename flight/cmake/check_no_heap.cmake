# cmake -DNM=<nm> -DFILES=<lib;...> -P check_no_heap.cmake
# Fails if any object references an allocator or exception/RTTI runtime symbol.
if(NOT NM)
  message(FATAL_ERROR "nm not found")
endif()
execute_process(COMMAND ${NM} -u -C ${FILES} OUTPUT_VARIABLE undefined RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "nm failed on ${FILES}")
endif()
string(REGEX MATCHALL "[^\n]*(malloc|calloc|realloc|free|operator new|operator delete|__cxa_throw|__cxa_allocate_exception|typeinfo)[^\n]*"
  hits "${undefined}")
if(hits)
  message(FATAL_ERROR "heap/exception symbols referenced by the flight code:\n${hits}")
endif()
message(STATUS "no heap, exception or RTTI symbols in ${FILES}")
