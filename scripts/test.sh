#!/usr/bin/env bash
# Every test: set up, then build and run ctest in the release and the asan (ASan+UBSan) presets.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
for preset in release asan; do
  echo "=== preset $preset"
  cmake --preset "$preset" >/dev/null
  cmake --build --preset "$preset"
  ctest --preset "$preset"
done
