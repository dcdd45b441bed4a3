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
import json
import os
import sys

import numpy as np

from command_speed import read as read_csv
from eval_report import load_per_demo, summary as mean_se


def bound_one(demo, twin, n_obs, deltas):
    """Per demo: the time the robot starts to switch, and per delta the oracle's MSE and the
    delay from that start to the switch being seen."""
    header, y = demo
    theader, y0 = twin
    if header != theader or y.shape != y0.shape:
        raise ValueError("demo and twin differ in columns or frames")
    sq = ((y[:, 1 + n_obs:] - y0[:, 1 + n_obs:]) ** 2).mean(axis=1)
    dev = np.abs(y[:, 1:1 + n_obs] - y0[:, 1:1 + n_obs]).max(axis=1)
    frames = len(y)
    start = int(np.argmax(sq > 0.0)) if (sq > 0.0).any() else frames
    out = {"switch_s": float(y[start, 0]) if start < frames else None, "by_delta": {}}
    for d in deltas:
        det = int(np.argmax(dev > d)) if (dev > d).any() else frames
        out["by_delta"][d] = {
            "mse": float(sq[:det].sum() / frames),
            "delay_s": float(y[det, 0] - y[start, 0]) if det < frames and start < frames else None,
        }
    return out


def aligned_table(results, data_sw, twins, eval_dir, n_obs, lo=-0.5, hi=1.5, step=0.1):
    """Per 0.1 s bin of time since the robot's switch starts: mean over demos of each row."""
    nb = int(round((hi - lo) / step))
    rows = {}
    for r in results:
        t0 = r["switch_s"]
        if t0 is None:
            continue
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
        truth = y[:, 1 + n_obs:]
        series = {
            "marker deviation from the twin (m)":
                np.abs(y[:, 1:1 + n_obs] - y0[:, 1:1 + n_obs]).max(axis=1),
            "predicting the twin's robot path": ((truth - y0[:, 1 + n_obs:]) ** 2).mean(axis=1),
        }
        for m in methods:
            pred = tr[:, [col[f"{m}:{j}"] for j in joints]]
            series[m] = ((pred - truth) ** 2).mean(axis=1)
        if f"p:{to_class}" in col:
            series["B-BIP p(class switched to)"] = tr[:, col[f"p:{to_class}"]]
        since = y[:, 0] - t0
        for key, v in series.items():
            acc = rows.setdefault(key, [[] for _ in range(nb)])
            for b in range(nb):
                sel = (lo + b * step <= since) & (since < lo + (b + 1) * step)
                if sel.any():
                    acc[b].append(float(v[sel].mean()))
    bins = [round(lo + b * step, 2) for b in range(nb)]
    return bins, {k: [float(np.mean(x)) if x else float("nan") for x in v]
                  for k, v in rows.items()}


def method_switching(per_demo_path):
    """{method: [switching MSE per demo]} over every switching folder of a bbip eval."""
    rows, _ = load_per_demo(per_demo_path)
    return {m: [mse for s, demos in sets.items() if "_to_" in s for mse in demos.values()]
            for m, sets in rows.items()}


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
        ms = mean_se([r["by_delta"][d]["mse"] for r in results])
        m, se = ms["mse"], ms["se"]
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
        for method, v in sorted(by.items()):
            if not v:
                continue
            summary["methods"][method] = mean_se(v)
            m, se = summary["methods"][method]["mse"], summary["methods"][method]["se"]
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
