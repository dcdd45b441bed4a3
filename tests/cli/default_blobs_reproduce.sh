#!/bin/sh
# The committed default models are what the documented commands make, bit for bit.
#   default_blobs_reproduce.sh BBIP WORK MODELS_DIR
set -eu
d=$2/regen
rm -rf "$d"
mkdir -p "$d"
cd "$d"
"$1" synth --out out/hug_default > /dev/null
"$1" train --data out/hug_default --out a.blob > /dev/null
"$1" train --data out/hug_default --out b.blob --single-class > /dev/null
cmp a.blob "$3/hug_default.blob"
cmp b.blob "$3/hug_default_bip.blob"
