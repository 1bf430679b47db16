# Tests of the `pinpoint` command line: help, a small run, and every bad-input path
# (clear message naming file, line, field and value; non-zero exit; no summary left).
if(NOT PINPOINT_BUILD_TESTS)
  return()
endif()
set(_data ${PROJECT_SOURCE_DIR}/tests/data)
set(_out ${PROJECT_BINARY_DIR}/cli_test_out)


foreach(sub eval sim config render hil train export import weights nav-profile sweep)
  pinpoint_cli_test(help_${sub} ARGS ${sub} --help EXIT 0 REGEX "Usage|OPTIONS|Options")
endforeach()
pinpoint_cli_test(eval_small ARGS eval --episodes 4 --seed 3 --threads 2 --out ${_out}/small
  EXIT 0 REGEX "pos mean.*zemzev" FILE ${_out}/small/summary.json)
pinpoint_cli_test(eval_scenarios ARGS eval --scenarios ${_data}/scenarios_ok.csv --out ${_out}/scn
  EXIT 0 REGEX "\\| +2 \\|" FILE ${_out}/scn/episodes.csv)
# Terrain-relative navigation: ZEM/ZEV or the adaptive guidance on the filter's estimate adds the navigation error
# at touchdown to episodes.csv; nav-profile writes the error against altitude.
pinpoint_cli_test(eval_trn_zemzev ARGS eval --guidance trn-zemzev --episodes 2 --threads 1 --out ${_out}/trn
  EXIT 0 REGEX "pos mean.*trn-zemzev" FILE ${_out}/trn/episodes.csv)
pinpoint_cli_test(eval_trn_adaptive ARGS eval --guidance trn-adaptive --episodes 1 --threads 1 --optimal none --out ${_out}/trn_adaptive
  EXIT 0 REGEX "pos mean.*trn-adaptive" FILE ${_out}/trn_adaptive/episodes.csv)
pinpoint_cli_test(nav_profile_small ARGS nav-profile --sizes 16 --episodes 1 --threads 1 --out ${_out}/nav_profile
  EXIT 0 REGEX "\\| 16 px \\| 3[0-9]+-3[0-9]+ \\|" FILE ${_out}/nav_profile/nav_profile.png)
pinpoint_cli_test(trn_with_weights ARGS eval --guidance trn-zemzev --weights x.bin --episodes 2 --out ${_out}/bad_trn
  EXIT 2 REGEX "only --guidance policy flies weights \\(got --guidance trn-zemzev\\)")
pinpoint_cli_test(bad_photometry ARGS eval --config ${_data}/config_bad_photometry.toml --episodes 2 --out ${_out}/bad_phot
  EXIT 2 REGEX "config_bad_photometry.toml: field 'camera.photometry' = \"phong\" is not one of")
# The envelope sweep: one guidance over a grid of configuration values, sweep.csv with one
# row per cell; a key that is not one, or a value out of range, refused before flying.
pinpoint_cli_test(sweep_small ARGS sweep --guidance zemzev --param camera.exposure=0.4,0.5 --param altimeter.bias_frac=0,0.01
  --episodes 2 --threads 1 --out ${_out}/sweep EXIT 0 REGEX "sweep: 4 cells x 2 episodes" FILE ${_out}/sweep/cells/3/episodes.csv)
pinpoint_cli_test(sweep_bad_key ARGS sweep --guidance zemzev --param camera.exposur=0.4 --episodes 2 --out ${_out}/sweep_bad
  EXIT 2 REGEX "camera.exposur" NO_FILE ${_out}/sweep_bad/sweep.csv)
pinpoint_cli_test(sweep_out_of_range ARGS sweep --guidance zemzev --param camera.sun_elevation_deg=20,95 --episodes 2 --out ${_out}/sweep_bad2
  EXIT 2 REGEX "camera.sun_elevation_deg" NO_FILE ${_out}/sweep_bad2/sweep.csv)
# A shadow law asked at every step of the flown one: OUT/shadow/ beside the trajectories;
# an unknown shadow is refused before anything is flown.
pinpoint_cli_test(eval_shadow ARGS eval --guidance zemzev --shadow zemzev-lean-hold --episodes 2 --threads 1
  --optimal none --out ${_out}/shadow EXIT 0 REGEX "results in" FILE ${_out}/shadow/shadow/episode_1.csv)
pinpoint_cli_test(eval_shadow_unknown ARGS eval --shadow zemzev-holdd --episodes 2 --out ${_out}/shadow_bad
  EXIT 2 REGEX "--shadow: unknown guidance .zemzev-holdd." NO_FILE ${_out}/shadow_bad/episodes.csv)
pinpoint_cli_test(eval_shadow_no_camera ARGS eval --shadow trn-zemzev --config ${_data}/config_no_camera.toml --episodes 2
  --out ${_out}/shadow_no_camera EXIT 2 REGEX "--shadow trn-zemzev: needs camera frames" NO_FILE ${_out}/shadow_no_camera/episodes.csv)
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
pinpoint_cli_test(missing_out ARGS eval --episodes 2 EXIT 2 REGEX "--out is required")
pinpoint_cli_test(unknown_option ARGS eval --episodez 2 --out ${_out}/bad8 EXIT 2 REGEX "--episodez")
pinpoint_cli_test(non_number_option ARGS eval --episodes many --out ${_out}/bad9 EXIT 2 REGEX "many")
pinpoint_cli_test(no_subcommand ARGS EXIT 2 REGEX "subcommand")
# The flight executive's monitor and injected faults (docs/icd.md §12): bad values and a
# guidance without the executive are refused before anything flies; a monitored run
# records the fallback's switch columns.
pinpoint_cli_test(assurance_bad ARGS eval --guidance policy --assurance maybe --episodes 2 --out ${_out}/asr1
  EXIT 2 REGEX "--assurance: 'maybe' is neither on nor off" NO_FILE ${_out}/asr1/summary.json)
