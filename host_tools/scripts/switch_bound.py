#!/usr/bin/python3
"""How much of the switching MSE the information in the frames forces on any causal predictor.

`bbip synth --out DATA --unswitched TWINS` writes, beside every switching demo, its twin: the
same person, draws and motion-capture noise, with the robot never switching. Until the person's
markers differ from the twin's, nothing observed tells the two apart. This script takes a
predictor that is right on the unswitched hug (it predicts the twin's robot path) until the
switch shows in the markers by more than DELTA, and is then told the demonstrated response
exactly. Its MSE (per demo, over all frames and controlled DoFs, as in `bbip eval`) is what the
switch costs before it can be seen: a floor for any method that does not foresee the switch.

  switch_bound.py --data DATA --unswitched TWINS [--eval EVAL_DIR] [--deltas 0.005,0.01,0.02]
                  [--json OUT.json] [--check]

With --eval, the methods' switching MSE from EVAL_DIR/per_demo.csv is printed beside it, and
with --aligned also a table over time since the robot's switch starts (0.1 s bins, mean over
demos): the largest marker deviation from the twin, the MSE of predicting the twin's robot path,
every method's MSE (from EVAL_DIR/traces) and B-BIP's probability of the class switched to.
--check exits 1 unless the floor grows with DELTA and (with --eval) every method is above the
floor at the smallest DELTA (a method below it would have seen the switch before the frames
showed it).
"""
import argparse
import csv
import json
import math
import os
import sys


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if len(rows) < 2:
        raise ValueError(f"{path}: no frames")
    header = rows[0]
    data = []
    for n, r in enumerate(rows[1:], start=2):
        if len(r) != len(header):
            raise ValueError(f"{path}:{n}: {len(r)} fields, header has {len(header)}")
        try:
            data.append([float(v) for v in r])
        except ValueError as e:
            raise ValueError(f"{path}:{n}: {e}") from None
    return header, data


def mean_se(v):
    n = len(v)
    m = sum(v) / n
    if n < 2:
        return m, 0.0
    var = sum((x - m) ** 2 for x in v) / (n - 1)
    return m, math.sqrt(var / n)


def bound_one(demo, twin, n_obs, deltas):
    """Per demo: frame of the robot's first deviation, and per delta the detection frame and
    the oracle's MSE."""
    header, y = demo
    theader, y0 = twin
    if header != theader or len(y) != len(y0):
        raise ValueError("demo and twin differ in columns or frames")
    obs = range(1, 1 + n_obs)
    ctl = range(1 + n_obs, len(header))
    dc = len(ctl)
    frames = len(y)
    sq = [sum((y[i][j] - y0[i][j]) ** 2 for j in ctl) / dc for i in range(frames)]
    dev = [max(abs(y[i][k] - y0[i][k]) for k in obs) for i in range(frames)]
    start = next((i for i in range(frames) if sq[i] > 0.0), frames)
    out = {"switch_s": y[start][0] if start < frames else None, "by_delta": {}}
    for d in deltas:
        det = next((i for i in range(frames) if dev[i] > d), frames)
        out["by_delta"][d] = {
            "mse": sum(sq[:det]) / frames,
            "delay_s": (y[det][0] - y[start][0]) if det < frames and start < frames else None,
        }
    return out


def aligned_table(results, data_sw, twins, eval_dir, n_obs, lo=-0.5, hi=1.5, step=0.1):
    """Per 0.1 s bin of time since the robot's switch starts: mean over demos of each row."""
    nb = int(round((hi - lo) / step))
    rows = {}
    for r in results:
        folder, name = r["demo"].split("/")
        to_class = folder.split("_to_")[1]
        trace_path = os.path.join(eval_dir, "traces", f"{folder}_{name}")
        th, tr = read_csv(trace_path)
        dh, y = read_csv(os.path.join(data_sw, folder, name))
        _, y0 = read_csv(os.path.join(twins, folder, name))
        if len(tr) != len(y):
            raise ValueError(f"{trace_path}: {len(tr)} ticks, the demo {len(y)} frames")
        joints = dh[1 + n_obs:]
        col = {h: i for i, h in enumerate(th)}
        methods = sorted({h.split(":")[0] for h in th if h.endswith(":" + joints[0])} - {"truth"})
        series = {
            "marker deviation from the twin (m)":
                [max(abs(y[i][k] - y0[i][k]) for k in range(1, 1 + n_obs)) for i in range(len(y))],
            "predicting the twin's robot path":
                [sum((y[i][1 + n_obs + j] - y0[i][1 + n_obs + j]) ** 2
                     for j in range(len(joints))) / len(joints) for i in range(len(y))],
        }
        for m in methods:
            series[m] = [sum((tr[i][col[f"{m}:{j}"]] - y[i][1 + n_obs + k]) ** 2
                             for k, j in enumerate(joints)) / len(joints) for i in range(len(y))]
        if f"p:{to_class}" in col:
            series["B-BIP p(class switched to)"] = [tr[i][col[f"p:{to_class}"]]
                                                    for i in range(len(y))]
        t0 = r["switch_s"]
        if t0 is None:
            continue
        for key, v in series.items():
            acc = rows.setdefault(key, [[] for _ in range(nb)])
            for b in range(nb):
                sel = [v[i] for i in range(len(y))
                       if lo + b * step <= y[i][0] - t0 < lo + (b + 1) * step]
                if sel:
                    acc[b].append(sum(sel) / len(sel))
    bins = [round(lo + b * step, 2) for b in range(nb)]
    return bins, {k: [sum(x) / len(x) if x else float("nan") for x in v] for k, v in rows.items()}


