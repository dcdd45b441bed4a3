#!/usr/bin/python3
"""Checks a `bbip eval` output directory: results.json has the schema of issue 5
({"methods": {name: {test set: {"mse", "se", "n"}}}}) with finite numbers for every requested
method and set, results.md holds the table, and the requested figures are PNG files. When B-BIP
and another method are scored on a headline set, the paired comparison with B-BIP is there and
agrees with the table: every method is scored on the same demos, so the mean of the per-demo
differences is the difference of the means, and it lies inside its interval."""
import argparse
import json
import math
import os
import sys


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("out")
    ap.add_argument("--methods", required=True)
    ap.add_argument("--sets", required=True)
    ap.add_argument("--figures", default="")
    ap.add_argument("--bbip-beats-bip", default="", help="a set where B-BIP's MSE must be lower")
    ap.add_argument("--bbip-over-bip-max", default="", metavar="SET=RATIO",
                    help="B-BIP's MSE on SET (non_switching or switching) must be at most RATIO "
                         "times BIP's, and the report's bootstrap interval must hold the ratio")
    ap.add_argument("--command-speed", action="store_true",
                    help="results.json reports commanded joint speeds for every method, and the "
                         "demonstrated robot's stay within the URDF limits")
    ap.add_argument("--gated", action="store_true",
                    help="B-BIP's gated command is reported (B-BIP-gated, gate.json) and kept "
                         "every limit and margin over the test demos, and it is not compared "
                         "with the methods")
    a = ap.parse_args()
    errors = []
    methods = a.methods.split(",")
    r = json.load(open(os.path.join(a.out, "results.json")))
    for m in methods:
        if m not in r.get("methods", {}):
            errors.append(f"method {m} missing")
            continue
        for s in a.sets.split(","):
            e = r["methods"][m].get(s)
            if e is None:
                errors.append(f"{m}: test set {s} missing")
                continue
            if set(e) != {"mse", "se", "n"}:
                errors.append(f"{m}/{s}: keys {sorted(e)}")
            elif not (e["n"] > 0 and math.isfinite(e["mse"]) and e["mse"] >= 0):
                errors.append(f"{m}/{s}: {e}")
    for s in ("non_switching", "switching"):
        if "B-BIP" not in methods or s not in a.sets.split(","):
            continue
        paired = r.get("significance", {}).get(s, {}).get("paired_vs_B-BIP", {})
        for m in methods:
            if m == "B-BIP" or m not in r.get("methods", {}):
                continue
            e = paired.get(m)
            if e is None:
                errors.append(f"significance/{s}: no paired comparison of {m} with B-BIP")
                continue
            want = r["methods"][m][s]["mse"] - r["methods"]["B-BIP"][s]["mse"]
            lo, hi = e["ci95"]
            if not (abs(e["diff"] - want) <= 1e-9 * max(1.0, abs(want)) and lo <= e["diff"] <= hi
                    and 0.0 <= e["b_bip_lower_share"] <= 1.0
                    and 0.0 <= e["t_bonferroni"] <= 1.0 and 0.0 <= e["wilcoxon_bonferroni"] <= 1.0):
                errors.append(f"significance/{s}: paired {m}: {e} (difference of means {want})")
    md = open(os.path.join(a.out, "results.md")).read()
    for m in methods:
        if f"| {m} |" not in md:
            errors.append(f"results.md has no row for {m}")
    for f in filter(None, a.figures.split(",")):
        p = os.path.join(a.out, f)
        if not os.path.exists(p) or open(p, "rb").read(8) != b"\x89PNG\r\n\x1a\n":
            errors.append(f"{f}: not a PNG")
    if a.bbip_beats_bip:
        s = a.bbip_beats_bip
        b, p = r["methods"]["B-BIP"][s]["mse"], r["methods"]["BIP"][s]["mse"]
        if not b < p:
            errors.append(f"{s}: B-BIP {b} is not below BIP {p}")
    if a.bbip_over_bip_max:
        s, limit = a.bbip_over_bip_max.split("=")
        b, p = r["methods"]["B-BIP"][s]["mse"], r["methods"]["BIP"][s]["mse"]
        e = r.get("significance", {}).get(s, {}).get("b_bip_over_bip")
        print(f"{s}: B-BIP {b:.5f}, BIP {p:.5f}: ratio {b / p:.3f} (at most {limit} required)")
        if not b <= float(limit) * p:
            errors.append(f"{s}: B-BIP's MSE {b:.5f} is {b / p:.3f} x BIP's {p:.5f}, "
                          f"above {limit}")
        if e is None:
            errors.append(f"significance/{s}: no b_bip_over_bip ratio")
        elif not (abs(e["ratio"] - b / p) <= 1e-9 and
                  e["bootstrap_ci95"][0] <= e["ratio"] <= e["bootstrap_ci95"][1]):
            errors.append(f"significance/{s}: b_bip_over_bip {e} (ratio of the means {b / p})")
        elif f"B-BIP's MSE over BIP's, {s}:" not in open(os.path.join(a.out, "results.md")).read():
            errors.append(f"results.md does not give B-BIP's MSE over BIP's on {s}")
    if a.command_speed:
        for key, demos in (("command_speed", "switching"),
                           ("command_speed_non_switching", "non-switching")):
            cs = r.get(key, {})
            for m in ["truth"] + methods:
                e = cs.get(m)
                if e is None:
                    errors.append(f"{key}: {m} missing")
                elif not (e["files"] > 0 and math.isfinite(e["peak_over_limit_max"])):
                    errors.append(f"{key}: {m}: {e}")
            # 1e-3: the traces carry 6 decimals of radians.
            if "truth" in cs and cs["truth"]["peak_over_limit_max"] > 1.001:
                errors.append(f"{key}: the demonstrated robot reaches "
                              f"{cs['truth']['peak_over_limit_max']:.4f} x a URDF limit")
            if f"Commanded joint speed over the {demos} demos" not in md:
                errors.append(f"results.md has no command speed table for the {demos} demos")
    if a.gated:
        g = r.get("gate")
        if "B-BIP-gated" not in r.get("methods", {}) or g is None:
            errors.append("no B-BIP-gated row or no gate summary")
        else:
            if not (g["ticks"] > 0 and g["ticks_outside_position_limits"] == 0
                    and g["ticks_within_a_margin"] == 0
                    and g["peak_speed_over_limit"] <= 1 + 1e-5
                    and g["peak_acceleration_over_limit"] <= 1 + 1e-5):
                errors.append(f"the gated command broke a limit or a margin: {g}")
            for s in ("non_switching", "switching"):
                paired = r.get("significance", {}).get(s, {}).get("paired_vs_B-BIP", {})
                if "B-BIP-gated" in paired:
                    errors.append(f"significance/{s}: B-BIP-gated is compared as a method")
            if "| B-BIP-gated |" not in md or "B-BIP-gated is B-BIP's command" not in md:
                errors.append("results.md does not report B-BIP-gated and the gate")
    if len(methods) > 1 and "B-BIP" in methods and "Paired with B-BIP" not in md:
        errors.append("results.md has no paired comparison with B-BIP")
    if errors:
        print("\n".join(errors))
        sys.exit(1)
    print(f"{a.out}: results.json and results.md complete")


if __name__ == "__main__":
    main()
