#!/usr/bin/env bash
# Start-up and the small case as whole processes (issue 11, target 4): the median wall
# time and the median CPU time (user + system, from wait4) of
#   version:  vbi --version
#   small:    vbi run p1ms.toml --out DIR --quiet --no-render --no-report --no-cache
# where p1ms.toml is scenes/verification/paper-two-axle.toml with dt_s = 0.001 (1,710
# steps). "Whole process" is exec to exit: loading the executable and its libraries,
# reading the scene and the vehicle preset, assembling the 40-element 3D beam, its modal
# analysis (24 modes; --no-cache, so the modes are computed, not read back), the
# integration, and every output a numbers-only run writes by default (summary.json,
# histories/, envelopes/, deck-modes/, through the staged output folder). With --warm
# a third row runs the same case reading its modes from a mode cache filled beforehand.
#
#   bench/startup/run-startup-bench.sh [--vbi BINARY]... [--runs N] [--batches K] [--warm]
#   defaults: build/release/src/cli/vbi, 50 runs of each, 1 batch
# Several --vbi binaries are measured alternately, run by run, so a loaded machine
# slows all of them alike; compare medians from one invocation. With --batches K the
# whole alternation is repeated K times: each batch's medians, then the median of the K.
set -euo pipefail

root=$(cd "$(dirname "$0")/../.." && pwd)
vbis=()
runs=50
batches=1
warm=0
while [[ $# -gt 0 ]]; do
  case $1 in
    --vbi) vbis+=("$2"); shift 2 ;;
    --runs) runs=$2; shift 2 ;;
    --batches) batches=$2; shift 2 ;;
    --warm) warm=1; shift ;;
    -h|--help) sed -n '2,19p' "$0"; exit 0 ;;
    *) echo "unknown argument $1 (see --help)" >&2; exit 2 ;;
  esac
done
[[ ${#vbis[@]} -gt 0 ]] || vbis=("$root/build/release/src/cli/vbi")
for v in "${vbis[@]}"; do
  [[ -x $v ]] || { echo "no vbi binary at $v (build the 'vbi' target)" >&2; exit 1; }
done

work=$(mktemp -d /tmp/vbi-startup-bench.XXXXXX)
trap 'rm -rf "$work"' EXIT
scene=$root/scenes/verification/paper-two-axle.toml
grep -q '^tail_s = ' "$scene" || { echo "$scene has no tail_s line to add dt_s after" >&2; exit 1; }
case_toml=$work/p1ms.toml  # the vehicle preset is found under vbi's data folder, not here
sed 's/^tail_s = .*/&\ndt_s = 0.001/' "$scene" >"$case_toml"

python3 - "$work" "$case_toml" "$runs" "$warm" "$batches" "${vbis[@]}" <<'PY'
import os, shutil, statistics, subprocess, sys, time

work, case_toml, runs, warm = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4] == "1"
batches = int(sys.argv[5])
vbis = sys.argv[6:]
devnull = os.open(os.devnull, os.O_WRONLY)

def once(argv, out=None):
    """One process: wall seconds (fork to reap) and CPU seconds (its rusage)."""
    if out is not None:
        shutil.rmtree(out, ignore_errors=True)
    t0 = time.perf_counter()
    pid = os.posix_spawn(argv[0], argv, os.environ,
                         file_actions=[(os.POSIX_SPAWN_DUP2, devnull, 1)])
    _, status, ru = os.wait4(pid, 0)
    wall = time.perf_counter() - t0
    if os.waitstatus_to_exitcode(status) != 0:
        sys.exit(f"{' '.join(argv)} failed (status {status})")
    return wall, ru.ru_utime + ru.ru_stime

def case_argv(vbi, i, extra):
    out = os.path.join(work, f"out{i}")
    return [vbi, "run", case_toml, "--out", out, "--quiet", "--no-render", "--no-report"] + extra, out

def has_cache(vbi):  # a vbi from before the mode cache computes its modes anyway
    out = subprocess.run([vbi, "run", "--help"], capture_output=True, text=True)
    return "--no-cache" in out.stdout + out.stderr

cached = {v: has_cache(v) for v in vbis}
rows = [("version", lambda v, i: ([v, "--version"], None))]
rows.append(("small", lambda v, i: case_argv(v, i, ["--no-cache"] if cached[v] else [])))
if warm and not all(cached.values()):
    print("note: --warm needs a vbi with a mode cache (--cache); skipped", file=sys.stderr)
    warm = False
if warm:
    for i, v in enumerate(vbis):  # fill each binary's cache once
        argv, out = case_argv(v, i, ["--cache", os.path.join(work, f"cache{i}")])
        once(argv, out)
    rows.append(("small-warm", lambda v, i: case_argv(
        v, i, ["--cache", os.path.join(work, f"cache{i}")])))

print(f"{runs} runs each, binaries alternating; medians in ms (wall = spawn to reap, "
      f"cpu = user + system)" + (f"; {batches} batches, then the median of theirs" if batches > 1 else ""))
print(f"{'what':<12} {'wall':>8} {'cpu':>8}  binary")
for name, make in rows:
    medians = {v: ([], []) for v in vbis}
    for b in range(batches):
        samples = {v: ([], []) for v in vbis}
        for r in range(runs):
            for i, v in enumerate(vbis):
                argv, out = make(v, i)
                wall, cpu = once(argv, out)
                samples[v][0].append(wall)
                samples[v][1].append(cpu)
        for v in vbis:
            w, c = samples[v]
            medians[v][0].append(statistics.median(w))
            medians[v][1].append(statistics.median(c))
            label = name if batches == 1 else f"{name}#{b + 1}"
            print(f"{label:<12} {1e3 * medians[v][0][-1]:8.2f} {1e3 * medians[v][1][-1]:8.2f}  {v}")
    if batches > 1:
        for v in vbis:
            w, c = medians[v]
            print(f"{name + ' med':<12} {1e3 * statistics.median(w):8.2f} "
                  f"{1e3 * statistics.median(c):8.2f}  {v}")
PY
