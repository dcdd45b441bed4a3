#!/bin/sh
# bbip eval on other class and DoF counts: 3 classes, 4 observed + 2 controlled, a switching
# folder, no robot, run with no compiler and no cmake on PATH (the replay takes any dimensions;
# the evaluator calls /usr/bin/python3 by its path). The caller's WORK path has a space and a
# quote in it (the evaluator runs shell commands on it).
#   eval_other_dimensions.sh BBIP MAKE_TOY_DATASET WORK CHECK_RESULTS_PY
set -eu
rm -rf "$3"
"$2" "$3/ds" 3 12 4 2 7 6
printf 'dataset:\n  observed: [o0, o1, o2, o3]\n  controlled: [c0, c1]\nbasis: {count: 5, width: 0.03}\nfilter: {measurement_noise_scale: 30.0}\n' > "$3/toy.yaml"
mkdir -p "$3/empty_path"
for tool in cmake ninja make c++ g++ gcc cc clang; do
  if (PATH="$3/empty_path"; command -v "$tool" >/dev/null 2>&1); then
    echo "FAIL: $tool is on the eval's PATH" >&2
    exit 1
  fi
done
/usr/bin/env PATH="$3/empty_path" "$1" eval --data "$3/ds" --config "$3/toy.yaml" --out "$3/out" \
  --lstm-epochs 2
if [ -e "$3/out/firmware_build" ]; then
  echo "FAIL: the evaluator built a firmware" >&2
  exit 1
fi
/usr/bin/python3 "$4" "$3/out" --methods B-BIP,BIP,ProMP,LSTM --sets non_switching,switching,k0_to_k1 \
  --bbip-beats-bip switching