pinpoint_cli_test(fault_bad ARGS eval --guidance policy --fault weight-flip@soon --episodes 2 --out ${_out}/asr2
  EXIT 2 REGEX "--fault: 'weight-flip@soon': 'soon' is not a time in seconds" NO_FILE ${_out}/asr2/summary.json)
pinpoint_cli_test(assurance_needs_policy ARGS eval --guidance zemzev --assurance on --episodes 2 --out ${_out}/asr3
  EXIT 2 REGEX "only --guidance policy flies the flight executive's monitor" NO_FILE ${_out}/asr3/summary.json)
pinpoint_cli_test(hil_assurance_bad ARGS hil --flight-exe /bin/true --assurance sometimes --episodes 1 --out ${_out}/asr5
  EXIT 2 REGEX "--assurance: 'sometimes' is neither on nor off" NO_FILE ${_out}/asr5/summary.json)
pinpoint_cli_test(assurance_records_switch ARGS eval --guidance policy --assurance on --fault stuck-thrust@1
  --episodes 2 --optimal none --out ${_out}/asr4 REGEX "assurance on fault stuck-thrust@1"
  FILE ${_out}/asr4/episodes.csv)


# pinpoint eval --guidance policy --weights: the policies of 1-update training runs of both
# modes (tiny episodes), an exported float weight blob, and every bad-weights path.
set(_w ${_out}/weights)
set(_tiny ${_data}/train_tiny.toml)
add_test(NAME cli.weights_clean COMMAND ${CMAKE_COMMAND} -E rm -rf ${_w})
pinpoint_cli_test(weights_train_image EXIT 0 REGEX "1 updates done"
  ARGS train --mode image --config ${_tiny} --out ${_w}/image --updates 1 --threads 1 FILE ${_w}/image/checkpoint.bin)
pinpoint_cli_test(weights_train_state EXIT 0 REGEX "1 updates done"
  ARGS train --mode state --config ${_tiny} --out ${_w}/state --updates 1 --threads 1 FILE ${_w}/state/checkpoint.bin)
pinpoint_cli_test(eval_weights_image EXIT 0 REGEX "checkpoint:[^ ]*image/checkpoint.bin \\(image, update 1\\) float"
  ARGS eval --guidance policy --weights ${_w}/image/checkpoint.bin --config ${_tiny} --episodes 2 --threads 1
  --out ${_w}/eval_image FILE ${_w}/eval_image/summary.json)
pinpoint_cli_test(eval_weights_image_fixed EXIT 0 REGEX "\\(image, update 1\\) fixed"
  ARGS eval --guidance policy --weights ${_w}/image/checkpoint.bin --arith fixed --config ${_tiny} --episodes 2
  --threads 1 --out ${_w}/eval_image_fixed FILE ${_w}/eval_image_fixed/summary.json)
pinpoint_cli_test(eval_weights_state EXIT 0 REGEX "checkpoint:[^ ]*state/checkpoint.bin \\(state, update 1\\) float"
  ARGS eval --guidance policy --weights ${_w}/state/checkpoint.bin --config ${_tiny} --episodes 2 --threads 1
  --out ${_w}/eval_state FILE ${_w}/eval_state/summary.json)
pinpoint_cli_test(eval_weights_state_fixed EXIT 2 REGEX "state-mode policies run only in the trainer's float arithmetic"
  ARGS eval --guidance policy --weights ${_w}/state/checkpoint.bin --arith fixed --episodes 2 --out ${_w}/bad_state_fixed
  NO_FILE ${_w}/bad_state_fixed/summary.json)
pinpoint_cli_test(eval_weights_no_camera EXIT 2 REGEX "config_no_camera.toml: camera.enabled = false, but the image-mode policy"
  ARGS eval --guidance policy --weights ${_w}/image/checkpoint.bin --config ${_data}/config_no_camera.toml --episodes 2
  --out ${_w}/bad_no_camera NO_FILE ${_w}/bad_no_camera/summary.json)
pinpoint_cli_test(export_blob EXIT 0 REGEX "float weight blob"
  ARGS export --checkpoint ${_w}/image/checkpoint.bin --blob ${_w}/image.blob --episodes 1 FILE ${_w}/image.blob)
pinpoint_cli_test(eval_weights_blob EXIT 0 REGEX "blob:[^ ]*image.blob float"
  ARGS eval --guidance policy --weights ${_w}/image.blob --config ${_tiny} --episodes 2 --threads 1
  --out ${_w}/eval_blob FILE ${_w}/eval_blob/summary.json)
pinpoint_cli_test(eval_weights_missing EXIT 2 REGEX "does_not_exist.bin: cannot open the weights file"
  ARGS eval --guidance policy --weights ${_data}/does_not_exist.bin --episodes 2 --out ${_w}/bad_missing
  NO_FILE ${_w}/bad_missing/summary.json)
pinpoint_cli_test(eval_weights_garbage EXIT 2 REGEX "scenarios_ok.csv: neither a training checkpoint.*nor a float weight blob"
  ARGS eval --guidance policy --weights ${_data}/scenarios_ok.csv --episodes 2 --out ${_w}/bad_garbage
  NO_FILE ${_w}/bad_garbage/summary.json)
