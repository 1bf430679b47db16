# sim/: the world. Dynamics, dispersions, reward, sensors, the environment a guidance
# law or a trainer drives, the ZEM/ZEV baseline and the Monte Carlo runner.
add_library(pinpoint_sim STATIC
  config.cpp
  dynamics.cpp
  scenario.cpp
  reward.cpp
  altimeter.cpp
  environment.cpp
  zemzev.cpp
  monte_carlo.cpp
  results_io.cpp
  record_wire.cpp
)
target_include_directories(pinpoint_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pinpoint_sim PUBLIC pinpoint_common Eigen3::Eigen Threads::Threads
  PRIVATE nlohmann_json::nlohmann_json)
pinpoint_warnings(pinpoint_sim)

pinpoint_add_test(NAME test_config SOURCES test_config.cpp LIBS pinpoint_sim)
pinpoint_add_test(NAME test_dynamics SOURCES test_dynamics.cpp LIBS pinpoint_sim)
pinpoint_add_test(NAME test_scenario SOURCES test_scenario.cpp LIBS pinpoint_sim)
pinpoint_add_test(NAME test_reward SOURCES test_reward.cpp LIBS pinpoint_sim)
pinpoint_add_test(NAME test_altimeter SOURCES test_altimeter.cpp LIBS pinpoint_sim)
pinpoint_add_test(NAME test_environment SOURCES test_environment.cpp LIBS pinpoint_sim)
pinpoint_add_test(NAME test_zemzev SOURCES test_zemzev.cpp LIBS pinpoint_sim)
pinpoint_add_test(NAME test_frame_recorder SOURCES test_frame_recorder.cpp LIBS pinpoint_sim)
pinpoint_add_test(NAME test_shadow_guidance SOURCES test_shadow_guidance.cpp LIBS pinpoint_sim)
pinpoint_add_test(NAME test_monte_carlo SOURCES test_monte_carlo.cpp LIBS pinpoint_sim)
pinpoint_add_test(NAME test_results_io SOURCES test_results_io.cpp LIBS pinpoint_sim)
pinpoint_add_test(NAME test_record_wire SOURCES test_record_wire.cpp LIBS pinpoint_sim)
pinpoint_add_benchmark(NAME bench_sim SOURCES bench_sim.cpp LIBS pinpoint_sim)

add_subdirectory(terrain)
add_subdirectory(optimal)
add_subdirectory(camera)

# The assembled world (terrain + renderer + sensors) over the parts above.
add_library(pinpoint_world STATIC world.cpp)
target_link_libraries(pinpoint_world PUBLIC pinpoint_camera pinpoint_terrain pinpoint_sim)
pinpoint_warnings(pinpoint_world)
pinpoint_add_test(NAME test_world SOURCES test_world.cpp LIBS pinpoint_world)
