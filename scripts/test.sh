#!/usr/bin/env bash
# Sets everything up on a fresh Debian 12 machine and runs the whole test suite:
# dependencies, release build, every ctest label (unit, verification, golden, report),
# and, when clang is present, the scene fuzzer for a bounded time before the suite.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake --preset release
cmake --build --preset release -j "$(nproc)"

# libFuzzer on scene loading (fuzz/fuzz_scene.cpp), seeded with the checked-in regression
# corpus (fuzz/corpus) and every scene under scenes/ (copied at configure time). Finding
# nothing is success; a crash, a sanitizer report, a leak or a timeout fails the script
# and leaves the input in build/fuzz/artifacts/. VBI_FUZZ_SECONDS=0 skips it.
fuzz_seconds="${VBI_FUZZ_SECONDS:-60}"
if [ "$fuzz_seconds" -gt 0 ] && command -v clang++ >/dev/null 2>&1; then
  cmake --preset fuzz
  cmake --build --preset fuzz --target fuzz_scene -j "$(nproc)"
  mkdir -p build/fuzz/artifacts build/fuzz/corpus
  build/fuzz/fuzz/fuzz_scene -max_total_time="$fuzz_seconds" -timeout=20 -rss_limit_mb=2048 \
    -max_len=8192 -print_final_stats=1 -artifact_prefix=build/fuzz/artifacts/ \
    build/fuzz/corpus fuzz/corpus
else
  echo "test.sh: clang++ not found or VBI_FUZZ_SECONDS=0: fuzzing skipped"
fi

# The test suite last, so that its summary closes the output.
ctest --preset release -j "$(nproc)" --timeout 1200