pinpoint_cli_test(eval_weights_truncated EXIT 2 REGEX "checkpoint_truncated.bin: checkpoint without a checksum trailer \\(cut off"
  ARGS eval --guidance policy --weights ${_data}/checkpoint_truncated.bin --episodes 2 --out ${_w}/bad_truncated
  NO_FILE ${_w}/bad_truncated/summary.json)
pinpoint_cli_test(eval_weights_zemzev EXIT 2 REGEX "--weights: only --guidance policy flies weights"
  ARGS eval --guidance zemzev --weights ${_data}/checkpoint_truncated.bin --episodes 2 --out ${_w}/bad_zemzev
  NO_FILE ${_w}/bad_zemzev/summary.json)
# The image feed-forward ablation (train.recurrent = false): it flies in the trainer's float
# forward pass (on the camera), never through the flight module: no fixed point, no blob.
pinpoint_cli_test(weights_train_image_ff EXIT 0 REGEX "1 updates done"
  ARGS train --mode image --config ${_data}/train_tiny_ff.toml --out ${_w}/image_ff --updates 1 --threads 1
  FILE ${_w}/image_ff/checkpoint.bin)
pinpoint_cli_test(eval_weights_image_ff EXIT 0 REGEX "checkpoint:[^ ]*image_ff/checkpoint.bin \\(image, update 1\\) float"
  ARGS eval --guidance policy --weights ${_w}/image_ff/checkpoint.bin --config ${_tiny} --episodes 2 --threads 1
  --out ${_w}/eval_image_ff FILE ${_w}/eval_image_ff/summary.json)
pinpoint_cli_test(eval_weights_image_ff_fixed EXIT 2 REGEX "feed-forward \\(recurrent = false\\) image checkpoint with --arith fixed"
  ARGS eval --guidance policy --weights ${_w}/image_ff/checkpoint.bin --arith fixed --episodes 2 --out ${_w}/bad_ff_fixed
  NO_FILE ${_w}/bad_ff_fixed/summary.json)
pinpoint_cli_test(export_image_ff EXIT 2 REGEX "has no flight blob: the flight module is the CNN-GRU"
  ARGS export --checkpoint ${_w}/image_ff/checkpoint.bin --blob ${_w}/image_ff.blob --episodes 1 NO_FILE ${_w}/image_ff.blob)
set_tests_properties(cli.weights_train_image_ff PROPERTIES FIXTURES_REQUIRED weights_clean FIXTURES_SETUP weights_image_ff)
set_tests_properties(cli.eval_weights_image_ff cli.eval_weights_image_ff_fixed cli.export_image_ff
  PROPERTIES FIXTURES_REQUIRED weights_image_ff)
set_tests_properties(cli.weights_clean PROPERTIES FIXTURES_SETUP weights_clean)
set_tests_properties(cli.weights_train_image PROPERTIES FIXTURES_REQUIRED weights_clean FIXTURES_SETUP weights_image)
set_tests_properties(cli.weights_train_state PROPERTIES FIXTURES_REQUIRED weights_clean FIXTURES_SETUP weights_state)
set_tests_properties(cli.eval_weights_image cli.eval_weights_image_fixed cli.eval_weights_no_camera
  PROPERTIES FIXTURES_REQUIRED weights_image)
set_tests_properties(cli.export_blob PROPERTIES FIXTURES_REQUIRED weights_image FIXTURES_SETUP weights_blob)
set_tests_properties(cli.eval_weights_blob PROPERTIES FIXTURES_REQUIRED weights_blob)
set_tests_properties(cli.eval_weights_state cli.eval_weights_state_fixed PROPERTIES FIXTURES_REQUIRED weights_state)

# ---- Bad inputs refused with exit status 2 and a message naming the problem ----------
# (every refused case keeps a test, so that the set of refused inputs only grows)
# Scenario rows out of physical bounds, duplicate and ill-fitting ids, a BOM, a folder.
pinpoint_cli_test(scenario_z_huge ARGS eval --scenarios ${_data}/scenarios_z_huge.csv --out ${_out}/bad_z_huge
  EXIT 2 REGEX "scenarios_z_huge.csv:2: field 'z' = 1e\\+308 is out of physical bounds" NO_FILE ${_out}/bad_z_huge/summary.json)
pinpoint_cli_test(scenario_vx_huge ARGS eval --scenarios ${_data}/scenarios_vx_huge.csv --out ${_out}/bad_vx_huge
  EXIT 2 REGEX "scenarios_vx_huge.csv:2: field 'vx' = 1e\\+300 is out of physical bounds" NO_FILE ${_out}/bad_vx_huge/summary.json)
pinpoint_cli_test(scenario_z_tiny ARGS eval --scenarios ${_data}/scenarios_z_tiny.csv --out ${_out}/bad_z_tiny
  EXIT 2 REGEX "scenarios_z_tiny.csv:2: field 'z' = 1e-300 is out of physical bounds \\(z >= 1 m" NO_FILE ${_out}/bad_z_tiny/summary.json)
pinpoint_cli_test(scenario_duplicate_id ARGS eval --scenarios ${_data}/scenarios_duplicate_id.csv --out ${_out}/bad_dup
  EXIT 2 REGEX "scenarios_duplicate_id.csv:4: column 'id' value '0' is a duplicate" NO_FILE ${_out}/bad_dup/summary.json)
pinpoint_cli_test(scenario_negative_id ARGS eval --scenarios ${_data}/scenarios_negative_id.csv --out ${_out}/bad_negid
  EXIT 2 REGEX "scenarios_negative_id.csv:2: column 'id' value '-5' must be >= 0" NO_FILE ${_out}/bad_negid/summary.json)
