# ground/train/: the training toolchain around the learning core - observation adapters,
# the training environments, rollout workers, the Trainer (CSV log, checkpoints, resume),
# the state-mode policy, the export of a checkpoint to the flight weight header and a
# trained policy flown behind sim's Guidance interface (AgentGuidance).
add_library(pinpoint_train STATIC
  train_config.cpp
  obs_adapter.cpp
  env_factory.cpp
  agent.cpp
  policy_inputs.cpp
  collector.cpp
  collection_wire.cpp
  checkpoint.cpp
  trainer.cpp
  candidates.cpp
  export_policy.cpp
  agent_guidance.cpp
  diagnose.cpp
  readout.cpp
  weight_average.cpp
)
target_include_directories(pinpoint_train PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pinpoint_train PUBLIC pinpoint_bridge pinpoint_ppo pinpoint_nn pinpoint_export pinpoint_flight pinpoint_world pinpoint_optimal
  Threads::Threads)
target_compile_definitions(pinpoint_train PRIVATE PINPOINT_TRAIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  PINPOINT_SIMD_NAME="${PINPOINT_SIMD_EFFECTIVE}")
pinpoint_warnings(pinpoint_train)

pinpoint_add_test(NAME test_train_config SOURCES test_train_config.cpp LIBS pinpoint_train)
pinpoint_add_test(NAME test_train_obs SOURCES test_train_obs.cpp LIBS pinpoint_train)
pinpoint_add_test(NAME test_train_state_policy SOURCES test_train_state_policy.cpp LIBS pinpoint_train)
pinpoint_add_test(NAME test_train_collector SOURCES test_train_collector.cpp LIBS pinpoint_train)
pinpoint_add_test(NAME test_train_collection_wire SOURCES test_train_collection_wire.cpp LIBS pinpoint_train)
pinpoint_add_test(NAME test_train_resume SOURCES test_train_resume.cpp LIBS pinpoint_train)
pinpoint_add_test(NAME test_train_export SOURCES test_train_export.cpp LIBS pinpoint_train)
pinpoint_add_test(NAME test_train_agent_guidance SOURCES test_train_agent_guidance.cpp LIBS pinpoint_train)
pinpoint_add_test(NAME test_train_candidates SOURCES test_train_candidates.cpp LIBS pinpoint_train)
pinpoint_add_test(NAME test_train_diagnose SOURCES test_train_diagnose.cpp LIBS pinpoint_train)
pinpoint_add_test(NAME test_train_readout SOURCES test_train_readout.cpp LIBS pinpoint_train)
pinpoint_add_test(NAME test_train_weight_average SOURCES test_train_weight_average.cpp LIBS pinpoint_train)
pinpoint_add_benchmark(NAME bench_train SOURCES bench_train.cpp LIBS pinpoint_train)

# Command-line tests of `pinpoint train` / `pinpoint export` (the tool is defined later in
# tools/; generator expressions resolve at generate time). State mode, tiny episodes.
if(PINPOINT_BUILD_TESTS)
  set(_td ${PROJECT_SOURCE_DIR}/tests/data)
  set(_to ${PROJECT_BINARY_DIR}/cli_test_out/train)
  add_test(NAME cli.train_clean COMMAND ${CMAKE_COMMAND} -E rm -rf ${_to})
  pinpoint_cli_test(train_state EXIT 0 REGEX "2 updates done"
    ARGS train --mode state --config ${_td}/train_tiny.toml --out ${_to}/s --updates 2 FILE ${_to}/s/checkpoint.bin)
  pinpoint_cli_test(train_resume EXIT 0 REGEX "3 updates done" ARGS train --resume --out ${_to}/s --updates 3)
  pinpoint_cli_test(export_state_rejected EXIT 2 REGEX "cannot be exported"
    ARGS export --checkpoint ${_to}/s/checkpoint.bin --out ${_to}/w.hpp)
  pinpoint_cli_test(train_bad_mode EXIT 2 REGEX "mode 'pixels'" ARGS train --mode pixels --out ${_to}/b --updates 1)
  pinpoint_cli_test(train_bad_key EXIT 2 REGEX "train_bad_key.toml:3.*train.learning_rate"
    ARGS train --config ${_td}/train_bad_key.toml --out ${_to}/k --updates 1)
  pinpoint_cli_test(train_no_budget EXIT 2 REGEX "--updates N" ARGS train --out ${_to}/n)
  pinpoint_cli_test(diagnose_without_aux EXIT 2 REGEX "no auxiliary state head"
    ARGS diagnose --checkpoint ${_to}/s/checkpoint.bin --out ${_to}/diag)
  set_tests_properties(cli.train_clean PROPERTIES FIXTURES_SETUP train_clean)
  set_tests_properties(cli.train_state PROPERTIES FIXTURES_REQUIRED train_clean FIXTURES_SETUP train_run)
  set_tests_properties(cli.train_resume cli.export_state_rejected cli.diagnose_without_aux PROPERTIES FIXTURES_REQUIRED train_run)
endif()
