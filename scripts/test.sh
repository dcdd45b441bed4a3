#!/usr/bin/env bash
# Every test: set up, then build and run ctest in the release, aarch64 (cross, tests under
# qemu-aarch64), cortex-m7 (cross, test images under qemu-system-arm; both run the release
# build's bbip-codegen), asan (ASan+UBSan) and fuzz (clang 14 libFuzzer targets, 20 s each)
# presets.
# A skipped test fails the run unless it says why it cannot run here (scripts/check_skips.py).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
start=$SECONDS
for preset in release aarch64 cortex-m7 asan fuzz; do
  echo "=== preset $preset"
  t0=$SECONDS
  cmake --preset "$preset" >/dev/null
  cmake --build --preset "$preset"
  t1=$SECONDS
  junit="$PWD/build/$preset/ctest-junit.xml"
  rm -f "$junit"
  ctest --preset "$preset" --output-junit "$junit"
  scripts/check_skips.py "$junit"
  echo "=== preset $preset: build $((t1 - t0)) s, tests $((SECONDS - t1)) s"
done
echo "=== every preset passed in $((SECONDS - start)) s"
