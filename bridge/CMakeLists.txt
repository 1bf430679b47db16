# bridge/: the adapters between the world (sim/) and the flight module (flight/).
#
# pinpoint_bridge: the conversions both sides share - a world observation to the flight
# inputs and a flight command to a world command (flight_inputs), the flight
# configuration derived from the world's (flight_config). The trainer uses it too.
add_library(pinpoint_bridge STATIC flight_inputs.cpp flight_config.cpp flight_fault.cpp)
target_include_directories(pinpoint_bridge PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pinpoint_bridge PUBLIC pinpoint_sim pinpoint_flight)
pinpoint_warnings(pinpoint_bridge)

pinpoint_add_test(NAME test_bridge_flight_inputs SOURCES test_bridge_flight_inputs.cpp LIBS pinpoint_bridge)
pinpoint_add_test(NAME test_bridge_flight_config SOURCES test_bridge_flight_config.cpp LIBS pinpoint_bridge)
pinpoint_add_test(NAME test_bridge_flight_fault SOURCES test_bridge_flight_fault.cpp
  LIBS pinpoint_bridge pinpoint_flight_weights)

# pinpoint_guidance: the flight executive behind sim/guidance.hpp - in-process with the
# shipped header or a weight blob (flight_policy) - and the rig's simulator side (hil/: the
# link and HilGuidance). Choosing a guidance by name is app/'s (guidance_setup).
add_library(pinpoint_guidance STATIC
  flight_policy.cpp
  hil/flight_link.cpp
  hil/hil_guidance.cpp
)
target_link_libraries(pinpoint_guidance PUBLIC pinpoint_bridge pinpoint_world pinpoint_flight pinpoint_flight_link
  PRIVATE pinpoint_flight_weights Threads::Threads)
pinpoint_warnings(pinpoint_guidance)

pinpoint_add_test(NAME test_bridge_flight_policy SOURCES test_bridge_flight_policy.cpp
  LIBS pinpoint_guidance pinpoint_flight_weights)
pinpoint_add_test(NAME test_hil SOURCES test_hil.cpp LIBS pinpoint_guidance pinpoint_nav)
if(TARGET test_hil)
  target_compile_definitions(test_hil PRIVATE PINPOINT_FLIGHT_COMPUTER="$<TARGET_FILE:flight_computer>")
  add_dependencies(test_hil flight_computer)
endif()
