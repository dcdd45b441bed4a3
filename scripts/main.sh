#!/usr/bin/env bash
# The main job: set up, build, simulate the default hug dataset, train the default B-BIP model
# from it, verify the blob, and replay a switching hug through the firmware filter (B-BIP, and
# plain BIP for comparison).
set -euo pipefail
cd "$(dirname "$0")/.."
mkdir -p out
scripts/setup.sh
cmake --preset release >/dev/null
cmake --build --preset release
OUT=${BBIP_OUT:-out/hug_default}
build/release/bin/bbip synth --out "$OUT"
build/release/bin/bbip train --data "$OUT" --out out/model.blob
build/release/bin/bbip inspect out/model.blob
# Replay a switching hug (left-high to right-high) through the firmware filter.
build/release/bin/bbip replay --model out/model.blob \
  --demo "$OUT/switching/left_high_to_right_high/s01_d01.csv" --out out/replay_switching.csv
# The same hug through plain BIP (one class: the paper's baseline), for comparison.
build/release/bin/bbip train --data "$OUT" --out out/model_bip.blob --single-class >/dev/null
build/release/bin/bbip replay --model out/model_bip.blob \
  --demo "$OUT/switching/left_high_to_right_high/s01_d01.csv" --out out/replay_switching_bip.csv