pinpoint_cli_test(scenario_huge_id ARGS eval --scenarios ${_data}/scenarios_huge_id.csv --out ${_out}/bad_bigid
  EXIT 2 REGEX "scenarios_huge_id.csv:2: column 'id' value '12345678901234567890' does not fit" NO_FILE ${_out}/bad_bigid/summary.json)
pinpoint_cli_test(scenario_bom ARGS eval --scenarios ${_data}/scenarios_bom.csv --out ${_out}/bad_bom
  EXIT 2 REGEX "scenarios_bom.csv:1: header starts with a UTF-8 byte-order mark" NO_FILE ${_out}/bad_bom/summary.json)
pinpoint_cli_test(scenario_folder ARGS eval --scenarios ${_data} --out ${_out}/bad_sdir
  EXIT 2 REGEX "tests/data: is a folder, not a scenario file" NO_FILE ${_out}/bad_sdir/summary.json)
pinpoint_cli_test(config_folder ARGS eval --config ${_data} --episodes 2 --out ${_out}/bad_cdir
  EXIT 2 REGEX "tests/data: is a folder, not a configuration file" NO_FILE ${_out}/bad_cdir/summary.json)
pinpoint_cli_test(config_folder_dump ARGS config --config ${_data} EXIT 2 REGEX "is a folder, not a configuration file")
# Numbers the parser used to let through (a seed of -1 wrapped to 2^64 - 1).
pinpoint_cli_test(eval_threads_negative ARGS eval --episodes 2 --threads -1 --out ${_out}/bad_thr
  EXIT 2 REGEX "--threads: must be an integer >= 0, got '-1'" NO_FILE ${_out}/bad_thr/summary.json)
pinpoint_cli_test(eval_seed_negative ARGS eval --episodes 2 --seed -1 --out ${_out}/bad_seed
  EXIT 2 REGEX "--seed: must be an integer >= 0, got '-1'" NO_FILE ${_out}/bad_seed/summary.json)
pinpoint_cli_test(sim_seed_negative ARGS sim --seed -1 --out ${_out}/bad_seed.csv EXIT 2 REGEX "--seed: must be an integer >= 0")
pinpoint_cli_test(weights_seed_negative ARGS weights --random --seed -1 --out ${_out}/bad_seed.hpp
  EXIT 2 REGEX "--seed: must be an integer >= 0")
# Poses: NaN or absurd positions are refused before the renderer sees them.
pinpoint_cli_test(render_at_nan ARGS render --at nan,0,2000 --out ${_out}/bad_render_nan
  EXIT 2 REGEX "--at: x = nan is not a finite position")
pinpoint_cli_test(render_at_inf ARGS render --at 0,0,inf --out ${_out}/bad_render_inf
  EXIT 2 REGEX "--at: z = inf is not a finite position")
pinpoint_cli_test(render_trajectory_nan ARGS render --trajectory ${_data}/trajectory_nan.csv --out ${_out}/bad_render_traj
  EXIT 2 REGEX "trajectory_nan.csv:2: column 'y_m' value 'nan' is not finite")
pinpoint_cli_test(render_trajectory_folder ARGS render --trajectory ${_data} --out ${_out}/bad_render_tdir
  EXIT 2 REGEX "is a folder, not a trajectory CSV")

# eval writes a run whole or not at all: an earlier run's trajectories/ do not survive
# a new run, a refused run leaves the earlier one untouched, a foreign folder is refused.
set(_st ${_out}/staged)
add_test(NAME cli.staged_clean COMMAND ${CMAKE_COMMAND} -E rm -rf ${_st})
pinpoint_cli_test(staged_first ARGS eval --episodes 2 --trajectories --out ${_st}/run EXIT 0
  REGEX "results in" FILE ${_st}/run/trajectories/episode_1.csv)
pinpoint_cli_test(staged_refused ARGS eval --episodes 2 --save-frames 9 --out ${_st}/run EXIT 2
  REGEX "--save-frames: no episode with id 9" FILE ${_st}/run/trajectories/episode_1.csv)
pinpoint_cli_test(staged_second ARGS eval --episodes 1 --out ${_st}/run EXIT 0
  REGEX "results in" FILE ${_st}/run/summary.json NO_FILE ${_st}/run/trajectories)
add_test(NAME cli.staged_foreign_setup COMMAND sh -c "mkdir -p ${_st}/foreign && touch ${_st}/foreign/notes.txt")
pinpoint_cli_test(staged_foreign ARGS eval --episodes 1 --out ${_st}/foreign EXIT 2
  REGEX "holds 'notes.txt', which is not a pinpoint run's result" FILE ${_st}/foreign/notes.txt)
set_tests_properties(cli.staged_clean PROPERTIES FIXTURES_SETUP staged_clean)
set_tests_properties(cli.staged_first PROPERTIES FIXTURES_REQUIRED staged_clean FIXTURES_SETUP staged_first)
set_tests_properties(cli.staged_refused PROPERTIES FIXTURES_REQUIRED staged_first FIXTURES_SETUP staged_refused)
set_tests_properties(cli.staged_second PROPERTIES FIXTURES_REQUIRED staged_refused)
set_tests_properties(cli.staged_foreign_setup PROPERTIES FIXTURES_REQUIRED staged_clean FIXTURES_SETUP staged_foreign)
set_tests_properties(cli.staged_foreign PROPERTIES FIXTURES_REQUIRED staged_foreign)

# train: refusals before any file is touched, --overwrite, --resume conflicts, stale
# temporary files of a dead run removed.
pinpoint_cli_test(train_updates_zero ARGS train --mode state --config ${_tiny} --out ${_out}/bad_train0 --updates 0
  EXIT 2 REGEX "--updates: must be >= 1" NO_FILE ${_out}/bad_train0/train.csv)
