#!/bin/sh
# Replaying a directory of symlinked demos writes beside the output, never through the links
# (fs::relative resolved them once and overwrote the demos).
#   replay_symlinked_demos.sh BBIP BLOB DEMO_CSV WORK
set -eu
d=$4/replay_links
rm -rf "$d"
mkdir -p "$d/in"
cp "$3" "$d/demo.csv"
ln -s "$d/demo.csv" "$d/in/linked.csv"
"$1" replay --model "$2" --demo "$d/in" --out "$d/out" > /dev/null
cmp "$3" "$d/demo.csv"
test -f "$d/out/linked.csv"
