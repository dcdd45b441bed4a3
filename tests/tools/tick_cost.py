#!/usr/bin/python3
"""Instructions of single controller ticks (tests/bench/tick_cost.cpp) under callgrind, grouped by
the tick's path: an update (an observation used) or predict-only (none, or the input check turned
it down), with the safety gate's share of each (its collision checks depend on the geometry).
Prints every measured tick and each path's spread; fails when a path's spread without the gate is
above --max-spread (1 %), or its median or its gate's most is more than --max-increase (10 %) above
the committed baseline.

  tick_cost.py --tick-cost BIN --work DIR [--long] [--baseline FILE] [--write-baseline FILE]
               [--synth BBIP [--synth-only PART]] [DEMO...]

--synth BBIP writes held-out people's demos (one per class, two switching; `bbip synth
--population heldout`, data no default was chosen on) into DIR and measures them too
(--synth-only PART: those whose path has PART). --long adds the first demo looped to its
ten-thousandth tick.
"""
import argparse
import glob
import os
import re
import shutil
import statistics
import subprocess
import sys

PATHS = {0: "update", 1: "predict-only", 2: "predict-only", 3: "predict-only"}
STATUS = {0: "updated", 1: "no observation", 2: "rejected NaN", 3: "rejected implausible",
          4: "state fault"}
GATE = {0: "passed", 1: "limited", 2: "braking", 3: "held", 4: "ungated", 5: "escaping"}