pinpoint_cli_test(train_minutes_negative ARGS train --mode state --config ${_tiny} --out ${_out}/bad_trainm --minutes -2
  EXIT 2 REGEX "--minutes: must be a positive number of minutes, got -2" NO_FILE ${_out}/bad_trainm/train.csv)
pinpoint_cli_test(train_threads_negative ARGS train --mode state --config ${_tiny} --out ${_out}/bad_traint --updates 1 --threads -1
  EXIT 2 REGEX "--threads: must be an integer >= 0" NO_FILE ${_out}/bad_traint/train.csv)
pinpoint_cli_test(train_seed_negative ARGS train --mode state --config ${_tiny} --out ${_out}/bad_trains --updates 1 --seed -1
  EXIT 2 REGEX "--seed: must be an integer >= 0" NO_FILE ${_out}/bad_trains/train.csv)
pinpoint_cli_test(train_config_folder ARGS train --mode state --config ${_data} --out ${_out}/bad_traind --updates 1
  EXIT 2 REGEX "is a folder, not a configuration file" NO_FILE ${_out}/bad_traind/train.csv)
pinpoint_cli_test(train_existing_run ARGS train --mode state --config ${_tiny} --out ${_w}/state --updates 2
  EXIT 2 REGEX "state: holds a training run \\(checkpoint.bin, train.csv, eval.csv, train.toml\\); continue it with --resume")
pinpoint_cli_test(train_resume_mode_conflict ARGS train --resume --mode image --out ${_w}/state --updates 2
  EXIT 2 REGEX "--mode image conflicts with [^ ]*state/checkpoint.bin \\(mode state\\)")
pinpoint_cli_test(train_resume_config_conflict ARGS train --resume --config ${_data}/config_no_camera.toml --out ${_w}/state --updates 2
  EXIT 2 REGEX "config_no_camera.toml: its world configuration differs from that of")
pinpoint_cli_test(train_resume_seed_conflict ARGS train --resume --seed 9 --out ${_w}/state --updates 2
  EXIT 2 REGEX "--seed 9 conflicts with [^ ]*checkpoint.bin \\(seed 1\\)")
pinpoint_cli_test(train_resume_overwrite ARGS train --resume --overwrite --out ${_w}/state --updates 2
  EXIT 2 REGEX "give one")
set_tests_properties(cli.train_existing_run cli.train_resume_mode_conflict cli.train_resume_config_conflict
  cli.train_resume_seed_conflict cli.train_resume_overwrite PROPERTIES FIXTURES_REQUIRED weights_state)
set(_ow ${_out}/overwrite)
add_test(NAME cli.train_ow_clean COMMAND ${CMAKE_COMMAND} -E rm -rf ${_ow})
pinpoint_cli_test(train_ow_first ARGS train --mode state --config ${_tiny} --out ${_ow} --updates 1 --threads 1
  EXIT 0 REGEX "1 updates done")
add_test(NAME cli.train_ow_stale COMMAND ${CMAKE_COMMAND} -E touch ${_ow}/best.bin ${_ow}/checkpoint.bin.tmp.999999999)
pinpoint_cli_test(train_ow_resume ARGS train --resume --mode state --config ${_tiny} --out ${_ow} --updates 2 --threads 1
  EXIT 0 REGEX "2 updates done.*removed checkpoint.bin.tmp.999999999, left by a run that died"
  NO_FILE ${_ow}/checkpoint.bin.tmp.999999999)
pinpoint_cli_test(train_ow_overwrite ARGS train --mode state --config ${_tiny} --out ${_ow} --updates 1 --threads 1 --overwrite
  EXIT 0 REGEX "1 updates done.*--overwrite: removed the earlier run's checkpoint.bin, best.bin, train.csv" NO_FILE ${_ow}/best.bin)
set_tests_properties(cli.train_ow_clean PROPERTIES FIXTURES_SETUP train_ow_clean)
set_tests_properties(cli.train_ow_first PROPERTIES FIXTURES_REQUIRED train_ow_clean FIXTURES_SETUP train_ow_first)
set_tests_properties(cli.train_ow_stale PROPERTIES FIXTURES_REQUIRED train_ow_first FIXTURES_SETUP train_ow_stale)
set_tests_properties(cli.train_ow_resume PROPERTIES FIXTURES_REQUIRED train_ow_stale FIXTURES_SETUP train_ow_resume)
set_tests_properties(cli.train_ow_overwrite PROPERTIES FIXTURES_REQUIRED train_ow_resume)

# Damaged checkpoints and blobs (written at test time by tests/make_bad_inputs.cpp from
# the tiny run's files), a 50 MB binary line: refused, the echo cut.
add_executable(make_bad_inputs ${PROJECT_SOURCE_DIR}/tests/make_bad_inputs.cpp)
target_link_libraries(make_bad_inputs PRIVATE pinpoint_train)
pinpoint_warnings(make_bad_inputs)
set(_bad ${_out}/bad_inputs)
add_test(NAME cli.bad_inputs_make COMMAND ${CMAKE_COMMAND} -E make_directory ${_bad})
add_test(NAME cli.bad_inputs_write COMMAND make_bad_inputs ${_bad} ${_w}/image/checkpoint.bin ${_w}/image.blob)
set_tests_properties(cli.bad_inputs_make PROPERTIES FIXTURES_SETUP bad_dir)
set_tests_properties(cli.bad_inputs_write PROPERTIES FIXTURES_REQUIRED "bad_dir;weights_blob" FIXTURES_SETUP bad_inputs)
pinpoint_cli_test(checkpoint_flipped ARGS eval --guidance policy --weights ${_bad}/flipped.bin --episodes 1 --out ${_bad}/e1
  EXIT 2 REGEX "flipped.bin: checkpoint checksum mismatch" NO_FILE ${_bad}/e1/summary.json)
