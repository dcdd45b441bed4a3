#!/bin/sh
# Time, not frames: the same hugs recorded at 30, 40, 60 and 120 Hz (bbip synth --rate) give the
# same B-BIP and BIP errors, within two combined standard errors (the model ticks at 120 Hz
# whatever the frame rate: its phase velocities are per tick, from each demo's timestamps).
#   rates.sh BBIP CHECK_RATES_PY WORK [RATES]
# RATES: the rates to record at, the reference last ("30 40 60 120" unless given).
set -eu
rm -rf "$3"
mkdir -p "$3"
args=""
for r in ${4:-30 40 60 120}; do
  "$1" synth --out "$3/ds$r" --seed 1 --participants 3 --demos-per-class 6 --switching-demos 4 \
    --rate "$r" > "$3/synth$r.log"
  "$1" eval --data "$3/ds$r" --out "$3/eval$r" --methods B-BIP,BIP --no-figures > "$3/eval$r.log"
  args="$args $r=$3/eval$r"
done
# shellcheck disable=SC2086
/usr/bin/python3 "$2" $args
