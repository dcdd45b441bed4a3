#!/bin/sh
# bbip replay has no firmware build for the toy model's dimensions: a clear error, exit 1.
#   replay_unknown_dims.sh BBIP EXPECT_RUN BLOB DEMO_CSV
set -eu
"$2" --rc 1 --match 'no firmware build for this model' -- "$1" replay --model "$3" --demo "$4" --out /dev/null
