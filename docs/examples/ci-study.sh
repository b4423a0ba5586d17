#!/usr/bin/env bash
# The same steps as docs/examples/vbi-study.yml, for any CI that gives a Debian 12 shell
# (GitLab CI, Jenkins, a cron job): run a study, and when a reference results folder is
# given, fail on a visual regression or a worse comfort verdict.
# Usage: bash docs/examples/ci-study.sh SCENE OUT [REFERENCE_DIR]
set -euo pipefail
scene="${1:?scene}" out="${2:?output folder}" ref="${3:-}"
cd "$(dirname "$0")/../.."
bash scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release --target vbi -j "$(nproc)"
./build/release/src/cli/vbi run "$scene" --out "$out" --realisations "${REALISATIONS:-2}"
[ -n "$ref" ] || { echo "ci-study: no reference given; results in $out"; exit 0; }
status=0
./build/release/src/cli/vbi compare "$ref" "$out" --out "$out-compare" || status=1
python3 docs/examples/check-comfort.py "$ref/summary.json" "$out/summary.json" || status=1
exit "$status"
