#!/usr/bin/env bash
# The main job itself, after setup and build (scripts/main.sh): simulate the default hug dataset,
# train the default B-BIP model from it, verify its blob, and replay a switching hug through the
# firmware filter (B-BIP, and plain BIP for comparison).
#   scripts/main_job.sh [BBIP [OUT]]   (default: build/release/bin/bbip, out)
# The README's printout is this script's output (test honesty.readme_main_job).
set -euo pipefail
BBIP=${1:-build/release/bin/bbip}
OUT=${2:-out}
DATA=${BBIP_OUT:-$OUT/hug_default}
DEMO="$DATA/switching/left_high_to_right_high/s01_d01.csv"
mkdir -p "$OUT"
"$BBIP" synth --out "$DATA" --overwrite
"$BBIP" train --data "$DATA" --out "$OUT/model.blob"
"$BBIP" inspect "$OUT/model.blob"
# Replay a switching hug (left-high to right-high) through the firmware filter.
"$BBIP" replay --model "$OUT/model.blob" --demo "$DEMO" --out "$OUT/replay_switching.csv"
# The same hug through plain BIP (one class: the paper's baseline), for comparison.
"$BBIP" train --data "$DATA" --out "$OUT/model_bip.blob" --single-class >/dev/null
"$BBIP" replay --model "$OUT/model_bip.blob" --demo "$DEMO" --out "$OUT/replay_switching_bip.csv"
# The same hug through the board application: bbip-firmware with the trained model drives 14
# simulated CiA 402 drives over SocketCAN (a vcan bus inside user-mode Linux here; natively with
# BBIP_NATIVE_CAN=1 on a CAN-enabled Linux), candump captures the bus, and the targets the drives
# received are checked against the replay's gated commands (docs/board.md).
echo "bbip board: the switching hug through bbip-firmware on a vcan bus, 14 simulated CiA 402 drives"
SRC=$(cd "$(dirname "$0")/.." && pwd)
"$SRC/tests/can/run_scenario.sh" --summary --model "$OUT/model.blob" --demo "$DEMO" hug \
  "$(dirname "$BBIP")" "$SRC" "$OUT/board" 2>&1 | grep -v "is not supported$"
