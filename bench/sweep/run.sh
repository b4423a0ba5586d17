#!/usr/bin/env bash
# Timed benchmark of the MPI task distribution (issue 13): the verification sweep and an
# arch speed sweep at np = 1 and np = 2, each repeated REPEATS times (default 3), the
# median wall time and the speedup printed. np = 1 runs `mpirun -np 1` (the serial
# path, one thread); np = 2 runs rank 0 (dispatching, and solving in a second thread)
# and one worker, each solving one task at a time. Modes come from the cache (--cache),
# warmed by a first untimed run, so that the times are the integration and outputs.
#   bench/sweep/run.sh [BUILD_DIR] [ARCH_SCENE]
# ARCH_SCENE defaults to bench/sweep/arch-reduced.toml; pass
# scenes/shenyang-arch/speed-sweep.toml for the full 385-crossing sweep.
set -euo pipefail
cd "$(dirname "$0")/../.."
build="${1:-build/release}"
arch="${2:-bench/sweep/arch-reduced.toml}"
repeats="${REPEATS:-3}"
vbi="$build/src/cli/vbi"
cache="${VBI_BENCH_CACHE:-$build/bench-cache}"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT

median() { sort -g | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2}'; }

for scene in scenes/verification/speed-sweep.toml "$arch"; do
  "$vbi" run "$scene" --out "$out/warm" --cache "$cache" --no-render --no-report -q --jobs 1 >/dev/null
  "$vbi" validate "$scene" | sed -n 2p
  declare -A med
  for np in 1 2; do
    times=()
    for ((i = 0; i < repeats; i++)); do
      t0=$(date +%s.%N)
      mpirun --oversubscribe -np "$np" "$vbi" run "$scene" --out "$out/np$np" --cache "$cache" \
        --no-render --no-report -q --jobs 1 >/dev/null
      t1=$(date +%s.%N)
      times+=("$(echo "$t1 - $t0" | bc)")
    done
    med[$np]=$(printf '%s\n' "${times[@]}" | median)
    echo "$scene np=$np: wall ${times[*]} s, median ${med[$np]} s"
  done
  echo "$scene speedup np=2 vs np=1: $(echo "scale=2; ${med[1]} / ${med[2]}" | bc)"
  # The ranks must not change the answers.
  python3 - "$out/np1/summary.json" "$out/np2/summary.json" <<'PY'
import json, sys
def strip(x):
    if isinstance(x, dict): return {k: strip(v) for k, v in x.items() if k != "timing_s"}
    if isinstance(x, list): return [strip(v) for v in x]
    return x
a, b = (strip(json.load(open(p))) for p in sys.argv[1:3])
print("summary.json np=1 == np=2:", a == b)
PY
  unset med
done
