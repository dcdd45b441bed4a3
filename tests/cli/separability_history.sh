#!/bin/sh
# plot_dataset.py --separability --history on the small dataset: both tables (accuracy, probability
# of the true class) have all ten tenths and six columns, and in the last tenth one frame's LDA
# tells the class on held-out people (accuracy >= 0.9).
#   separability_history.sh PYTHON PLOT_DATASET_PY DATA OUT_PNG
set -u
out=$("$1" "$2" --data "$3" --out "$4" --separability --history) || exit 1
echo "$out"
echo "$out" | awk '/every 6th frame/ {t++; next}
  t == 1 && NF == 7 {n++; last = $2}
  t == 2 && NF == 7 {m++}
  END {exit !(n == 10 && m == 10 && last >= 0.9)}'
