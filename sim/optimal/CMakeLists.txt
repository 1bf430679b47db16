# sim/optimal/: the fuel-optimal descent (lossless convexification, a linear program on
# GLPK) and the failure-adaptive guidance that re-plans with it.
find_path(GLPK_INCLUDE_DIR glpk.h REQUIRED)
find_library(GLPK_LIBRARY glpk REQUIRED)

add_library(pinpoint_optimal STATIC fuel_optimal.cpp adaptive_guidance.cpp optimal_io.cpp)
target_include_directories(pinpoint_optimal SYSTEM PRIVATE ${GLPK_INCLUDE_DIR})
target_link_libraries(pinpoint_optimal PUBLIC pinpoint_sim PRIVATE ${GLPK_LIBRARY})
pinpoint_warnings(pinpoint_optimal)

pinpoint_add_test(NAME test_fuel_optimal SOURCES test_fuel_optimal.cpp LIBS pinpoint_optimal)
pinpoint_add_test(NAME test_adaptive_guidance SOURCES test_adaptive_guidance.cpp LIBS pinpoint_optimal)
pinpoint_add_test(NAME test_optimal_io SOURCES test_optimal_io.cpp LIBS pinpoint_optimal)
pinpoint_add_benchmark(NAME bench_optimal SOURCES bench_optimal.cpp LIBS pinpoint_optimal)
