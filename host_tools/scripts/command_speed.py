#!/usr/bin/python3
"""How fast the commanded joints move: peak joint speed against the URDF's velocity limits.

Reads a directory of per-tick CSVs, either `bbip eval` traces (columns `<method>:<joint>`, one
row per 120 Hz frame, `truth:` the demonstrated robot) or `bbip replay` outputs (columns named
by the joints). For every trajectory: the largest |dq/dt| / limit over joints and ticks (finite
differences at 120 Hz), and the fraction of ticks where some joint is over its limit. Prints
the median and the maximum of the first over the files, and the mean of the second.

  command_speed.py out/eval/traces
  command_speed.py out/replay_dir [more dirs...] [--label NAME]   # NAME: one row for them all
  command_speed.py out/eval/traces --max-peak truth=1.0   # exit 1 if the truth ever exceeds

Speeds are finite differences of the CSV values; eval traces carry 6 decimals of radians.
"""
import argparse
import csv
import glob
import os
import sys
import xml.etree.ElementTree as ET

import numpy as np

RATE_HZ = 120.0


OVER_TOLERANCE = 1e-3  # relative


def urdf_limits(path):
    limits = {}
    for joint in ET.parse(path).getroot().iter("joint"):
        lim = joint.find("limit")
        if lim is not None and lim.get("velocity") is not None:
            limits[joint.get("name")] = float(lim.get("velocity"))
    return limits


def read(path):
    """A per-tick CSV (header, then numbers): (header, array frames x columns). A short file, a
    ragged row or a non-number raises ValueError naming the file and line."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if len(rows) < 2:
        raise ValueError(f"{path}: no frames")
    header = rows[0]
    data = []
    for n, r in enumerate(rows[1:], start=2):
        if not r:
            continue
        if len(r) != len(header):
            raise ValueError(f"{path}:{n}: {len(r)} fields, header has {len(header)}")
        try:
            data.append([float(v) for v in r])
        except ValueError as e:
            raise ValueError(f"{path}:{n}: {e}") from None
    return header, np.array(data, dtype=float)


def trajectory_speeds(header, data, limits, label):
    """Per trajectory in one CSV (`<method>:<joint>` columns, or plain joint names under
    `label`): (largest |dq/dt| / limit, fraction of ticks with some joint over its limit)."""
    groups = {}
    for i, h in enumerate(header):
        method, _, joint = h.rpartition(":")
        if joint in limits:
            groups.setdefault(method or label, []).append((i, limits[joint]))
    out = {}
    for method, cols in groups.items():
        q = data[:, [i for i, _ in cols]]
        lim = np.array([v for _, v in cols])
        ratio = np.abs(np.diff(q, axis=0)) * RATE_HZ / lim
        # Over a limit: by more than the traces' 7 significant digits can resolve (a command held
        # at its limit, as the safety gate's is, differences to 1 +- 1e-4 of it).
        out[method] = (float(ratio.max()), float((ratio > 1.0 + OVER_TOLERANCE).any(axis=1).mean()))
    return out


def summarise(peaks, over):
    """{trajectory: {files, peak_over_limit_median, peak_over_limit_max, ticks_over_limit}}."""
    return {m: {"files": len(peaks[m]),
                "peak_over_limit_median": float(np.median(peaks[m])),
                "peak_over_limit_max": float(np.max(peaks[m])),
                "ticks_over_limit": float(np.mean(over[m]))} for m in peaks}


def speeds_of_dirs(dirs, limits, label=None):
    peaks, over = {}, {}
    for d in dirs:
        files = sorted(glob.glob(os.path.join(d, "*.csv")))
        if not files:
            raise FileNotFoundError(f"no CSV files in {d}")
        for f in files:
            header, data = read(f)
            name = label or os.path.basename(os.path.normpath(d))
            for m, (p, o) in trajectory_speeds(header, data, limits, name).items():
                peaks.setdefault(m, []).append(p)
                over.setdefault(m, []).append(o)
    return summarise(peaks, over)


def markdown(table):
    lines = ["| trajectory | files | peak speed / limit, median | max | ticks over a limit |",
             "| --- | --- | --- | --- | --- |"]
    for m, r in table.items():
        lines.append(f"| {m} | {r['files']} | {r['peak_over_limit_median']:.2f} | "
                     f"{r['peak_over_limit_max']:.2f} | {100 * r['ticks_over_limit']:.1f} % |")
    return "\n".join(lines)


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dirs", nargs="+")
    ap.add_argument("--label", help="one row for all replay directories, under this name")
    ap.add_argument("--max-peak", action="append", default=[], metavar="METHOD=RATIO",
                    help="fail when METHOD's largest speed / limit exceeds RATIO")
    ap.add_argument("--urdf", default=os.path.join(here, "..", "robots", "bbip_dual_arm",
                                                   "robot.urdf"))
    args = ap.parse_args()
    limits = urdf_limits(args.urdf)
    try:
        table = speeds_of_dirs(args.dirs, limits, args.label)
    except (FileNotFoundError, ValueError) as e:
        sys.exit(f"command_speed: {e}")
    print(markdown(table))
    failed = False
    for spec in args.max_peak:
        method, _, bound = spec.partition("=")
        if method not in table:
            sys.exit(f"command_speed: no trajectory {method!r}")
        worst = table[method]["peak_over_limit_max"]
        if worst > float(bound):
            print(f"command_speed: {method} reaches {worst:.4f} x its limit (bound {bound})")
            failed = True
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
