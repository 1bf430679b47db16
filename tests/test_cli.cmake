# Tests of the `pinpoint` command line: help, a small run, and every bad-input path
# (clear message naming file, line, field and value; non-zero exit; no summary left).
if(NOT PINPOINT_BUILD_TESTS)
  return()
endif()
set(_data ${PROJECT_SOURCE_DIR}/tests/data)
set(_out ${PROJECT_BINARY_DIR}/cli_test_out)


foreach(sub eval sim config render hil train export weights)
  pinpoint_cli_test(help_${sub} ARGS ${sub} --help EXIT 0 REGEX "Usage|OPTIONS|Options")
endforeach()
pinpoint_cli_test(eval_small ARGS eval --episodes 4 --seed 3 --threads 2 --out ${_out}/small
  EXIT 0 REGEX "pos mean.*zemzev" FILE ${_out}/small/summary.json)
pinpoint_cli_test(eval_scenarios ARGS eval --scenarios ${_data}/scenarios_ok.csv --out ${_out}/scn
  EXIT 0 REGEX "\\| +2 \\|" FILE ${_out}/scn/episodes.csv)
pinpoint_cli_test(sim_trajectory ARGS sim --id 2 --out ${_out}/traj/episode2.csv
  EXIT 0 REGEX "episode 2: pos_err" FILE ${_out}/traj/episode2.csv)
pinpoint_cli_test(config_dump ARGS config EXIT 0 REGEX "wet_mass_kg = 1500.0")
pinpoint_cli_test(render_at ARGS render --at 0,0,2000 --companion 64 --out ${_out}/render_at
  EXIT 0 REGEX "1 frames of 16x16 \\(fast path\\) \\+ 64 px companions" FILE ${_out}/render_at/companion/frame_0000.png)
pinpoint_cli_test(render_not_a_trajectory ARGS render --trajectory ${_data}/scenarios_ok.csv --out ${_out}/render_bad
  EXIT 2 REGEX "scenarios_ok.csv:1: not a trajectory CSV")

pinpoint_cli_test(bad_csv_value ARGS eval --scenarios ${_data}/scenarios_bad_value.csv --out ${_out}/bad1
  EXIT 2 REGEX "scenarios_bad_value.csv:3: column 'm0_scale' value 'abc' is not a number" NO_FILE ${_out}/bad1/summary.json)
pinpoint_cli_test(bad_csv_columns ARGS eval --scenarios ${_data}/scenarios_missing_column.csv --out ${_out}/bad2
  EXIT 2 REGEX "scenarios_missing_column.csv:1: header" NO_FILE ${_out}/bad2/summary.json)
pinpoint_cli_test(missing_csv ARGS eval --scenarios ${_data}/does_not_exist.csv --out ${_out}/bad3
  EXIT 2 REGEX "does_not_exist.csv: cannot open")
pinpoint_cli_test(bad_config_key ARGS eval --config ${_data}/config_unknown_key.toml --out ${_out}/bad4
  EXIT 2 REGEX "config_unknown_key.toml:3: unknown configuration key 'vehicle.thrust_n'" NO_FILE ${_out}/bad4/summary.json)
pinpoint_cli_test(negative_mass ARGS eval --config ${_data}/config_negative_mass.toml --out ${_out}/bad5
  EXIT 2 REGEX "config_negative_mass.toml:2: field 'vehicle.wet_mass_kg' = -1500")
pinpoint_cli_test(negative_isp ARGS config --config ${_data}/config_negative_isp.toml
  EXIT 2 REGEX "field 'vehicle.isp_s' = -225.0 is out of range")
pinpoint_cli_test(unwritable_out ARGS eval --episodes 2 --out /proc/pinpoint-out
  EXIT 2 REGEX "/proc/pinpoint-out: cannot create the output folder")
pinpoint_cli_test(unknown_guidance ARGS eval --guidance bangbang --episodes 2 --out ${_out}/bad6
  EXIT 2 REGEX "unknown guidance 'bangbang'")
pinpoint_cli_test(bad_episodes ARGS eval --episodes 0 --out ${_out}/bad7 EXIT 2 REGEX "--episodes: must be positive")
pinpoint_cli_test(missing_out ARGS eval --episodes 2 EXIT 106 REGEX "--out is required")
