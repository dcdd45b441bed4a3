#!/bin/sh
# --filter-seed reaches the firmware filter: seed 1 gives the reduced run's B-BIP rows byte for
# byte (it is the default), seed 2 other ones. Both runs write to one --out, so the firmware
# replay for the reduced model's dimensions is built once.
#   eval_filter_seed.sh BBIP REDUCED_HUG_DIR
set -eu
d=$2
rm -rf "$d/fs"
for s in 2 1; do
  "$1" eval --data "$d/ds" --out "$d/fs" --methods B-BIP --filter-seed $s --no-figures > /dev/null
  grep '^B-BIP,' "$d/fs/per_demo.csv" | sort > "$d/fs_b$s.csv"
done
grep '^B-BIP,' "$d/out/per_demo.csv" | sort | cmp - "$d/fs_b1.csv"
test -s "$d/fs_b1.csv"
if cmp -s "$d/fs_b1.csv" "$d/fs_b2.csv"; then
  echo "filter seeds 1 and 2 gave the same B-BIP rows"
  exit 1
fi
