#!/bin/sh
# A golden replay: the committed switching demo through the committed default model must give
# the committed predictions to the last bit. VARIANT names the golden file: <DEMO>.replay.csv for
# "default", else <DEMO>.<VARIANT>.replay.csv; OPTIONS go to the replay. BBIP is bbip (its replay
# subcommand runs) or bbip-replay; BBIP_RUNNER, when set, runs it (a cross build's emulator).
#   golden_replay.sh BBIP BLOB DEMO_PREFIX VARIANT OUT [OPTIONS...]
set -eu
bbip=$1 blob=$2 demo=$3 variant=$4 out=$5
shift 5
case $(basename "$bbip") in
  bbip-replay) sub= ;;
  *) sub=replay ;;
esac
# shellcheck disable=SC2086 # the runner is a command and its options; no subcommand for bbip-replay
${BBIP_RUNNER:-} "$bbip" $sub --model "$blob" --demo "$demo.csv" --out "$out" "$@"
if [ "$variant" = default ]; then golden=$demo.replay.csv; else golden=$demo.$variant.replay.csv; fi
cmp "$golden" "$out"
