#!/usr/bin/env bash
# The arch study end to end, run twice on the same mode cache: a cold run (a fresh, empty
# cache folder: every bridge's modes computed) and a warm run (the modes read back).
# Prints the wall time of each phase for both: modal (assembly, modes, influence lines),
# integration (every realisation), output (histories, road files, summary.json), and with
# --render the frames (render) and the report. Phase times come from `vbi run --verbose`
# ("phase wall time" and "render"/"report" lines); for an older vbi without them, from the
# per-case summary.json "timing_s" sums (CPU-seconds over cases, not wall).
#
#   bench/study/run-study-bench.sh [--vbi BINARY] [--realisations N] [--jobs N] [--render]
#                                  [--scene TOML] [--out DIR]
#   defaults: build/release/src/cli/vbi, the scene's own count (10), every core, numbers only,
#             scenes/shenyang-arch/study.toml, a fresh temporary folder
# A vbi without a mode cache (no --cache flag) runs twice the same way: warm = cold again.
# Quote medians of several invocations on a quiet machine; one run shows where time goes.
set -euo pipefail

root=$(cd "$(dirname "$0")/../.." && pwd)
vbi=$root/build/release/src/cli/vbi
scene=$root/scenes/shenyang-arch/study.toml
realisations=""
jobs=""
render=0
out=""
while [[ $# -gt 0 ]]; do
  case $1 in
    --vbi) vbi=$2; shift 2 ;;
    --realisations) realisations=$2; shift 2 ;;
    --jobs) jobs=$2; shift 2 ;;
    --render) render=1; shift ;;
    --scene) scene=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    -h|--help) sed -n '2,16p' "$0"; exit 0 ;;
    *) echo "unknown argument $1 (see --help)" >&2; exit 2 ;;
  esac
done
[[ -x $vbi ]] || { echo "no vbi binary at $vbi (build the 'vbi' target)" >&2; exit 1; }
out=${out:-$(mktemp -d /tmp/vbi-study-bench.XXXXXX)}
mkdir -p "$out"

help=$("$vbi" run --help 2>&1 || true)
args=("$scene" --verbose)
[[ $render == 1 ]] || args+=(--no-render --no-report)
[[ -n $realisations ]] && args+=(--realisations "$realisations")
if [[ -n $jobs ]]; then
  grep -q -- "--jobs" <<<"$help" && args+=(--jobs "$jobs") || echo "note: this vbi has no --jobs" >&2
fi
cache_args=()
if grep -q -- "--cache" <<<"$help"; then
  rm -rf "$out/cache" && mkdir -p "$out/cache"
  cache_args=(--cache "$out/cache")
else
  echo "note: this vbi has no mode cache (--cache): the warm run repeats the cold one" >&2
fi

for run in cold warm; do
  echo "$run: $vbi run ${args[*]} ${cache_args[*]} --out $out/$run" >&2
  python3 - "$out/$run" "$vbi" run "${args[@]}" "${cache_args[@]}" --out "$out/$run" <<'PY'
import resource, subprocess, sys, time
log = sys.argv[1] + ".log"
t0 = time.monotonic()
with open(log, "w") as f:
    rc = subprocess.run(sys.argv[2:], stdout=f, stderr=subprocess.STDOUT).returncode
wall = time.monotonic() - t0
ru = resource.getrusage(resource.RUSAGE_CHILDREN)
with open(sys.argv[1] + ".time", "w") as f:
    f.write(f"{wall} {ru.ru_utime + ru.ru_stime} {ru.ru_maxrss} {rc}\n")
if rc != 0:
    sys.exit(f"vbi exited with {rc}; see {log}")
PY
done

python3 - "$out" <<'PY'
import json, os, re, sys
out = sys.argv[1]
phases = ("modal", "integration", "output", "render", "report")
rows = {}
for run in ("cold", "warm"):
    wall, cpu, rss, rc = open(f"{out}/{run}.time").read().split()
    text = open(f"{out}/{run}.log").read()
    t = {}
    m = re.search(r"phase wall time \((\d+) threads?\): modal ([\d.]+) s, integration ([\d.]+) s, "
                  r"output ([\d.]+) s", text)
    if m:
        t["threads"] = m.group(1)
        t.update(modal=float(m.group(2)), integration=float(m.group(3)), output=float(m.group(4)))
    else:  # an older vbi: per-case sums from summary.json
        t["threads"] = "1 (sums)"
        cases = json.load(open(f"{out}/{run}/summary.json"))["cases"]
        for k in ("modal", "integration", "output"):
            t[k] = sum(c["timing_s"][k] for c in cases)
    for k in ("render", "report"):
        m = re.search(rf"^{k} ([\d.]+) s$", text, re.M)
        if m:
            t[k] = float(m.group(1))
    t["wall"], t["cpu"], t["rss"] = float(wall), float(cpu), int(rss) / 1024
    rows[run] = t
print(f"{'run':6} {'wall s':>8} {'cpu s':>8} {'threads':>8} " + " ".join(f"{p:>11}" for p in phases)
      + f" {'max RSS MB':>11}")
for run, t in rows.items():
    cells = " ".join(f"{t[p]:11.2f}" if p in t else f"{'-':>11}" for p in phases)
    print(f"{run:6} {t['wall']:8.1f} {t['cpu']:8.1f} {t['threads']:>8} {cells} {t['rss']:11.0f}")
print(f"logs and results: {out}/{{cold,warm}}{{.log,/}}")
PY
