#!/bin/sh
# Fixture reduced_hug: the reduced evaluation of the hug benchmark (3 people x 6 demos per class,
# 4 switching demos per transition, and their unswitched twins), written anew, and its report
# checked for completeness (B-BIP's gated command within every limit and margin included).
#   eval_reduced_hug.sh BBIP WORK CHECK_RESULTS_PY
set -eu
rm -rf "$2"
"$1" synth --out "$2/ds" --participants 3 --demos-per-class 6 --switching-demos 4 \
  --unswitched "$2/twins" > /dev/null
"$1" eval --data "$2/ds" --out "$2/out" --lstm-epochs 2
/usr/bin/python3 "$3" "$2/out" --methods B-BIP,BIP,ProMP,LSTM \
  --sets non_switching,switching,left_high_to_right_high,right_high_to_left_high \
  --figures fig5_lag.png,fig6_switching.png --command-speed --gated
