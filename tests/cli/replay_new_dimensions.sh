#!/bin/sh
# A model trained on the user's own demos (new dimensions: the small dataset's member counts)
# replays through the firmware's controller with no compiler and no cmake on PATH: the replay
# takes any dimensions up to its capacities, with no build at run time.
#   replay_new_dimensions.sh BBIP EXPECT_RUN MODEL_BLOB DEMO_DIR OUT
set -eu
rm -rf "$5"
mkdir -p "$5/empty_path"
no_tools="$5/empty_path"
for tool in cmake ninja make c++ g++ gcc cc clang; do
  if (PATH="$no_tools"; command -v "$tool" >/dev/null 2>&1); then
    echo "FAIL: $tool is on the test's PATH" >&2
    exit 1
  fi
done
"$2" --match 'bbip replay: firmware model [0-9a-f]{8} \(3 classes, [0-9]+ members, 9\+14 DoFs' \
  --match '[0-9]+ ticks \([0-9]+ updated, 0 predict-only, 0 rejected, 0 faults\)' \
  -- /usr/bin/env PATH="$no_tools" "$1" replay --model "$3" --demo "$4" --out "$5/out"
n=$(find "$5/out" -name '*.csv' | wc -l)
if [ "$n" -lt 1 ]; then
  echo "FAIL: no replay files in $5/out" >&2
  exit 1
fi
echo "$n replay files, no compiler on PATH"
