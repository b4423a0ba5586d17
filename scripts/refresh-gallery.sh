#!/usr/bin/env bash
# Regenerates gallery/: runs the built-in arch study (numbers, frames, animation,
# report) into a scratch folder and keeps the report, summary.json and every file the
# report links (stills, animations, previews), so that no link of gallery/report.html
# is broken (tests/report: Gallery.ReportLinksOnlyFilesThatAreThereAndIsSmall checks it).
# Fails if the gallery would exceed 10 MB or the report 2 MB.
# Usage: bash scripts/refresh-gallery.sh [--realisations N]
#        bash scripts/refresh-gallery.sh --from DIR   (reuse a finished `vbi run` of the default study)
set -euo pipefail
cd "$(dirname "$0")/.."
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
if [ "${1:-}" = "--from" ]; then
  [ -f "${2:-}/summary.json" ] || { echo "refresh-gallery: ${2:-} holds no summary.json" >&2; exit 2; }
  ln -s "$(cd "$2" && pwd)" "$work/out"
else
  bash scripts/install-deps.sh
  cmake --preset release >/dev/null
  cmake --build --preset release -j "$(nproc)" --target vbi
  ./build/release/src/cli/vbi run --out "$work/out" "$@"
fi
[ -f "$work/out/report.html" ] || { echo "refresh-gallery: no report.html in the results" >&2; exit 1; }
rm -rf gallery.new && mkdir -p gallery.new
cp "$work/out/report.html" gallery.new/report.html
cp "$work/out/summary.json" gallery.new/summary.json
# Every relative href/src/poster of the report (data: URIs and #anchors excluded),
# percent-decoded, copied with its folders. Paths are confined to the results folder.
grep -oE '(href|src|poster)="[^"#][^"]*"' "$work/out/report.html" | sed -E 's/^[a-z]+="//; s/"$//' |
  grep -v '^data:' | sort -u | while IFS= read -r link; do
    rel="$(printf '%b' "${link//%/\\x}")"
    case "$rel" in /* | *..*) echo "refresh-gallery: skipping unsafe link $rel" >&2; continue ;; esac
    [ -f "$work/out/$rel" ] || { echo "refresh-gallery: the report links $rel, which is missing" >&2; exit 1; }
    mkdir -p "gallery.new/$(dirname "$rel")"
    cp "$work/out/$rel" "gallery.new/$rel"
  done
report_size=$(stat -c %s gallery.new/report.html)
if [ "$report_size" -gt 2000000 ]; then
  echo "refresh-gallery: report.html is $report_size bytes (> 2 MB); not replaced" >&2
  exit 1
fi
size=$(du -sb gallery.new | cut -f1)
if [ "$size" -gt 10000000 ]; then
  echo "refresh-gallery: gallery would be $size bytes (> 10 MB); not replaced" >&2
  exit 1
fi
rm -rf gallery && mv gallery.new gallery
echo "refresh-gallery: gallery/ refreshed ($size bytes, report $report_size bytes)"
