#!/bin/sh
# A golden replay: the committed switching demo through the committed default model must give
# the committed predictions to the last bit. VARIANT names the golden file: <DEMO>.replay.csv for
# "default", else <DEMO>.<VARIANT>.replay.csv; OPTIONS go to bbip replay.
#   golden_replay.sh BBIP BLOB DEMO_PREFIX VARIANT OUT [OPTIONS...]
set -eu
bbip=$1 blob=$2 demo=$3 variant=$4 out=$5
shift 5
"$bbip" replay --model "$blob" --demo "$demo.csv" --out "$out" "$@"
if [ "$variant" = default ]; then golden=$demo.replay.csv; else golden=$demo.$variant.replay.csv; fi
cmp "$golden" "$out"
