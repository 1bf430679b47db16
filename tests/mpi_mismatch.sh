#!/usr/bin/env bash
# tests/mpi_mismatch.sh - ranks of one run started with different arguments (an MPMD
# launch, ctest mpi.ranks_with_other_arguments_refused) are refused before any work: exit
# status 2, a message naming the rank and the argument, and no output folder.
#   tests/mpi_mismatch.sh PINPOINT OUT MPIRUN [MPIRUN_OPTIONS...]
set -uo pipefail
pinpoint=$1 out=$2
shift 2
rm -rf "$out" && mkdir -p "$out"
log=$out/mpirun.log
"$@" -np 1 "$pinpoint" eval --episodes 2 --seed 1 --optimal none --out "$out/run" : \
  -np 1 "$pinpoint" eval --episodes 2 --seed 2 --optimal none --out "$out/run" >"$log" 2>&1
status=$?
fail() { echo "FAIL: $*"; echo "--- mpirun output ---"; cat "$log"; exit 1; }
[ "$status" -ne 0 ] || fail "mpirun exited 0 with ranks of different seeds"
grep -q "rank 1 was started with other arguments than rank 0 (argument 5: '2' against '1')" "$log" ||
  fail "the message does not name the rank and the argument"
[ ! -e "$out/run" ] || fail "an output folder was written"
echo "refused with status $status: $(grep -m1 'other arguments' "$log")"
