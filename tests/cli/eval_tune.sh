#!/bin/sh
# bbip eval --tune chooses B-BIP's and BIP's settings by cross-validation over the training demos
# (never the test demos), writes them as <out>/tuned.yaml, and trains both models with them.
#   eval_tune.sh BBIP EXPECT_RUN MAKE_TOY_DATASET WORK
set -eu
rm -rf "$4"
"$3" "$4/train" 3 8 4 2 11
"$3" "$4/test" 3 3 4 2 12 2
printf 'dataset:\n  observed: [o0, o1, o2, o3]\n  controlled: [c0, c1]\nbasis: {count: 5, width: 0.03}\nfilter: {measurement_noise_scale: 30.0}\ntraining: {outlier_sigma: 0}\n' > "$4/toy.yaml"
"$2" --match 'tuning B-BIP and BIP on the 24 training demos' \
  --match '24 demos after outliers, 5 folds by demo' \
  --match '^  B-BIP: basis.count [0-9]+' --match '^  BIP: basis.count [0-9]+' \
  -- "$1" eval --data "$4/train" --test-dir "$4/test" --config "$4/toy.yaml" --out "$4/out" \
  --methods B-BIP,BIP --no-figures --tune
# The models have the basis counts the tuned config names.
want=$(sed -n 's/^  count: \([0-9]*\)$/\1/p' "$4/out/tuned.yaml")
want_bip=$(sed -n 's/^  basis_count: \([0-9]*\)$/\1/p' "$4/out/tuned.yaml")
"$1" inspect "$4/out/models/bbip.blob" | grep -q "basis $want," || {
  echo "FAIL: B-BIP's model does not have the tuned basis count $want" >&2
  exit 1
}
"$1" inspect "$4/out/models/bip.blob" | grep -q "basis $want_bip," || {
  echo "FAIL: BIP's model does not have the tuned basis count $want_bip" >&2
  exit 1
}
test -s "$4/out/tuned.yaml.md"
echo "eval --tune trained B-BIP with $want and BIP with $want_bip basis functions, as tuned"
