#!/usr/bin/env bash
# Runs every ctest label alone and every test alone, each in a build folder as fresh as after the
# build: before each run, every file that the build did not make is deleted (outputs of earlier
# tests included). Prints one line per run and a summary; exit 1 when any run failed.
#   tests/tools/run_alone.sh BUILD_DIR [labels|tests|all]   (BUILD_DIR: built, no tests run yet)
# Slow (each test that needs the reduced evaluation runs it again): not part of CI; run it after
# changing what tests write or read.
set -uo pipefail
build=$(cd "$1" && pwd)
what=${2:-all}
manifest=$(mktemp)
log=$(mktemp -d)
# NUL-separated: test outputs have spaces and quotes in their names.
(cd "$build" && find . -type f -print0 | sort -z) > "$manifest"
fresh() {
  (cd "$build" && find . -type f -print0 | sort -z | comm -z -13 "$manifest" - | xargs -0 -r rm -f)
  (cd "$build" && find . -mindepth 1 -type d -empty -delete)
}
failed=0
runs=0
one() {  # one <kind> <name> <ctest args...>
  local kind=$1 name=$2
  shift 2
  fresh
  runs=$((runs + 1))
  if ctest --test-dir "$build" --output-on-failure "$@" > "$log/run.txt" 2>&1; then
    echo "ok      $kind $name"
  else
    echo "FAILED  $kind $name"
    tail -30 "$log/run.txt" | sed 's/^/    /'
    failed=$((failed + 1))
  fi
}
if [ "$what" = labels ] || [ "$what" = all ]; then
  for label in $(ctest --test-dir "$build" --print-labels | sed -n 's/^  //p'); do
    one label "$label" -L "^${label}\$" -j2
  done
fi
if [ "$what" = tests ] || [ "$what" = all ]; then
  ctest --test-dir "$build" --show-only=json-v1 |
    /usr/bin/python3 -c 'import json, sys; print("\n".join(t["name"] for t in json.load(sys.stdin)["tests"]))' \
      > "$log/names.txt"
  while IFS= read -r name; do
    re=$(printf '%s' "$name" | sed 's/[][\.*^$+?(){}|]/\\&/g')
    one test "$name" -R "^${re}\$"
  done < "$log/names.txt"
fi
fresh
rm -rf "$manifest" "$log"
echo "run_alone: $runs runs, $failed failed"
[ "$failed" -eq 0 ]
