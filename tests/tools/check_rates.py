#!/usr/bin/python3
"""The same hugs at several frame rates give the same MSE: for each method and test set, every
rate's MSE is within two combined standard errors of the reference rate's (the last one given).

Usage: check_rates.py RATE=EVAL_DIR ... (the evaluations of `bbip synth --rate RATE` datasets)
"""
import json
import math
import sys


def main():
    runs = []
    for arg in sys.argv[1:]:
        rate, path = arg.split("=", 1)
        with open(f"{path}/results.json") as f:
            runs.append((rate, json.load(f)["methods"]))
    if len(runs) < 2:
        sys.exit(__doc__)
    ref_rate, ref = runs[-1]
    failed = 0
    print("method  set            " + "  ".join(f"{r:>18s}" for r, _ in runs) + "   (MSE ± se)")
    for method in ref:
        for s in ("non_switching", "switching"):
            if s not in ref[method]:
                continue
            cells = []
            for rate, res in runs:
                e = res[method][s]
                cells.append(f"{e['mse']:.5f} ± {e['se']:.5f}")
                r = ref[method][s]
                bound = 2 * math.hypot(e["se"], r["se"])
                if abs(e["mse"] - r["mse"]) > bound:
                    print(f"FAIL: {method} {s} at {rate} Hz: {e['mse']:.5f} against "
                          f"{r['mse']:.5f} at {ref_rate} Hz, more than {bound:.5f} apart")
                    failed += 1
            print(f"{method:7s} {s:14s} " + "  ".join(f"{c:>18s}" for c in cells))
    if failed:
        sys.exit(1)
    print(f"every rate within two combined standard errors of {ref_rate} Hz")


if __name__ == "__main__":
    main()