pinpoint_cli_test(checkpoint_nan ARGS eval --guidance policy --weights ${_bad}/nan.bin --episodes 1 --out ${_bad}/e2
  EXIT 2 REGEX "nan.bin: checkpoint parameter 0 of [0-9]+ is NaN" NO_FILE ${_bad}/e2/summary.json)
pinpoint_cli_test(export_nan ARGS export --checkpoint ${_bad}/nan.bin --out ${_bad}/nan_weights.hpp --episodes 1
  EXIT 2 REGEX "nan.bin: checkpoint parameter 0 of [0-9]+ is NaN" NO_FILE ${_bad}/nan_weights.hpp)
pinpoint_cli_test(export_flipped ARGS export --checkpoint ${_bad}/flipped.bin --blob ${_bad}/flipped_out.blob --episodes 1
  EXIT 2 REGEX "checksum mismatch" NO_FILE ${_bad}/flipped_out.blob)
pinpoint_cli_test(checkpoint_huge_count ARGS eval --guidance policy --weights ${_bad}/hugecount.bin --episodes 1 --out ${_bad}/e3
  EXIT 2 REGEX "hugecount.bin: checkpoint truncated at byte [0-9]+ \\(or corrupt\\): a count of 4611686018427387904 elements"
  NO_FILE ${_bad}/e3/summary.json)
pinpoint_cli_test(blob_flipped ARGS eval --guidance policy --weights ${_bad}/blob_flipped.blob --episodes 1 --out ${_bad}/e4
  EXIT 2 REGEX "blob_flipped.blob: weights rejected by the flight module's init\\(\\): content hash mismatch" NO_FILE ${_bad}/e4/summary.json)
pinpoint_cli_test(scenario_binary_header ARGS eval --scenarios ${_bad}/binary_header.csv --out ${_bad}/e5
  EXIT 2 REGEX "binary_header.csv:1: not a text CSV: the first line \\(50000000 bytes\\)" MAX_CHARS 600 NO_FILE ${_bad}/e5/summary.json)
pinpoint_cli_test(trajectory_binary_header ARGS render --trajectory ${_bad}/binary_header.csv --out ${_bad}/e6
  EXIT 2 REGEX "binary_header.csv:1: not a trajectory CSV: not a text CSV" MAX_CHARS 600)
# A huge count in a file without the trailer: read (asked for) and refused without bad_alloc.
set_tests_properties(cli.checkpoint_huge_count PROPERTIES ENVIRONMENT PINPOINT_UNVERIFIED_CHECKPOINTS=1)
set_tests_properties(cli.checkpoint_flipped cli.checkpoint_nan cli.export_nan cli.export_flipped cli.checkpoint_huge_count
  cli.blob_flipped cli.scenario_binary_header cli.trajectory_binary_header PROPERTIES FIXTURES_REQUIRED bad_inputs)

# ONNX out and in (ground/onnx/): the tiny image run's network exported as a graph of one
# step, imported back into a checkpoint whose blob is the original's byte for byte and
# which flies; damaged graphs (tests/make_bad_onnx.cpp) refused naming file, tensor, value.
set(_ox ${_out}/onnx)
add_test(NAME cli.onnx_clean COMMAND ${CMAKE_COMMAND} -E rm -rf ${_ox})
add_test(NAME cli.onnx_make_dir COMMAND ${CMAKE_COMMAND} -E make_directory ${_ox})
pinpoint_cli_test(onnx_export EXIT 0 REGEX "wrote [^ ]*image.onnx \\(ONNX graph of one step, opset 13"
  ARGS export --checkpoint ${_w}/image/checkpoint.bin --onnx ${_ox}/image.onnx --blob ${_ox}/image.blob --episodes 1
  FILE ${_ox}/image.onnx)
pinpoint_cli_test(onnx_import EXIT 0 REGEX "import: wrote [^ ]*imported.bin \\(image-mode checkpoint"
  ARGS import --onnx ${_ox}/image.onnx --out ${_ox}/imported.bin FILE ${_ox}/imported.bin)
pinpoint_cli_test(onnx_import_exists EXIT 2 REGEX "imported.bin exists; --overwrite replaces it"
  ARGS import --onnx ${_ox}/image.onnx --out ${_ox}/imported.bin)
pinpoint_cli_test(onnx_export_imported EXIT 0 REGEX "float weight blob"
  ARGS export --checkpoint ${_ox}/imported.bin --blob ${_ox}/imported.blob --episodes 1 FILE ${_ox}/imported.blob)
add_test(NAME cli.onnx_blob_identical COMMAND ${CMAKE_COMMAND} -E compare_files ${_ox}/image.blob ${_ox}/imported.blob)
pinpoint_cli_test(onnx_eval_imported EXIT 0 REGEX "checkpoint:[^ ]*imported.bin \\(image, update 1\\) float"
  ARGS eval --guidance policy --weights ${_ox}/imported.bin --config ${_tiny} --episodes 2 --threads 1
  --out ${_ox}/eval FILE ${_ox}/eval/summary.json)
pinpoint_cli_test(onnx_export_state EXIT 2 REGEX "'state' mode checkpoint"
  ARGS export --checkpoint ${_w}/state/checkpoint.bin --onnx ${_ox}/state.onnx --episodes 1 NO_FILE ${_ox}/state.onnx)
