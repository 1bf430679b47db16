# The one `pinpoint` executable: thin subcommands over the libraries.
add_executable(pinpoint
  main.cpp
  progress.cpp
  cmd_eval.cpp
  cmd_sim.cpp
  cmd_config.cpp
  run_setup.cpp
)
target_link_libraries(pinpoint PRIVATE pinpoint_sim CLI11::CLI11 Threads::Threads nlohmann_json::nlohmann_json)
target_include_directories(pinpoint PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
pinpoint_warnings(pinpoint)
set_target_properties(pinpoint PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
include(${PROJECT_SOURCE_DIR}/tests/test_cli.cmake)