def method_switching(per_demo_path):
    by = {}
    with open(per_demo_path, newline="") as f:
        for r in csv.DictReader(f):
            if r["test_set"].startswith("switching") or "_to_" in r["test_set"]:
                by.setdefault(r["method"], {})[r["demo"]] = float(r["mse"])
    return by


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--data", required=True, help="dataset root (its switching/ folders)")
    ap.add_argument("--unswitched", required=True, help="the twins (bbip synth --unswitched)")
    ap.add_argument("--eval", help="a bbip eval output directory, for the methods' MSE")
    ap.add_argument("--deltas", default="0.005,0.01,0.02",
                    help="marker deviations (m) at which the switch counts as seen")
    ap.add_argument("--observed", type=int, default=9, help="observed columns after t")
    ap.add_argument("--json", help="write the numbers here")
    ap.add_argument("--check", action="store_true", help="fail on an inconsistent floor")
    ap.add_argument("--aligned", action="store_true",
                    help="with --eval: the table over time since the robot's switch starts")
    a = ap.parse_args()
    try:
        deltas = [float(v) for v in a.deltas.split(",")]
    except ValueError:
        sys.exit(f"switch_bound: --deltas must be numbers, got {a.deltas!r}")
    if not deltas or any(not d > 0 for d in deltas):
        sys.exit("switch_bound: --deltas must be positive")
    sw = os.path.join(a.data, "switching")
    if not os.path.isdir(sw):
        sys.exit(f"switch_bound: {sw} is not a directory")
    results = []
    for folder in sorted(os.listdir(sw)):
        for name in sorted(os.listdir(os.path.join(sw, folder))):
            if not name.endswith(".csv"):
                continue
            twin_path = os.path.join(a.unswitched, folder, name)
            if not os.path.isfile(twin_path):
                sys.exit(f"switch_bound: no twin {twin_path} (bbip synth --unswitched)")
            try:
                r = bound_one(read_csv(os.path.join(sw, folder, name)), read_csv(twin_path),
                              a.observed, deltas)
            except ValueError as e:
                sys.exit(f"switch_bound: {folder}/{name}: {e}")
            r["demo"] = f"{folder}/{name}"
            results.append(r)
    if not results:
        sys.exit(f"switch_bound: no switching demos under {sw}")
    summary = {"n": len(results), "by_delta": {}}
    print(f"switching demos: {len(results)}")
    print("switch seen at a marker deviation of | floor MSE (mean ± se) | delay after the robot's "
          "switch starts (median, s)")
    for d in deltas:
        m, se = mean_se([r["by_delta"][d]["mse"] for r in results])
        delays = sorted(r["by_delta"][d]["delay_s"] for r in results
                        if r["by_delta"][d]["delay_s"] is not None)
        med = delays[len(delays) // 2] if delays else float("nan")
        summary["by_delta"][str(d)] = {"mse": m, "se": se, "median_delay_s": med,
                                       "never_seen": len(results) - len(delays)}
        print(f"  {d * 100:.1f} cm | {m:.5f} ± {se:.5f} | {med:.2f}"
              + (f" ({len(results) - len(delays)} never seen)" if len(delays) < len(results)
                 else ""))
    if a.eval:
        by = method_switching(os.path.join(a.eval, "per_demo.csv"))
        summary["methods"] = {}
        print("methods on the same demos (bbip eval, switching MSE):")
        for method, demos in sorted(by.items()):
            v = [demos[k] for k in demos]
            m, se = mean_se(v)
            summary["methods"][method] = {"mse": m, "se": se, "n": len(v)}
            print(f"  {method:12s} {m:.5f} ± {se:.5f} (n={len(v)})")
        if "BIP" in summary["methods"]:
            print(f"  half of BIP's: {summary['methods']['BIP']['mse'] / 2:.5f}")
    if a.aligned:
        if not a.eval:
            sys.exit("switch_bound: --aligned needs --eval")
        try:
            bins, table = aligned_table(results, sw, a.unswitched, a.eval, a.observed)
        except (OSError, ValueError, KeyError) as e:
            sys.exit(f"switch_bound: --aligned: {e}")
        summary["aligned"] = {"bin_start_s": bins, "rows": table}
        print("time since the robot's switch starts (s) | " + " | ".join(f"{b:+.1f}" for b in bins))
        for key, v in table.items():
            print(f"{key} | " + " | ".join(f"{x:.4f}" for x in v))
    if a.json:
        with open(a.json, "w") as f:
            json.dump(summary, f, indent=1)
    if a.check:
        floors = [summary["by_delta"][str(d)]["mse"] for d in sorted(deltas)]
        bad = [f"the floor falls from {x:.6f} to {y:.6f} as DELTA grows"
               for x, y in zip(floors, floors[1:]) if y < x]
        if not floors[0] > 0:
            bad.append("the floor is zero: no demo's robot switches")
        for method, v in summary.get("methods", {}).items():
            if not v["mse"] > floors[0]:
                bad.append(f"{method} ({v['mse']:.6f}) is below the floor {floors[0]:.6f}")
        if a.eval and not summary.get("methods"):
            bad.append("no switching demos in the eval's per_demo.csv")
        for b in bad:
            print("switch_bound: check failed:", b, file=sys.stderr)
        if bad:
            sys.exit(1)
        print("switch_bound: check passed")


if __name__ == "__main__":
    main()
