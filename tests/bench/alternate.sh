#!/bin/sh
# Tick benchmarks of two or more builds in alternation, to compare them on a shared machine whose
# speed drifts (docs/performance.md, "Speed"): ROUNDS rounds, each running every binary's
# paper-scale tick for one second in turn. Prints each binary's median tick per round and the
# median of its rounds.
#   tests/bench/alternate.sh ROUNDS BINARY BINARY...
set -eu
[ $# -ge 3 ] || { echo "usage: $0 ROUNDS BINARY BINARY..." >&2; exit 2; }
ROUNDS=$1
shift
i=0
while [ "$i" -lt "$ROUNDS" ]; do
  for bin in "$@"; do
    printf '%s ' "$bin"
    "$bin" --benchmark_filter='^BM_TickPaperScale$' --benchmark_min_time=1 \
      --benchmark_format=json 2>/dev/null |
      /usr/bin/python3 -c 'import json, sys; print(json.load(sys.stdin)["benchmarks"][0]["p50_us"])'
  done
  i=$((i + 1))
done | /usr/bin/python3 -c '
import statistics, sys
runs = {}
for line in sys.stdin:
    name, us = line.rsplit(" ", 1)
    runs.setdefault(name, []).append(float(us))
for name, us in runs.items():
    rounds = " ".join(f"{u:.1f}" for u in us)
    print(f"{statistics.median(us):8.1f} us  {name}  (rounds: {rounds})")'
