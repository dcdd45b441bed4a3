#!/bin/sh
# bbip eval --test-dir trains on every demo it is given (no validation split held back), and the
# report gives the MSE in the config's unit: 3 classes x 12 toy demos train 36 members in all
# (the outlier rule off, so that only the split could hold demos back), and results.md says m².
#   eval_test_dir.sh BBIP EXPECT_RUN MAKE_TOY_DATASET WORK
set -eu
rm -rf "$4"
"$3" "$4/train" 3 12 4 2 7
"$3" "$4/test" 3 4 4 2 8 2
printf 'dataset:\n  observed: [o0, o1, o2, o3]\n  controlled: [c0, c1]\n  units: {observed: m, controlled: m}\nbasis: {count: 5, width: 0.03}\nfilter: {measurement_noise_scale: 30.0}\ntraining: {outlier_sigma: 0}\n' > "$4/toy.yaml"
"$2" --match 'every demo of .* trains \(no validation split\)' \
  --match 'trained B-BIP \(3 classes, 36 members\) and BIP \(36 members\)' \
  --match '36 training demos, 14 test demos' \
  -- "$1" eval --data "$4/train" --test-dir "$4/test" --config "$4/toy.yaml" --out "$4/out" \
  --methods B-BIP,BIP --no-figures
grep -q 'MSE of the controlled DoFs (m²' "$4/out/results.md" || {
  echo "FAIL: results.md does not give the MSE in m²" >&2
  exit 1
}
if grep -q 'validation: \[[^]]' "$4/out/models/bbip.split.yaml"; then
  echo "FAIL: the split manifest holds validation demos back" >&2
  sed -n 1,20p "$4/out/models/bbip.split.yaml" >&2
  exit 1
fi
echo "test-dir eval trained on all 36 demos; MSE in m²"
