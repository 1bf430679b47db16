# What the subcommands share besides the libraries: loading the configuration and
# recording the run, the progress line.
add_library(pinpoint_tools STATIC
  progress.cpp
  run_context.cpp
  run_processes.cpp
)
target_include_directories(pinpoint_tools PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pinpoint_tools PUBLIC pinpoint_app pinpoint_guidance pinpoint_world
  PRIVATE nlohmann_json::nlohmann_json Threads::Threads)
pinpoint_warnings(pinpoint_tools)
# run.json records the host instruction set (cmake/PinpointSimd.cmake): bits depend on it.
target_compile_definitions(pinpoint_tools PRIVATE PINPOINT_SIMD_NAME="${PINPOINT_SIMD_EFFECTIVE}")
if(TARGET pinpoint_mpi_processes)
  target_link_libraries(pinpoint_tools PRIVATE pinpoint_mpi_processes)  # run_processes: MPI ranks
endif()

# The one `pinpoint` executable: thin subcommands over the libraries.
add_executable(pinpoint
  main.cpp
  cmd_eval.cpp
  cmd_sim.cpp
  cmd_render.cpp
  cmd_config.cpp
  cmd_hil.cpp
  cmd_weights.cpp
  cmd_map.cpp
  cmd_train.cpp
  cmd_export.cpp
  cmd_import.cpp
  cmd_diagnose.cpp
  cmd_readout.cpp
  cmd_average.cpp
  cmd_optimal.cpp
  cmd_nav_profile.cpp
  cmd_sweep.cpp
  cmd_select.cpp
)
target_link_libraries(pinpoint PRIVATE pinpoint_tools pinpoint_guidance pinpoint_bridge pinpoint_flight_weights pinpoint_export pinpoint_train pinpoint_onnx CLI11::CLI11 Threads::Threads nlohmann_json::nlohmann_json)
pinpoint_warnings(pinpoint)
# pinpoint sweep draws its figure with tools/report/sweep.py of this source tree.
target_compile_definitions(pinpoint PRIVATE PINPOINT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(pinpoint PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
include(${PROJECT_SOURCE_DIR}/tests/test_cli.cmake)
include(${PROJECT_SOURCE_DIR}/tests/test_mpi.cmake)


# The rig with each cross-compiled Linux flight computer under qemu (aarch64, and the
# big-endian PowerPC and SPARC: the link's byte order is the ICD's, not the host's)
# matches the host rig bit for bit.
if(PINPOINT_BUILD_TESTS)
  foreach(id aarch64 powerpc sparc)
    string(TOUPPER ${id} ID)
    if(PINPOINT_${ID}_FLIGHT_COMPUTER)
      add_test(NAME hil_${id}_matches_host COMMAND ${CMAKE_COMMAND}
        -DPINPOINT=$<TARGET_FILE:pinpoint> -DHOST_FC=$<TARGET_FILE:flight_computer>
        -DCROSS_FC=${PINPOINT_${ID}_FLIGHT_COMPUTER} -DQEMU=${PINPOINT_QEMU_${ID}} -DTARGET=${id}
        -DOUT=${PROJECT_BINARY_DIR}/hil_compare_${id} -P ${PROJECT_SOURCE_DIR}/tests/hil_compare.cmake)
      set_tests_properties(hil_${id}_matches_host PROPERTIES TIMEOUT 600)
    else()
      add_test(NAME hil_${id}_matches_host COMMAND ${CMAKE_COMMAND} -E echo "no ${id} flight computer (cross toolchain missing)")
      set_tests_properties(hil_${id}_matches_host PROPERTIES WILL_FAIL ON)
    endif()
  endforeach()
endif()

# The shipped weights as a blob file, flown again through eval --weights.
if(PINPOINT_BUILD_TESTS)
  set(_wo ${PROJECT_BINARY_DIR}/cli_test_out/weights_blob)
  pinpoint_cli_test(weights_shipped_blob EXIT 0 REGEX "float blob of" ARGS weights --shipped --blob ${_wo}/shipped.blob
    FILE ${_wo}/shipped.blob)
  pinpoint_cli_test(weights_shipped_blob_flies EXIT 0 REGEX "pos mean"
    ARGS eval --guidance policy --weights ${_wo}/shipped.blob --episodes 2 --seed 3 --out ${_wo}/eval)
  set_tests_properties(cli.weights_shipped_blob PROPERTIES FIXTURES_SETUP shipped_blob)
  set_tests_properties(cli.weights_shipped_blob_flies PROPERTIES FIXTURES_REQUIRED shipped_blob)
  pinpoint_cli_test(weights_shipped_needs_blob EXIT 2 REGEX "--shipped takes --blob FILE only"
    ARGS weights --shipped --out ${_wo}/x.hpp)
  pinpoint_cli_test(help_diagnose ARGS diagnose --help EXIT 0 REGEX "Usage|OPTIONS|Options")
  pinpoint_cli_test(help_readout ARGS readout --help EXIT 0 REGEX "Usage|OPTIONS|Options")
  pinpoint_cli_test(readout_bad_episodes EXIT 2 REGEX "readout: --episodes must be >= 1, not 0"
    ARGS readout --checkpoint ${PROJECT_SOURCE_DIR}/docs/results/runs/image_privileged/best.bin --episodes 0 --out ${_wo}/r)
  pinpoint_cli_test(diagnose_bad_episodes EXIT 2 REGEX "--episodes must be >= 1"
    ARGS diagnose --checkpoint ${PROJECT_SOURCE_DIR}/docs/results/runs/image_privileged/best.bin --episodes 0 --out ${_wo}/d)
  set(_ctx ${PROJECT_SOURCE_DIR}/docs/results/runs/image_context)
  pinpoint_cli_test(average_needs_two EXIT 2 REGEX "average: give at least two --checkpoint files, got 1"
    ARGS average --checkpoint ${_ctx}/selected.bin --out ${_wo}/avg.bin)
  pinpoint_cli_test(average_two_runs EXIT 2 REGEX "best.bin: not of the same run as .*selected.bin"
    ARGS average --checkpoint ${_ctx}/selected.bin
         --checkpoint ${PROJECT_SOURCE_DIR}/docs/results/runs/image_privileged/best.bin --out ${_wo}/avg.bin)
  pinpoint_cli_test(average_out_is_input EXIT 2 REGEX "--out is one of the checkpoints averaged"
    ARGS average --checkpoint ${_ctx}/selected.bin --checkpoint ${_ctx}/best.bin --out ${_ctx}/best.bin)
  pinpoint_cli_test(average_writes EXIT 0 REGEX "average: 2 checkpoints \\(updates 1650 [0-9]+\\)"
    ARGS average --checkpoint ${_ctx}/selected.bin --checkpoint ${_ctx}/readout/readout.bin
         --out ${_wo}/avg_written.bin --overwrite)  # not avg.bin: the refusals above must never find it
  pinpoint_cli_test(help_select ARGS select --help EXIT 0 REGEX "Usage|OPTIONS|Options")
  pinpoint_cli_test(select_not_a_run EXIT 2 REGEX "no_run: no candidate checkpoints"
    ARGS select --run ${_wo}/no_run)
  pinpoint_cli_test(select_bad_episodes EXIT 2 REGEX "--episodes must be >= 1"
    ARGS select --run ${PROJECT_SOURCE_DIR}/docs/results/runs/image_privileged --episodes 0)
  # The finalists of two runs on the same world (one episode each: the ranking, not a result).
  set(_fin_a ${PROJECT_SOURCE_DIR}/docs/results/runs/image_hold_sat_s2/selected.bin)
  set(_fin_b ${PROJECT_SOURCE_DIR}/docs/results/runs/image_hold_sat_bias1_s2/selected.bin)
  pinpoint_cli_test(select_finalists EXIT 0 REGEX "image_hold_sat_bias1_s2/selected.bin +defaults.*picked "
    ARGS select --checkpoint ${_fin_a} --checkpoint ${_fin_b} --world defaults --episodes 1 --threads 2
         --out ${_wo}/finalists FILE ${_wo}/finalists/selection.csv)
  pinpoint_cli_test(select_finalists_no_out EXIT 2 REGEX "--checkpoint needs --out"
    ARGS select --checkpoint ${_fin_a} --world defaults)
  pinpoint_cli_test(select_finalists_run_world EXIT 2 REGEX "--world run needs --run"
    ARGS select --checkpoint ${_fin_a} --out ${_wo}/finalists_bad NO_FILE ${_wo}/finalists_bad/selection.csv)
  pinpoint_cli_test(select_finalists_twice EXIT 2 REGEX "is given twice"
    ARGS select --checkpoint ${_fin_a} --checkpoint ${_fin_a} --world defaults --out ${_wo}/finalists_twice)
  # A finalist that is the OUT/selected.bin the pick goes to (the file of select_finalists).
  pinpoint_cli_test(select_finalists_out_is_input EXIT 2 REGEX "which the pick would overwrite"
    ARGS select --checkpoint ${_fin_a} --checkpoint ${_wo}/finalists/selected.bin --world defaults
         --episodes 1 --out ${_wo}/finalists)
  set_tests_properties(cli.select_finalists PROPERTIES FIXTURES_SETUP finalists_out)
  set_tests_properties(cli.select_finalists_out_is_input PROPERTIES FIXTURES_REQUIRED finalists_out)
  pinpoint_cli_test(select_neither EXIT 2 REGEX "give --run DIR or --checkpoint"
    ARGS select --world defaults)
endif()

# The shipped header is what its provenance command makes from the committed checkpoint
# (the selected one with its state read-out: pinpoint readout, docs/results.md).
if(PINPOINT_BUILD_TESTS)
  add_test(NAME shipped_header_reexport COMMAND ${CMAKE_COMMAND} -DPINPOINT=$<TARGET_FILE:pinpoint>
    -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${PROJECT_BINARY_DIR}/reexport
    -DCHECKPOINT=docs/results/runs/image_hold_sat_bias1_s2/readout/readout.bin
    -DHEADER=flight/generated/ppo_image_hold_sat_bias1_seed2.hpp -DSIMD=${PINPOINT_SIMD_EFFECTIVE}
    -P ${PROJECT_SOURCE_DIR}/tests/reexport_compare.cmake)
  # And the policy that shipped before it (kept for the comparisons of docs/results.md:
  # the same recipe with half the altimeter scale error).
  add_test(NAME previous_header_reexport COMMAND ${CMAKE_COMMAND} -DPINPOINT=$<TARGET_FILE:pinpoint>
    -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${PROJECT_BINARY_DIR}/reexport_previous
    -DCHECKPOINT=docs/results/runs/image_hold_sat_s2/readout/readout.bin
    -DHEADER=flight/generated/ppo_image_hold_sat_seed2.hpp -DSIMD=${PINPOINT_SIMD_EFFECTIVE}
    -P ${PROJECT_SOURCE_DIR}/tests/reexport_compare.cmake)
  # Each export peaks at 11.2 GB (the training world's envelope of 42 suns, measured), so
  # the two never run side by side on the 24 GiB machine.
  set_tests_properties(shipped_header_reexport previous_header_reexport PROPERTIES TIMEOUT 900
    RESOURCE_LOCK pinpoint_export_memory)
  # The flight monitor's navigation map of the default world (the test program flies it).
  add_test(NAME map_header_reexport COMMAND ${CMAKE_COMMAND} -DPINPOINT=$<TARGET_FILE:pinpoint>
    -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${PROJECT_BINARY_DIR}/reexport_map
    -DHEADER=flight/generated/trn_map_default.hpp -P ${PROJECT_SOURCE_DIR}/tests/map_header_compare.cmake)
  set_tests_properties(map_header_reexport PROPERTIES TIMEOUT 300)
endif()

# The report scripts of tools/report/ that have no pinpoint command in front of them:
# the ablation's across-seed table and the learning curves, on small fixed inputs whose
# figures are worked out by hand (tests/data/report/).
find_program(PINPOINT_SYSTEM_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(PINPOINT_BUILD_TESTS AND PINPOINT_SYSTEM_PYTHON3)
  set(_rd ${PROJECT_SOURCE_DIR}/tests/data/report)
  set(_ro ${PROJECT_BINARY_DIR}/report_test)
  add_test(NAME report.seeds COMMAND ${CMAKE_COMMAND} -DPROG=${PINPOINT_SYSTEM_PYTHON3}
    "-DARGS=${PROJECT_SOURCE_DIR}/tools/report/seeds.py@@--arm@@A=${_rd}/run1,${_rd}/run2@@--out@@${_ro}/seeds.md"
    "-DEXPECT_REGEX=\\| A \\| all \\| 2 \\| 2 \\| 75.0 [^ ]+ 25.0 % \\| 3.50 [^ ]+ 1.50 m \\| 2.00 [^ ]+ 1.00 m/s \\| 115.0 [^ ]+ 5.0 kg \\| 1.200 [^ ]+ 0.100 \\|"
    -DEXPECT_EXIT=0 -DEXPECT_FILE=${_ro}/seeds.md -P ${PROJECT_SOURCE_DIR}/tests/cli_expect.cmake)
  add_test(NAME report.curves COMMAND ${CMAKE_COMMAND} -DPROG=${PINPOINT_SYSTEM_PYTHON3}
    "-DARGS=${PROJECT_SOURCE_DIR}/tools/report/curves.py@@--run@@GRU 1=${_rd}/eval.csv@@--run@@FF 1=${_rd}/eval.csv@@--out@@${_ro}/curves"
    "-DEXPECT_REGEX=wrote .*curves.csv and .*curves.png \\(2 runs\\)" -DEXPECT_EXIT=0 -DEXPECT_FILE=${_ro}/curves.png
    -P ${PROJECT_SOURCE_DIR}/tests/cli_expect.cmake)
  add_test(NAME report.curves_bad_column COMMAND ${CMAKE_COMMAND} -DPROG=${PINPOINT_SYSTEM_PYTHON3}
    "-DARGS=${PROJECT_SOURCE_DIR}/tools/report/curves.py@@--run@@GRU 1=${_rd}/run1/episodes.csv@@--out@@${_ro}/bad"
    "-DEXPECT_REGEX=episodes.csv:1: column 'update' missing" -DEXPECT_EXIT=2 -DEXPECT_NO_FILE=${_ro}/bad.png
    -P ${PROJECT_SOURCE_DIR}/tests/cli_expect.cmake)
  add_test(NAME report.terminal_descent COMMAND ${CMAKE_COMMAND} -DPROG=${PINPOINT_SYSTEM_PYTHON3}
    "-DARGS=${PROJECT_SOURCE_DIR}/tools/report/terminal_descent.py@@${_rd}/terminal"
    "-DEXPECT_REGEX=all \\(2\\): below the height 3.0 s median / 3.0 s mean, 4.00 kg / 4.00 kg; vz at the crossing -0.60 m/s median / -0.60 m/s mean.*vertical failure \\(1\\): below the height 4.0 s"
    -DEXPECT_EXIT=0 -P ${PROJECT_SOURCE_DIR}/tests/cli_expect.cmake)
  add_test(NAME report.terminal_descent_no_trajectories COMMAND ${CMAKE_COMMAND} -DPROG=${PINPOINT_SYSTEM_PYTHON3}
    "-DARGS=${PROJECT_SOURCE_DIR}/tools/report/terminal_descent.py@@${_rd}/run1"
    "-DEXPECT_REGEX=run1/trajectories/episode_0.csv is missing: run pinpoint eval with --trajectories"
    -DEXPECT_EXIT=1 -P ${PROJECT_SOURCE_DIR}/tests/cli_expect.cmake)
  # The report scripts' shared atomic writes (tools/report/atomic_file.py).
  add_test(NAME report.atomic_file COMMAND ${PINPOINT_SYSTEM_PYTHON3} ${PROJECT_SOURCE_DIR}/tests/test_atomic_file.py)
  # The student against its shadow teacher per height band (tests/data/report/shadow:
  # two episodes of two steps, the gaps worked out by hand).
  add_test(NAME report.imitation_gap COMMAND ${CMAKE_COMMAND} -DPROG=${PINPOINT_SYSTEM_PYTHON3}
    "-DARGS=${PROJECT_SOURCE_DIR}/tools/report/imitation_gap.py@@${_rd}/shadow@@--to@@${_ro}/gap"
    "-DEXPECT_REGEX=no failure +5-20 +1 +1 +500.0 +500.0 +500.0.*vertical, missed +20-50 +1 +1 +-600.0 +600.0 +0.0.*vertical, missed +0-5 +1 +1 +-9000.0"
    -DEXPECT_EXIT=0 -DEXPECT_FILE=${_ro}/gap/imitation_gap.png -P ${PROJECT_SOURCE_DIR}/tests/cli_expect.cmake)
  add_test(NAME report.imitation_gap_no_shadow COMMAND ${CMAKE_COMMAND} -DPROG=${PINPOINT_SYSTEM_PYTHON3}
    "-DARGS=${PROJECT_SOURCE_DIR}/tools/report/imitation_gap.py@@${_rd}/terminal@@--to@@${_ro}/gap_bad"
    "-DEXPECT_REGEX=terminal/trajectories/episode_0.csv:1: column 'tcmd_x_n' missing"
    -DEXPECT_EXIT=1 -DEXPECT_NO_FILE=${_ro}/gap_bad/imitation_gap.png -P ${PROJECT_SOURCE_DIR}/tests/cli_expect.cmake)
endif()