add_executable(make_bad_onnx ${PROJECT_SOURCE_DIR}/tests/make_bad_onnx.cpp)
target_link_libraries(make_bad_onnx PRIVATE pinpoint_onnx)
pinpoint_warnings(make_bad_onnx)
add_test(NAME cli.onnx_bad_write COMMAND make_bad_onnx ${_ox} ${_ox}/image.onnx)
pinpoint_cli_test(onnx_truncated EXIT 2 REGEX "truncated.onnx: ONNX model: truncated: field 7 declares [0-9]+ bytes"
  ARGS import --onnx ${_ox}/truncated.onnx --out ${_ox}/b1.bin NO_FILE ${_ox}/b1.bin)
pinpoint_cli_test(onnx_unsupported_op EXIT 2 REGEX "relu.onnx: ONNX graph.node\\[[0-9]+\\] 'conv2.tanh' \\(Relu\\): unsupported op 'Relu'"
  ARGS import --onnx ${_ox}/relu.onnx --out ${_ox}/b2.bin NO_FILE ${_ox}/b2.bin)
pinpoint_cli_test(onnx_missing_initializer EXIT 2 REGEX "missing_init.onnx: ONNX initializer 'fc2.bias': missing"
  ARGS import --onnx ${_ox}/missing_init.onnx --out ${_ox}/b3.bin NO_FILE ${_ox}/b3.bin)
pinpoint_cli_test(onnx_wrong_shape EXIT 2 REGEX "wrong_shape.onnx: ONNX initializer 'conv1.weight': shape \\[4, 1, 5, 5\\], expected \\[4, 1, 3, 3\\]"
  ARGS import --onnx ${_ox}/wrong_shape.onnx --out ${_ox}/b4.bin NO_FILE ${_ox}/b4.bin)
pinpoint_cli_test(onnx_no_frame_norm EXIT 2 REGEX "no_frame_norm.onnx: ONNX graph without metadata_props 'pinpoint.frame_norm': give --frame-norm"
  ARGS import --onnx ${_ox}/no_frame_norm.onnx --out ${_ox}/b5.bin NO_FILE ${_ox}/b5.bin)
pinpoint_cli_test(onnx_frame_norm_given EXIT 0 REGEX "import: wrote"
  ARGS import --onnx ${_ox}/no_frame_norm.onnx --frame-norm none --out ${_ox}/b6.bin FILE ${_ox}/b6.bin)
pinpoint_cli_test(onnx_gru_lbr0 EXIT 2 REGEX "lbr0.onnx: ONNX graph.node\\[[0-9]+\\] 'gru' \\(GRU\\): linear_before_reset 0, expected 1"
  ARGS import --onnx ${_ox}/lbr0.onnx --out ${_ox}/b7.bin NO_FILE ${_ox}/b7.bin)
pinpoint_cli_test(onnx_not_onnx EXIT 2 REGEX "scenarios_ok.csv: (ONNX|not an ONNX model)"
  ARGS import --onnx ${_data}/scenarios_ok.csv --out ${_ox}/b8.bin NO_FILE ${_ox}/b8.bin)
pinpoint_cli_test(onnx_missing_file EXIT 2 REGEX "does_not_exist.onnx"
  ARGS import --onnx ${_data}/does_not_exist.onnx --out ${_ox}/b9.bin NO_FILE ${_ox}/b9.bin)
set_tests_properties(cli.onnx_clean PROPERTIES FIXTURES_SETUP onnx_clean)
set_tests_properties(cli.onnx_make_dir PROPERTIES FIXTURES_REQUIRED onnx_clean FIXTURES_SETUP onnx_dir)
set_tests_properties(cli.onnx_export PROPERTIES FIXTURES_REQUIRED "weights_image;onnx_dir" FIXTURES_SETUP onnx_graph)
set_tests_properties(cli.onnx_export_state PROPERTIES FIXTURES_REQUIRED "weights_state;onnx_dir")
set_tests_properties(cli.onnx_import PROPERTIES FIXTURES_REQUIRED onnx_graph FIXTURES_SETUP onnx_imported)
set_tests_properties(cli.onnx_import_exists cli.onnx_eval_imported PROPERTIES FIXTURES_REQUIRED onnx_imported)
set_tests_properties(cli.onnx_export_imported PROPERTIES FIXTURES_REQUIRED onnx_imported FIXTURES_SETUP onnx_reexported)
set_tests_properties(cli.onnx_blob_identical PROPERTIES FIXTURES_REQUIRED onnx_reexported)
set_tests_properties(cli.onnx_bad_write PROPERTIES FIXTURES_REQUIRED onnx_graph FIXTURES_SETUP onnx_bad)
set_tests_properties(cli.onnx_truncated cli.onnx_unsupported_op cli.onnx_missing_initializer cli.onnx_wrong_shape
  cli.onnx_no_frame_norm cli.onnx_frame_norm_given cli.onnx_gru_lbr0 PROPERTIES FIXTURES_REQUIRED onnx_bad)
set_tests_properties(cli.onnx_not_onnx cli.onnx_missing_file PROPERTIES FIXTURES_REQUIRED onnx_dir)

# hil: a flight computer that is not one, never answers, crashes or stops reading fails
# the run with a message (and does not hang it).
set(_fc $<TARGET_FILE:flight_computer>)
# A refused run leaves an earlier run's folder as it was: start from none.
add_test(NAME cli.hil_bad_clean COMMAND ${CMAKE_COMMAND} -E rm -rf ${_out}/hil_bad1 ${_out}/hil_bad2 ${_out}/hil_bad3
  ${_out}/hil_bad4 ${_out}/hil_bad5 ${_out}/hil_bad6 ${_out}/hil_bad7 ${_out}/hil_bad8)
