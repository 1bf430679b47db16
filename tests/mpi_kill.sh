#!/usr/bin/env bash
# tests/mpi_kill.sh - a rank killed during `mpirun -np 2 pinpoint train` (ctest
# mpi.train_rank_killed): the run stops with a message naming the rank, and the last
# checkpoint is whole: one process resumes it.
#   tests/mpi_kill.sh PINPOINT SOURCE_DIR OUT MPIRUN [MPIRUN_OPTIONS...]
set -uo pipefail
pinpoint=$1 src=$2 out=$3
shift 3
rm -rf "$out" && mkdir -p "$out"
log=$out/mpirun.log
"$@" -np 2 "$pinpoint" train --mode state --config "$src/tests/data/train_mpi.toml" --threads 1 \
  --out "$out/run" --updates 100000 >"$log" 2>&1 &
launcher=$!
fail() { echo "FAIL: $*"; echo "--- mpirun output ---"; cat "$log"; kill -9 "$launcher" 2>/dev/null; exit 1; }

# Wait for a few updates' checkpoints, then kill rank 1 (a child of this launcher).
for _ in $(seq 600); do
  [ -f "$out/run/train.csv" ] && [ "$(wc -l <"$out/run/train.csv")" -ge 4 ] && break
  sleep 0.1
done
[ -f "$out/run/checkpoint.bin" ] || fail "no checkpoint after 60 s"
victim=""
for pid in $(pgrep -P "$launcher"); do
  if tr '\0' '\n' <"/proc/$pid/environ" 2>/dev/null | grep -qx "OMPI_COMM_WORLD_RANK=1"; then victim=$pid; fi
done
[ -n "$victim" ] || fail "rank 1 not found among the children of mpirun ($launcher)"
kill -9 "$victim"
status=0
for _ in $(seq 300); do  # the launcher must end the run by itself (30 s)
  kill -0 "$launcher" 2>/dev/null || break
  sleep 0.1
done
if kill -0 "$launcher" 2>/dev/null; then fail "the run did not stop within 30 s of rank 1's death"; fi
wait "$launcher"; status=$?
[ "$status" -ne 0 ] || fail "mpirun exited 0 after a rank was killed"
grep -Eq "rank 1 .*(signal 9|Killed)" "$log" || fail "the message does not name the killed rank"
echo "mpirun stopped with status $status:"
grep -E "rank 1" "$log" | head -3

# The checkpoint is whole: one process continues the run from it.
done_updates=$(($(wc -l <"$out/run/train.csv") - 1))
"$pinpoint" train --resume --out "$out/run" --updates $((done_updates + 1)) --threads 1 >"$out/resume.log" 2>&1 ||
  { cat "$out/resume.log"; fail "the checkpoint left by the killed run does not resume"; }
grep -q "updates done" "$out/resume.log" || fail "resume printed no summary"
echo "resumed from the checkpoint: $(tail -1 "$out/resume.log")"
