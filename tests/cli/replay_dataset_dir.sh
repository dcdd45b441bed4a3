#!/bin/sh
# Replaying a dataset's directory: a CSV that is not a demo (synth_truth.csv) is named and left
# out before any replay, the demos are replayed, and the gated command goes beside the prediction.
#   replay_dataset_dir.sh BBIP BLOB DEMO_CSV WORK
set -eu
d=$4/replay_dataset
rm -rf "$d"
mkdir -p "$d/in/switching/a_to_b"
cp "$3" "$d/in/switching/a_to_b/s01_d01.csv"
printf 'file,label\nswitching/a_to_b/s01_d01.csv,a_to_b\n' > "$d/in/synth_truth.csv"
"$1" replay --model "$2" --demo "$d/in" --out "$d/out" > "$d/log"
grep -q "skipping $d/in/synth_truth.csv: not a demo" "$d/log"
grep -q "safety gate over\|safety gate: ticks" "$d/log"
test -f "$d/out/switching/a_to_b/s01_d01.csv"
test ! -e "$d/out/synth_truth.csv"
head -1 "$d/out/switching/a_to_b/s01_d01.csv" | grep -q ",cmd_left_s0,.*,gate,gate_pair_a,gate_pair_b$"
