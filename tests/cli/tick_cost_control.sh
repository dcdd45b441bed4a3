#!/bin/sh
# The positive control of timing.tick_instructions: the same measured ticks (its dumps, reused)
# against a baseline 20 % below the committed one must fail the > 10 % check, by name.
#   tick_cost_control.sh EXPECT_RUN TICK_COST_PY WORK BASELINE
set -eu
expect=$1 tool=$2 work=$3 base=$4
low=$work/lowered_baseline.txt
awk '/^[a-z]/ { print $1, int($2 * 0.8); next } { print }' "$base" > "$low"
exec "$expect" --rc 1 --match "^FAIL: update is more than 10 % over the baseline" \
  -- /usr/bin/python3 "$tool" --reuse --work "$work" --baseline "$low"
