#!/usr/bin/env bash
# Every test: set up, then build and run ctest in the release, aarch64 (cross, tests under
# qemu-aarch64), cortex-m7 (cross, test images under qemu-system-arm; both run the release
# build's bbip-codegen) and asan (ASan+UBSan) presets.
# A skipped test fails the run unless it says why it cannot run here (scripts/check_skips.py).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
for preset in release aarch64 cortex-m7 asan; do
  echo "=== preset $preset"
  cmake --preset "$preset" >/dev/null
  cmake --build --preset "$preset"
  junit="$PWD/build/$preset/ctest-junit.xml"
  rm -f "$junit"
  ctest --preset "$preset" --output-junit "$junit"
  scripts/check_skips.py "$junit"
done
