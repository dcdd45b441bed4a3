#!/bin/sh
# One libFuzzer target for SECONDS from the committed corpus (tests/fuzz/CMakeLists.txt):
#   tests/fuzz/run_fuzzer.sh FUZZER CORPUS WORK SECONDS [--blob BLOB | FILE...]
# New inputs go to WORK/new, a crashing input to WORK/crash-* (copy it into CORPUS with a name
# that says what it found, and it is a regression test). FILEs seed the run too (the project's
# own config and robot, not copied into the corpus); --blob BLOB seeds it with a model blob
# verified as it is and resealed (the blob_verify target's first byte: 0 and 1).
set -eu
FUZZER=$1 CORPUS=$2 WORK=$3 SECONDS_TO_RUN=$4
shift 4
rm -rf "$WORK"
mkdir -p "$WORK/new" "$WORK/seeds"
if [ "${1:-}" = --blob ]; then
  printf '\000' | cat - "$2" > "$WORK/seeds/blob_as_is"
  printf '\001' | cat - "$2" > "$WORK/seeds/blob_resealed"
  set -- -max_len=$(($(wc -c < "$2") + 1))
else
  for f in "$@"; do cp "$f" "$WORK/seeds/"; done
  set --
fi
exec "$FUZZER" -max_total_time="$SECONDS_TO_RUN" -seed=1 -timeout=10 -rss_limit_mb=2048 \
  -print_final_stats=1 -artifact_prefix="$WORK/" "$@" "$WORK/new" "$WORK/seeds" "$CORPUS"
