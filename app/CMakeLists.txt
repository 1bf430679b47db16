# app/: the composition root - the guidance a run flies, by the name the command line or
# the Python module gives (guidance_setup: every guidance law, the shipped header, a
# training checkpoint through ground/train, a weight blob). It sits above bridge/, sim/,
# nav/ and ground/, which it wires together, and below tools/ and python/, its callers.
add_library(pinpoint_app STATIC world_cache.cpp guidance_setup.cpp checkpoint_selection.cpp)
target_include_directories(pinpoint_app PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pinpoint_app PUBLIC pinpoint_guidance pinpoint_world pinpoint_optimal pinpoint_nav
  PRIVATE pinpoint_train pinpoint_flight_weights)
pinpoint_warnings(pinpoint_app)

pinpoint_add_test(NAME test_app_world_cache SOURCES test_app_world_cache.cpp LIBS pinpoint_app)
pinpoint_add_test(NAME test_app_checkpoint_selection SOURCES test_app_checkpoint_selection.cpp
  LIBS pinpoint_app pinpoint_train)
