#!/usr/bin/env bash
# The main job: set up, build, simulate the default hug dataset and summarise it.
# (When the filter lands this becomes: train the default model, replay a switching hug through
# the firmware, print the result.)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
cmake --preset release >/dev/null
cmake --build --preset release
OUT=${BBIP_OUT:-out/hug_default}
build/release/bin/bbip synth --out "$OUT"
build/release/bin/bbip data --data "$OUT"
