# Weight export: seeded random weight sets, quantisation with the flight module's own
# fixed-point functions, and the generated header under flight/generated/.
add_library(pinpoint_export STATIC weights_header.cpp map_header.cpp)
target_include_directories(pinpoint_export PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pinpoint_export PUBLIC pinpoint_flight_headers PRIVATE pinpoint_sim pinpoint_common)
pinpoint_warnings(pinpoint_export)

pinpoint_add_test(NAME test_export_weights SOURCES test_export_weights.cpp
  LIBS pinpoint_export pinpoint_flight pinpoint_flight_weights)
pinpoint_add_test(NAME test_map_header SOURCES test_map_header.cpp
  LIBS pinpoint_export pinpoint_flight pinpoint_flight_weights)
