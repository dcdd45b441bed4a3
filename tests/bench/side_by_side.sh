#!/bin/sh
# The tick's builds side by side in one run (docs/performance.md, "Speed"): the bit-exact default
# (tick_benchmark, SSE2 on x86-64), the same at AVX2's width (tick_benchmark_avx2, x86-64-v3) and
# at the host's widest (tick_benchmark_wide, -march=native), real fast math (tick_benchmark_fast)
# and the numpy anchor (bbip_numpy.py), each at the paper's scale and, for the four builds, the
# default model's. Prints each build's median and p99 tick, its median instructions and CPU
# cycles per tick (the CPU's counters, where the kernel gives them; cycles do not count the time
# a shared machine runs something else), its output hash (equal for builds that give the same
# bits), its filter's size and its speed as a ratio to the bit-exact build.
#   tests/bench/side_by_side.sh [BIN_DIR] [SECONDS]
set -eu
BIN=${1:-build/release/bin} SECONDS_EACH=${2:-5}
HERE=$(cd "$(dirname "$0")" && pwd)
OUT=$(mktemp -d /tmp/bbip-side.XXXXXX)
trap 'rm -rf "$OUT"' EXIT
for b in tick_benchmark tick_benchmark_avx2 tick_benchmark_wide tick_benchmark_fast; do
  "$BIN/$b" --benchmark_filter='^BM_Tick(PaperScale|DefaultModel)$' \
    --benchmark_min_time="$SECONDS_EACH" --benchmark_format=json > "$OUT/$b.json"
done
/usr/bin/python3 "$HERE/bbip_numpy.py" --json --ticks 2000 > "$OUT/numpy.json"
/usr/bin/python3 - "$OUT" <<'EOF'
import json, os, sys
out = sys.argv[1]
rows = {}
for b in ("tick_benchmark", "tick_benchmark_avx2", "tick_benchmark_wide", "tick_benchmark_fast"):
    for r in json.load(open(os.path.join(out, b + ".json")))["benchmarks"]:
        rows[(b, r["name"].replace("BM_Tick", ""))] = r
numpy = json.load(open(os.path.join(out, "numpy.json")))
for scale in ("PaperScale", "DefaultModel"):
    base = rows[("tick_benchmark", scale)]["p50_us"]
    print(f"{scale}: median / p99 per tick (us), instructions and cycles per tick, output hash, "
          "filter bytes, speed vs bit-exact")
    for b, what in (("tick_benchmark", "bit-exact (default flags)"),
                    ("tick_benchmark_avx2", "AVX2 width, bit-exact (-march=x86-64-v3)"),
                    ("tick_benchmark_wide", "widest SIMD, bit-exact (-march=native)"),
                    ("tick_benchmark_fast", "fast math (-march=native -ffast-math)")):
        r = rows[(b, scale)]
        instr = f"{int(r['instr_p50']):,d}" if "instr_p50" in r else "-"
        cycles = f"{int(r['cycles_p50']):,d}" if "cycles_p50" in r else "-"
        print(f"  {what:42s} {r['p50_us']:8.1f} / {r['p99_us']:8.1f}  {instr:>10s}  {cycles:>10s}  "
              f"{int(r['out_hash32']):08x}  {int(r['sizeof_filter_bytes']):,d}  "
              f"{base / r['p50_us']:.2f} x")
    if scale == "PaperScale":
        print(f"  {'numpy anchor (float32, one thread)':42s} {numpy['p50_us']:8.1f} / "
              f"{numpy['p99_us']:8.1f}  {'-':>10s}  {'-':>10s}  {'-':8s}  {'-':>7s}  {base / numpy['p50_us']:.2f} x")
EOF
