#!/bin/sh
# Fixture small_dataset: a small simulated dataset (2 people x 2 demos per class, 2 switching
# demos per transition, seed 7), written anew.
#   synth_small.sh BBIP OUT
set -eu
rm -rf "$2"
"$1" synth --out "$2" --participants 2 --demos-per-class 2 --switching-demos 2 --seed 7