def inclusive(text, pattern):
    """The inclusive instructions of the functions whose names match `pattern` in one callgrind
    dump: every cost line under a function is its own cost or a call's inclusive cost (the line
    after calls=), so their sum is its inclusive cost. The largest when several match (a clone of
    a function is called from within it)."""
    names, cost, fn = {}, {}, None
    for line in text.splitlines():
        m = re.match(r"^(c?fn)=\((\d+)\)(?: (.*))?$", line)
        if m:
            if m.group(3):
                names[m.group(2)] = m.group(3)
            if m.group(1) == "fn":
                fn = m.group(2)
                cost.setdefault(fn, 0)
            continue
        if fn is None or not line or line[0] not in "0123456789+-*":
            continue
        parts = line.split()
        if len(parts) >= 2:
            cost[fn] += int(parts[1])
    found = [c for i, c in cost.items() if re.search(pattern, names.get(i, ""))]
    return max(found) if found else 0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--tick-cost")
    ap.add_argument("--work", required=True)
    ap.add_argument("--long", action="store_true", help="also the ten-thousandth tick")
    ap.add_argument("--baseline")
    ap.add_argument("--write-baseline")
    ap.add_argument("--synth")
    ap.add_argument("--synth-only", help="of the synthesised demos, those whose path has this")
    ap.add_argument("--reuse", action="store_true",
                    help="read the dumps an earlier run left in --work instead of measuring")
    ap.add_argument("--max-spread", type=float, default=0.01)
    ap.add_argument("--max-increase", type=float, default=0.10)
    ap.add_argument("demos", nargs="*")
    a = ap.parse_args()

    plan = os.path.join(a.work, "plan.txt")
    out = os.path.join(a.work, "callgrind.out")
    if not a.reuse:
        if not a.tick_cost:
            sys.exit("tick_cost.py: --tick-cost is needed to measure")
        shutil.rmtree(a.work, ignore_errors=True)
        os.makedirs(a.work)
        demos = list(a.demos)
        if a.synth:
            data = os.path.join(a.work, "heldout")
            subprocess.run([a.synth, "synth", "--out", data, "--population", "heldout",
                            "--seed", "23", "--participants", "1", "--demos-per-class", "1",
                            "--switching-demos", "1", "--outlier-fraction", "0"],
                           check=True, stdout=subprocess.DEVNULL)
            demos += sorted(p for p in glob.glob(os.path.join(data, "**", "*.csv"), recursive=True)
                            if not p.endswith("synth_truth.csv")
                            and (not a.synth_only or a.synth_only in p))
        if not demos:
            sys.exit("tick_cost.py: no demos")
        opt = ["--long"] if a.long else []
        with open(plan, "w") as f:
            subprocess.run([a.tick_cost, "plan"] + opt + demos, check=True, stdout=f)
        with open(os.path.join(a.work, "dumps.txt"), "w") as f:
            subprocess.run(["valgrind", "--tool=callgrind", "--instr-atstart=no",
                            "--dump-instr=no", f"--callgrind-out-file={out}", a.tick_cost,
                            "measure", plan] + opt + demos,
                           check=True, stdout=f, stderr=subprocess.DEVNULL)
    rows = []
    names = {}
    for line in open(os.path.join(a.work, "dumps.txt")):
        m = re.match(r"^dump (\d+): (.*)$", line)
        if m:
            names[m.group(1)] = m.group(2)
    for path in glob.glob(out + ".*"):
        text = open(path, "rb").read().decode("utf-8", "replace")
        total = re.search(r"^summary: (\d+)$", text, re.M)
        number = path.rsplit(".", 1)[-1]
        if not total or number not in names:
            continue
        m = re.match(r"(\S+) tick (\d+) status (\d+) gate (\d+) gjk (\d+)", names[number])
        if not m:
            sys.exit(f"tick_cost.py: dump {number}: unreadable description {names[number]!r}")
        gate = inclusive(text, r"SafetyGate<.*>::step<")
        rows.append((m.group(1), int(m.group(2)), int(m.group(3)), int(m.group(4)),
                     int(m.group(5)), int(total.group(1)), gate))
    planned = sum(1 for _ in open(plan))
    if len(rows) != planned:
        sys.exit(f"tick_cost.py: {len(rows)} ticks measured, {planned} planned")
    rows.sort()
    print(f"{'scenario':52s} {'tick':>6s} {'input':21s} {'gate':9s} {'GJK':>4s} "
          f"{'instructions':>12s} {'of it gate':>10s}")
    for sc, tick, st, gate, gjk, ir, g in rows:
        print(f"{sc:52s} {tick:6d} {STATUS.get(st, st):21s} {GATE.get(gate, gate):9s} {gjk:4d} "
              f"{ir:12,d} {g:10,d}")
    ok = True
    summary = {}

    def spread_of(values):
        return (max(values) - min(values)) / min(values)

    for path in ("update", "predict-only"):
        sel = [r for r in rows if PATHS.get(r[2]) == path]
        if not sel:
            continue
        irs = [r[5] for r in sel]
        rest = [r[5] - r[6] for r in sel]
        gates = [r[6] for r in sel]
        med = int(statistics.median(irs))
        summary[path] = med
        print(f"{path}: {len(sel)} ticks, {min(irs):,d} .. {max(irs):,d} instructions (median "
              f"{med:,d}), spread {100 * spread_of(irs):.2f} %; without the safety gate "
              f"{min(rest):,d} .. {max(rest):,d}, spread {100 * spread_of(rest):.3f} %; the gate "
              f"{min(gates):,d} .. {max(gates):,d} (GJK runs {min(r[4] for r in sel)} .. "
              f"{max(r[4] for r in sel)})")
        # The criterion is the tick's own work: the input check, the filter and the output. The
        # gate's collision checks depend on where the arms and the person are (the bounding
        # spheres decide how many pairs need GJK), bounded by its pairs (docs/performance.md).
        if spread_of(rest) > a.max_spread:
            print(f"FAIL: the {path} ticks' spread without the gate is above "
                  f"{100 * a.max_spread:.1f} %")
            ok = False
        summary[path + "-gate-max"] = max(gates)
    if "update" in summary and "predict-only" in summary:
        print(f"a predict-only tick is {100 * summary['predict-only'] / summary['update']:.1f} % "
              "of an update tick (it skips the update)")
    if a.baseline:
        base = dict(line.split() for line in open(a.baseline) if line.strip() and line[0] != "#")
        for key, value in summary.items():
            if key not in base:
                continue
            b = int(base[key])
            change = (value - b) / b
            print(f"{key}: {value:,d} vs baseline {b:,d} ({100 * change:+.2f} %)")
            if change > a.max_increase:
                print(f"FAIL: {key} is more than {100 * a.max_increase:.0f} % over the baseline "
                      f"({a.baseline})")
                ok = False
    old_m7 = []
    if a.write_baseline and os.path.exists(a.write_baseline):
        old_m7 = [line for line in open(a.write_baseline) if line.startswith("cortex-m7-")]
    if a.write_baseline:
        with open(a.write_baseline, "w") as f:
            f.write("# Instructions of one controller tick (callgrind, the release preset's x86-64\n"
                    "# build): each path's median and its safety gate's most (tests/tools/\n"
                    "# tick_cost.py --write-baseline; timing.tick_instructions compares).\n")
            for key, value in summary.items():
                f.write(f"{key} {value}\n")
            f.write("# The Cortex-M7 image's most over the golden demo's update ticks (QEMU icount;\n"
                    "# tests/firmware/tick_instructions_image.cpp, timing.cortex_m7_tick_instructions).\n")
            for line in old_m7:
                f.write(line)
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
