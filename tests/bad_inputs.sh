#!/bin/bash
# Every bad input of the robustness audit (the cases of tests/test_cli.cmake) against the built `pinpoint`, each outcome classified:
# refused (exit 2 with "pinpoint: error: ..."), crash (a signal, or exit 3 "internal
# error"), hang (killed after 180 s), other. Usage: tests/bad_inputs.sh [BUILD_DIR]
# (default build/release, built with the tests). Writes only into a fresh temporary
# folder; prints one line per input and the totals. The same cases are ctest tests
# (tests/test_cli.cmake); this script gives the figure in one go.
R=$(cd "$(dirname "$0")/.." && pwd); BUILD=$(cd "${1:-$R/build/release}" && pwd); P=$BUILD/bin/pinpoint; D=$R/tests/data; FC=$BUILD/bin/flight_computer
B=$(mktemp -d "${TMPDIR:-/tmp}/pinpoint_bad_inputs.XXXXXX")
T=$D/train_tiny.toml
nice -n 15 $P train --mode image --config $T --out $B/image --updates 1 --threads 1 >/dev/null 2>&1 || echo "setup image failed"
nice -n 15 $P train --mode state --config $T --out $B/state --updates 1 --threads 1 >/dev/null 2>&1 || echo "setup state failed"
nice -n 15 $P export --checkpoint $B/image/checkpoint.bin --blob $B/image.blob --episodes 1 >/dev/null 2>&1 || echo "setup blob failed"
mkdir -p $B/bad && $BUILD/tools/make_bad_inputs $B/bad $B/image/checkpoint.bin $B/image.blob
mkdir -p $B/foreign && touch $B/foreign/notes.txt
tried=0; refused=0; crashes=0; hangs=0; other=0
run() {  # name, args...
  local name=$1; shift; tried=$((tried+1))
  local out; out=$(cd $B && timeout -s KILL 180 nice -n 15 "$@" 2>&1); local rc=$?
  local msg; msg=$(printf '%s' "$out" | grep -a "pinpoint: error:\|internal error" | head -1 | cut -c1-230)
  local len=${#out}
  if [ $rc -eq 137 ]; then hangs=$((hangs+1)); kind=HANG
  elif [ $rc -ge 128 ] || [ $rc -eq 3 ]; then crashes=$((crashes+1)); kind=CRASH
  elif [ $rc -eq 2 ] && [ -n "$msg" ]; then refused=$((refused+1)); kind=refused
  else other=$((other+1)); kind="OTHER(rc=$rc)"; fi
  printf '%-28s %-8s rc=%-3s out=%-6s %s\n' "$name" "$kind" "$rc" "$len" "$msg"
}
H="id,x,y,z,vx,vy,vz,g_scale,m0_scale,failure_axis,failure_factor"
run train_existing_run        $P train --mode state --config $T --out $B/state --updates 2
run train_updates_0           $P train --mode state --config $T --out $B/t0 --updates 0
run train_threads_-1          $P train --mode state --config $T --out $B/t1 --updates 1 --threads -1
run train_seed_-1             $P train --mode state --config $T --out $B/t2 --updates 1 --seed -1
run train_minutes_-2          $P train --mode state --config $T --out $B/t3 --minutes -2
run train_config_dir          $P train --mode state --config $D --out $B/t4 --updates 1
run resume_mode_conflict      $P train --resume --mode image --out $B/state --updates 2
run resume_config_conflict    $P train --resume --config $D/config_no_camera.toml --out $B/state --updates 2
run resume_seed_conflict      $P train --resume --seed 9 --out $B/state --updates 2
run resume_and_overwrite      $P train --resume --overwrite --out $B/state --updates 2
run resume_no_checkpoint      $P train --resume --out $B/nothing --updates 2
run eval_foreign_folder       $P eval --episodes 1 --out $B/foreign
run hil_not_executable        $P hil --flight-exe $D/fc_not_executable.sh --episodes 1 --out $B/h1
run hil_directory             $P hil --flight-exe $D --episodes 1 --out $B/h2
run hil_bin_true              $P hil --flight-exe /bin/true --episodes 1 --out $B/h3
run hil_bin_cat               $P hil --flight-exe /bin/cat --episodes 1 --out $B/h4
run hil_crashing_program      $P hil --flight-exe $D/fc_crash.sh --episodes 1 --out $B/h5
run hil_exits_mid_episode     $P hil --flight-exe $FC --runner $D/fc_exits_midrun.sh --episodes 1 --out $B/h6
run hil_stops_reading         $P hil --flight-exe $FC --runner $D/fc_stops_reading.sh --episodes 1 --out $B/h7
run hil_threads_0             $P hil --flight-exe $FC --threads 0 --episodes 1 --out $B/h8
run ckpt_flipped_eval         $P eval --guidance policy --weights $B/bad/flipped.bin --episodes 1 --out $B/e1
run ckpt_flipped_export       $P export --checkpoint $B/bad/flipped.bin --blob $B/x.blob --episodes 1
run ckpt_nan_eval             $P eval --guidance policy --weights $B/bad/nan.bin --episodes 1 --out $B/e2
run ckpt_nan_export           $P export --checkpoint $B/bad/nan.bin --out $B/nan.hpp --episodes 1
run ckpt_huge_count           $P eval --guidance policy --weights $B/bad/hugecount.bin --episodes 1 --out $B/e3
run blob_flipped              $P eval --guidance policy --weights $B/bad/blob_flipped.blob --episodes 1 --out $B/e4
run scn_z_1e308               $P eval --scenarios $D/scenarios_z_huge.csv --out $B/s1
run scn_vx_1e300              $P eval --scenarios $D/scenarios_vx_huge.csv --out $B/s2
run scn_z_1e-300              $P eval --scenarios $D/scenarios_z_tiny.csv --out $B/s3
run scn_duplicate_id          $P eval --scenarios $D/scenarios_duplicate_id.csv --out $B/s4
run scn_id_-5                 $P eval --scenarios $D/scenarios_negative_id.csv --out $B/s5
run scn_id_20_digits          $P eval --scenarios $D/scenarios_huge_id.csv --out $B/s6
run scn_bom                   $P eval --scenarios $D/scenarios_bom.csv --out $B/s7
run scn_directory             $P eval --scenarios $D --out $B/s8
run scn_50MB_binary_header    $P eval --scenarios $B/bad/binary_header.csv --out $B/s9
run eval_config_dir           $P eval --config $D --episodes 1 --out $B/c1
run config_dump_dir           $P config --config $D
run eval_threads_-1           $P eval --episodes 1 --threads -1 --out $B/c2
run eval_seed_-1              $P eval --episodes 1 --seed -1 --out $B/c3
run sim_seed_-1               $P sim --seed -1 --out $B/c4.csv
run weights_seed_-1           $P weights --random --seed -1 --out $B/c5.hpp
run render_at_nan             $P render --at nan,0,2000 --out $B/r1
run render_at_inf             $P render --at 0,0,inf --out $B/r2
run render_traj_nan_y         $P render --trajectory $D/trajectory_nan.csv --out $B/r3
run render_traj_directory     $P render --trajectory $D --out $B/r4
run render_traj_50MB_binary   $P render --trajectory $B/bad/binary_header.csv --out $B/r5
run parser_missing_out        $P eval --episodes 2
run parser_unknown_option     $P eval --episodez 2 --out $B/p1
run parser_bad_value          $P eval --episodes many --out $B/p2
run parser_no_subcommand      $P
# ---- second round: data loss, silent wrong results, special files -----------------------
nofile() { [ ! -e "$1" ] || { echo "  but $1 exists"; other=$((other+1)); }; }
mkdir -p $B/withgit/.git $B/withenv $B/withnote/trajectories $B/withrun/old
touch $B/withgit/summary.json $B/withgit/.git/HEAD $B/withenv/summary.json $B/withenv/.env
touch $B/withnote/summary.json $B/withnote/trajectories/notes.txt $B/withrun/old/run.json $B/withrun/old/my_notes.md
run out_with_git              $P eval --episodes 1 --out $B/withgit
run out_with_dotenv           $P eval --episodes 1 --out $B/withenv
run out_note_in_trajectories  $P eval --episodes 1 --out $B/withnote
run out_note_in_run_folder    $P eval --episodes 1 --out $B/withrun
for f in withgit/.git/HEAD withenv/.env withnote/trajectories/notes.txt withrun/old/my_notes.md; do
  [ -e $B/$f ] || { echo "  LOST $f"; other=$((other+1)); }
done
run seed_2_64                 $P eval --episodes 1 --seed 18446744073709551616 --out $B/q1
run render_size_-1            $P render --at 0,0,2000 --size -1 --out $B/q2
run render_companion_huge     $P render --at 0,0,2000 --companion 100000 --out $B/q3
run hil_inject_every_-1       $P hil --flight-exe $FC --inject drop --inject-every -1 --episodes 1 --out $B/q4
run optimal_nodes_huge        $P optimal --episodes 1 --nodes 100000000 --out $B/q5
run train_threads_huge        $P train --mode state --config $T --out $B/q6 --updates 1 --threads 100000
head -c -16 $B/image/checkpoint.bin > $B/bad/untrailed.bin
run ckpt_trailer_cut          $P export --checkpoint $B/bad/untrailed.bin --out $B/q7.hpp --episodes 1
nofile $B/q7.hpp
run weights_dev_zero          $P eval --guidance policy --weights /dev/zero --episodes 1 --out $B/q8
mkfifo $B/fifo
run weights_fifo              $P eval --guidance policy --weights $B/fifo --episodes 1 --out $B/q9
run checkpoint_fifo           $P export --checkpoint $B/fifo --out $B/q10.hpp
printf '%s\n0,1750,0,2350,-90,0,-25,1,0.5,-1,1\n' "$H" > $B/wet_below_dry.csv
run scn_wet_below_dry         $P eval --scenarios $B/wet_below_dry.csv --out $B/q11
nice -n 15 $P optimal --scenarios $D/scenarios_ok.csv --out $B/opt >/dev/null 2>&1 || echo "setup optimal failed"
awk 'NR==1 || NR==2 {print} NR==2 {print}' $B/opt/optimal.csv > $B/opt_dup.csv
run optimal_duplicate_id      $P eval --scenarios $D/scenarios_ok.csv --optimal $B/opt_dup.csv --out $B/q12
sed '2s/^0,1750,/0,1751,/' $B/opt/optimal.csv > $B/opt_other.csv
run optimal_other_scenario    $P eval --scenarios $D/scenarios_ok.csv --optimal $B/opt_other.csv --out $B/q13
touch $B/afile
run diagnose_out_is_a_file    $P diagnose --checkpoint $B/image/checkpoint.bin --episodes 1 --out $B/afile
run select_not_a_run          $P select --run $B/foreign
run select_episodes_0         $P select --run $B/image --episodes 0
run select_world_missing      $P select --run $B/image --world $B/nothing.toml --episodes 1
run select_arith_bad          $P select --run $B/image --arith double --episodes 1
printf '[train]\nmodee = "state"\n' > $B/misspelt.toml
run config_misspelt_train_key $P config --config $B/misspelt.toml
cp -r $B/state $B/garbage && printf 'garbage,row\n' >> $B/garbage/train.csv
run resume_garbage_train_row  $P train --resume --out $B/garbage --updates 2
cp -r $B/state $B/cut && head -c -40 $B/state/train.csv > $B/cut/train.csv
run resume_cut_train_row      $P train --resume --out $B/cut --updates 2
run nav_profile_band_tiny     $P nav-profile --sizes 16 --episodes 1 --band 1e-300 --out $B/q14
run nav_profile_band_huge     $P nav-profile --sizes 16 --episodes 1 --band 1e300 --out $B/q15
printf '[camera]\nfocal_mm = 1.0\n' > $B/focal1.toml
run config_focal_1mm          $P eval --episodes 1 --config $B/focal1.toml --out $B/q16
nice -n 15 $P export --checkpoint $B/image/checkpoint.bin --onnx $B/image.onnx --episodes 1 >/dev/null 2>&1 || echo "setup onnx failed"
mkdir -p $B/onnx && $BUILD/tools/make_bad_onnx $B/onnx $B/image.onnx
run onnx_truncated            $P import --onnx $B/onnx/truncated.onnx --out $B/o1.bin
run onnx_unsupported_op       $P import --onnx $B/onnx/relu.onnx --out $B/o2.bin
run onnx_missing_initializer  $P import --onnx $B/onnx/missing_init.onnx --out $B/o3.bin
run onnx_wrong_shape          $P import --onnx $B/onnx/wrong_shape.onnx --out $B/o4.bin
run onnx_no_frame_norm        $P import --onnx $B/onnx/no_frame_norm.onnx --out $B/o5.bin
run onnx_gru_lbr0             $P import --onnx $B/onnx/lbr0.onnx --out $B/o6.bin
run onnx_frame_norm_conflict  $P import --onnx $B/image.onnx --frame-norm standardise --out $B/o7.bin
run onnx_dev_zero             $P import --onnx /dev/zero --out $B/o8.bin
run onnx_fifo                 $P import --onnx $B/fifo --out $B/o9.bin
run onnx_csv                  $P import --onnx $D/scenarios_ok.csv --out $B/o10.bin
run onnx_state_export         $P export --checkpoint $B/state/checkpoint.bin --onnx $B/o11.onnx --episodes 1
for f in o1.bin o2.bin o3.bin o4.bin o5.bin o6.bin o7.bin o8.bin o9.bin o10.bin o11.onnx; do nofile $B/$f; done
echo "bad inputs tried: $tried, refused cleanly: $refused, crashes: $crashes, hangs: $hangs, other: $other"
rm -rf "$B"
[ $((crashes + hangs + other)) -eq 0 ]
