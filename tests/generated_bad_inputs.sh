#!/bin/bash
# Generated bad inputs (property-style): every file reader fed special files (a folder,
# a FIFO, /dev/zero, an empty, a truncated and a binary file, a missing one) and numeric
# options at and beyond their ends (the configuration keys are generated in-process by
# test_config and test_train_config). The property: pinpoint never crashes (a
# signal, or exit 3 "internal error"), never hangs (killed after 60 s), and a refusal
# is exit 2 with "pinpoint: error:". Usage: tests/generated_bad_inputs.sh [BUILD_DIR]
# Writes only into a fresh temporary folder; prints the failures and the totals.
R=$(cd "$(dirname "$0")/.." && pwd); BUILD=$(cd "${1:-$R/build/release}" && pwd); P=$BUILD/bin/pinpoint
B=$(mktemp -d "${TMPDIR:-/tmp}/pinpoint_generated.XXXXXX")
trap 'rm -rf "$B"' EXIT
tried=0; clean=0; crashes=0; hangs=0; other=0
check() {  # name, args...: exit 0 or a clean refusal is fine
  local name=$1; shift; tried=$((tried+1))
  local out; out=$(cd $B && timeout -s KILL 60 nice -n 15 "$@" 2>&1 </dev/null); local rc=$?
  if [ $rc -eq 137 ]; then hangs=$((hangs+1)); echo "HANG   $name"
  elif [ $rc -ge 128 ] || [ $rc -eq 3 ]; then crashes=$((crashes+1)); echo "CRASH  $name: $(printf '%s' "$out" | tail -1 | cut -c1-200)"
  elif [ $rc -eq 0 ] || { [ $rc -eq 2 ] && printf '%s' "$out" | grep -aq "pinpoint: error:"; }; then clean=$((clean+1))
  else other=$((other+1)); echo "OTHER  $name (rc=$rc): $(printf '%s' "$out" | tail -1 | cut -c1-200)"; fi
}

# 1. Every configuration key at and beyond its range ends: in-process, in test_config
#    (Config.EveryKeyAtItsEndsIsAcceptedOrRefusedCleanly) and test_train_config.

# 2. Every file reader fed special files.
mkdir -p $B/folder; mkfifo $B/fifo; : > $B/empty; head -c 4096 /dev/urandom > $B/binary
printf 'id,x,y,z,vx\n1,2' > $B/truncated
specials=("$B/folder" "$B/fifo" /dev/zero "$B/empty" "$B/binary" "$B/truncated" "$B/missing")
n=0
for f in "${specials[@]}"; do
  n=$((n+1)); s=$(basename "$f")
  check "config --config $s"            $P config --config "$f"
  check "eval --scenarios $s"           $P eval --scenarios "$f" --out $B/o$n.1
  check "eval --weights $s"             $P eval --guidance policy --weights "$f" --episodes 1 --out $B/o$n.2
  check "eval --optimal $s"             $P eval --episodes 1 --optimal "$f" --out $B/o$n.3
  check "export --checkpoint $s"        $P export --checkpoint "$f" --out $B/o$n.hpp
  check "diagnose --checkpoint $s"      $P diagnose --checkpoint "$f" --out $B/o$n.4
  check "render --trajectory $s"        $P render --trajectory "$f" --out $B/o$n.5
  check "sim --scenarios $s"            $P sim --scenarios "$f" --id 0 --out $B/o$n.csv
  printf '[train]\nmode = "state"\nteacher = "%s"\nimitation_updates = 1\n' "$f" > $B/teach$n.toml
  check "train teacher $s"              $P train --config $B/teach$n.toml --updates 1 --out $B/o$n.6
done

# 3. Numeric options at their ends.
for v in -1 -9223372036854775808 18446744073709551616 nan inf 1e999; do
  check "eval --seed $v"          $P eval --episodes 1 --seed "$v" --out $B/n.1
  check "eval --threads $v"       $P eval --episodes 1 --threads "$v" --out $B/n.2
  check "eval --episodes $v"      $P eval --episodes "$v" --out $B/n.8
  check "optimal --episodes $v"   $P optimal --episodes "$v" --out $B/n.9
  check "render --size $v"        $P render --at 0,0,2000 --size "$v" --out $B/n.3
  check "render --companion $v"   $P render --at 0,0,2000 --companion "$v" --out $B/n.4
  check "optimal --nodes $v"      $P optimal --episodes 1 --nodes "$v" --out $B/n.5
  check "train --threads $v"      $P train --mode state --updates 1 --threads "$v" --out $B/n.6
  check "sweep --episodes $v"     $P sweep --param camera.exposure=0.5 --episodes "$v" --guidance zemzev --out $B/n.7
done
echo "generated bad inputs: $tried tried, $clean handled cleanly, crashes: $crashes, hangs: $hangs, other: $other"
[ $((crashes + hangs + other)) -eq 0 ]
