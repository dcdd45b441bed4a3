#!/usr/bin/python3
"""A method's expected MSE over its training seeds against B-BIP's, on the same test demos.

One `bbip eval` run scores one trained LSTM (one `--seed`). Its MSE moves with the seed by more
than some of the differences the table has to rank, so this script takes several runs of one
method (one eval directory per seed, all on the same test demos) and B-BIP's per-demo MSEs from
one of them, and reports:

- per seed s, D_s = mean over demos of (method_s - B-BIP), with its paired 95 % interval
  (eval_report.paired_vs);
- D = the mean over seeds of D_s, with a 95 % interval holding both the seed-to-seed spread and
  the demo sampling: Var(D) = Var_s(D_s) / k + Var_i(d_i) / n, d_i = mean over seeds of
  method_s,i - B-BIP_i (normal quantile);
- the same mean clustered by person (demo names `<class>/pNN_dMM.csv`): Student t over the
  people's mean d (df = people - 1), since demos of one person are not independent.

The verdict needs both intervals on one side of zero: "B-BIP lower", "<method> lower", otherwise
"equal at this precision".

  seed_comparison.py --baseline out/eval_s1 --method LSTM --evals out/eval_s1 out/eval_s2 ... \
      [--test-set non_switching] [--json out.json]
"""
import argparse
import json
import math
import os
import re
import sys
from collections import defaultdict

import numpy as np
from scipy import stats

from eval_report import load_per_demo, paired_vs


def per_demo(eval_dir, method, test_set):
    rows, _ = load_per_demo(os.path.join(eval_dir, "per_demo.csv"))
    if method not in rows or test_set not in rows[method]:
        sys.exit(f"{eval_dir}: no {method} rows on {test_set}")
    return rows[method][test_set]


def person_of(demo):
    m = re.search(r"(?:^|/)(p\d+)_", demo)
    if not m:
        sys.exit(f"demo name '{demo}' does not name a person (pNN_...)")
    return m.group(1)


def compare(base, runs):
    """base: {demo: MSE} of B-BIP; runs: a list of {demo: MSE}, one per seed, on the same demos."""
    demos = sorted(base)
    for k, r in enumerate(runs):
        if sorted(r) != demos:
            sys.exit(f"run {k + 1} is not on the same demos as the baseline")
    b = np.array([base[d] for d in demos])
    x = np.array([[r[d] for d in demos] for r in runs])  # seeds x demos
    ref = float(b.mean())
    seeds = [paired_vs(b, xs, 1) for xs in x]
    d_i = x.mean(axis=0) - b
    k, n = x.shape
    d_s = np.array([s["diff"] for s in seeds])
    mean = float(d_i.mean())
    var = (float(d_s.var(ddof=1)) / k if k > 1 else 0.0) + float(d_i.var(ddof=1)) / n
    half = 1.959964 * math.sqrt(var)
    people = defaultdict(list)
    for d, v in zip(demos, d_i):
        people[person_of(d)].append(v)
    pm = np.array([np.mean(v) for v in people.values()])
    phalf = float(stats.t.ppf(0.975, len(pm) - 1) * pm.std(ddof=1) / math.sqrt(len(pm)))
    both = [mean - half, mean + half, float(pm.mean()) - phalf, float(pm.mean()) + phalf]
    return {
        "n_demos": int(n), "n_seeds": int(k), "n_people": int(len(pm)),
        "b_bip_mse": ref,
        "method_mse_per_seed": [float(v) for v in x.mean(axis=1)],
        "method_mse_seed_mean": float(x.mean()),
        "per_seed": seeds,
        "diff": mean,
        "ci95": [mean - half, mean + half],
        "relative_ci95": [(mean - half) / ref, (mean + half) / ref],
        "person_clustered_ci95": both[2:],
        "verdict": ("B-BIP lower" if min(both) > 0 else
                    "method lower" if max(both) < 0 else "equal at this precision"),
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--baseline", required=True, help="eval directory with the B-BIP rows")
    ap.add_argument("--method", default="LSTM")
    ap.add_argument("--evals", nargs="+", required=True, help="one eval directory per seed")
    ap.add_argument("--test-set", default="non_switching")
    ap.add_argument("--json")
    a = ap.parse_args()
    r = compare(per_demo(a.baseline, "B-BIP", a.test_set),
                [per_demo(e, a.method, a.test_set) for e in a.evals])
    if r["verdict"] == "method lower":
        r["verdict"] = a.method + " lower"
    ref = r["b_bip_mse"]
    print(f"{a.test_set}: {r['n_demos']} demos of {r['n_people']} people, B-BIP {ref:.5f}")
    for e, s, m in zip(a.evals, r["per_seed"], r["method_mse_per_seed"]):
        lo, hi = s["relative_ci95"]
        print(f"  {a.method} {e}: {m:.5f}, {a.method} - B-BIP {100 * s['diff'] / ref:+.1f} % "
              f"({100 * lo:+.1f} .. {100 * hi:+.1f} %), B-BIP lower on "
              f"{100 * s['b_bip_lower_share']:.0f} %")
    lo, hi = r["relative_ci95"]
    plo, phi = (v / ref for v in r["person_clustered_ci95"])
    print(f"  over {r['n_seeds']} seed(s): {a.method} {r['method_mse_seed_mean']:.5f}, "
          f"{a.method} - B-BIP {100 * r['diff'] / ref:+.2f} % ({100 * lo:+.2f} .. {100 * hi:+.2f} %;"
          f" clustered by person {100 * plo:+.2f} .. {100 * phi:+.2f} %): {r['verdict']}")
    if a.json:
        with open(a.json, "w") as f:
            json.dump(r, f, indent=1)


if __name__ == "__main__":
    main()