set_tests_properties(cli.hil_bad_clean PROPERTIES FIXTURES_SETUP hil_bad_clean)
pinpoint_cli_test(hil_fc_folder ARGS hil --flight-exe ${_data} --episodes 1 --out ${_out}/hil_bad1
  EXIT 2 REGEX "--flight-exe: [^ ]*tests/data: is a folder" NO_FILE ${_out}/hil_bad1/summary.json)
pinpoint_cli_test(hil_fc_not_executable ARGS hil --flight-exe ${_data}/fc_not_executable.sh --episodes 1 --out ${_out}/hil_bad2
  EXIT 2 REGEX "fc_not_executable.sh: not executable" NO_FILE ${_out}/hil_bad2/summary.json)
pinpoint_cli_test(hil_fc_true ARGS hil --flight-exe /bin/true --episodes 1 --out ${_out}/hil_bad3
  EXIT 2 REGEX "did not acknowledge the reset of episode 0 .*exit status 0.*/bin/true --arith float" NO_FILE ${_out}/hil_bad3/summary.json)
pinpoint_cli_test(hil_fc_cat ARGS hil --flight-exe /bin/cat --episodes 1 --out ${_out}/hil_bad4
  EXIT 2 REGEX "did not acknowledge the reset|never answered" NO_FILE ${_out}/hil_bad4/summary.json)
pinpoint_cli_test(hil_fc_crash ARGS hil --flight-exe ${_data}/fc_crash.sh --episodes 1 --out ${_out}/hil_bad5
  EXIT 2 REGEX "did not acknowledge the reset of episode 0 .*killed by signal 11" NO_FILE ${_out}/hil_bad5/summary.json)
pinpoint_cli_test(hil_fc_exits_midrun ARGS hil --flight-exe ${_fc} --runner ${_data}/fc_exits_midrun.sh --episodes 1
  --out ${_out}/hil_bad6 EXIT 2 REGEX "crashed or stopped reading during the run \\(episodes 0\\)" NO_FILE ${_out}/hil_bad6/summary.json)
pinpoint_cli_test(hil_fc_stops_reading ARGS hil --flight-exe ${_fc} --runner ${_data}/fc_stops_reading.sh --episodes 1
  --deadline-ms 50 --out ${_out}/hil_bad7 EXIT 2 REGEX "crashed or stopped reading during the run \\(episodes 0 \\(stopped reading\\)\\)"
  NO_FILE ${_out}/hil_bad7/summary.json)
pinpoint_cli_test(hil_threads_zero ARGS hil --flight-exe ${_fc} --threads 0 --episodes 1 --out ${_out}/hil_bad8
  EXIT 2 REGEX "--threads: must be >= 1")
set_tests_properties(cli.hil_fc_cat cli.hil_fc_exits_midrun cli.hil_fc_stops_reading PROPERTIES TIMEOUT 120)
set_tests_properties(cli.hil_fc_folder cli.hil_fc_not_executable cli.hil_fc_true cli.hil_fc_cat cli.hil_fc_crash
  cli.hil_fc_exits_midrun cli.hil_fc_stops_reading cli.hil_threads_zero PROPERTIES FIXTURES_REQUIRED hil_bad_clean)

# The flight module cannot honour another frame size or guidance period: refused, both
# values named, nothing written (before, every step flew the fallback command).
pinpoint_cli_test(eval_policy_camera_size EXIT 2 REGEX "camera.size = 32, but the flight module's network takes 16 x 16"
  ARGS eval --guidance policy --config ${_data}/config_camera_32.toml --episodes 1 --out ${_out}/cam32 NO_FILE ${_out}/cam32/summary.json)
pinpoint_cli_test(eval_policy_period EXIT 2 REGEX "episode.dt_s = 0.1 s, but the flight module is built for a 0.2 s guidance period"
  ARGS eval --guidance policy --config ${_data}/config_dt_0p1.toml --episodes 1 --out ${_out}/dt01 NO_FILE ${_out}/dt01/summary.json)
pinpoint_cli_test(hil_camera_size EXIT 2 REGEX "camera.size = 32"
  ARGS hil --flight-exe $<TARGET_FILE:flight_computer> --config ${_data}/config_camera_32.toml --episodes 1 --out ${_out}/hcam32
  NO_FILE ${_out}/hcam32/summary.json)
pinpoint_cli_test(eval_zemzev_any_camera_size EXIT 0 REGEX "pos mean"
  ARGS eval --guidance zemzev --config ${_data}/config_camera_32.toml --episodes 1 --out ${_out}/zcam32)

# The bad-input suites: every case of the robustness audits (tests/bad_inputs.sh) and the
# generated ones (tests/generated_bad_inputs.sh: every configuration key at and beyond
# its range ends, every reader fed special files): 0 crashes, 0 hangs, 0 internal errors.
add_test(NAME cli.bad_inputs_suite COMMAND bash ${PROJECT_SOURCE_DIR}/tests/bad_inputs.sh ${PROJECT_BINARY_DIR})
add_test(NAME cli.generated_bad_inputs COMMAND bash ${PROJECT_SOURCE_DIR}/tests/generated_bad_inputs.sh ${PROJECT_BINARY_DIR})
set_tests_properties(cli.bad_inputs_suite cli.generated_bad_inputs PROPERTIES TIMEOUT 1500
  FAIL_REGULAR_EXPRESSION "crashes: [1-9]|hangs: [1-9]|other: [1-9]")
