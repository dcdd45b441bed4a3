#!/bin/sh
# bbip synth refuses an output folder with something in it; --overwrite replaces an earlier
# dataset (a stale demo left there is gone) but refuses a folder with other files in it.
#   synth_output_folder.sh BBIP EXPECT_RUN WORK
set -eu
bbip=$1 expect=$2 d=$3/synth_out
small="--participants 1 --demos-per-class 1 --switching-demos 0"
rm -rf "$d"
mkdir -p "$d/middle"
echo stale > "$d/middle/p09_d09.csv"
# shellcheck disable=SC2086
"$expect" --rc 1 --match 'is not empty .*--overwrite' -- "$bbip" synth --out "$d" $small
test -f "$d/middle/p09_d09.csv"
# shellcheck disable=SC2086
"$bbip" synth --out "$d" $small --overwrite > /dev/null
test ! -e "$d/middle/p09_d09.csv"
test -f "$d/middle/p01_d01.csv"
echo notes > "$d/notes.txt"
# shellcheck disable=SC2086
"$expect" --rc 1 --match 'notes.txt is not something bbip synth writes' -- \
  "$bbip" synth --out "$d" $small --overwrite
test -f "$d/notes.txt"
test -f "$d/middle/p01_d01.csv"
