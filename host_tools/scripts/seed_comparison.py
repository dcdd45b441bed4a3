#!/usr/bin/python3
"""A method's expected MSE over its training seeds against B-BIP's, on the same test demos.

One `bbip eval` run scores one trained LSTM (one `--seed`) and one run of the firmware filter
(one `--filter-seed`). The LSTM's MSE moves with its seed by more than some of the differences
the table has to rank, so this script takes several runs of one method (one eval directory per
seed, all on the same test demos) and B-BIP's per-demo MSEs from one or more runs (one per filter
seed; B-BIP_i is their mean), and reports:

- per seed s, D_s = mean over demos of (method_s - B-BIP), with its paired 95 % interval
  (eval_report.paired_vs);
- D = the mean over seeds of D_s, with a 95 % interval holding the seed-to-seed spread of both
  methods and the demo sampling: Var(D) = Var_s(M_s) / k + Var_r(B_r) / k_b + Var_i(d_i) / n,
  with M_s and B_r the seeds' mean MSEs and d_i = mean over seeds of method_s,i - B-BIP_i
  (normal quantile);
- the same mean clustered by person (demo names `<class>/pNN_dMM.csv`): Student t over the
  people's mean d (df = people - 1), since demos of one person are not independent.

The verdict needs both intervals on one side of zero: "B-BIP lower", "<method> lower", otherwise
"equal at this precision".

  seed_comparison.py --baseline out/eval_s1 [more B-BIP runs] --method LSTM \
      --evals out/eval_s1 out/eval_s2 ... [--test-set non_switching] [--json out.json]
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


def compare(bases, runs, method="LSTM"):
    """bases: B-BIP's {demo: MSE}, one per filter seed; runs: the method's, one per seed; all on
    the same demos."""
    demos = sorted(bases[0])
    for what, lst in (("baseline", bases), ("run", runs)):
        for k, r in enumerate(lst):
            if sorted(r) != demos:
                sys.exit(f"{what} {k + 1} is not on the same demos as the first baseline")
    bs = np.array([[r[d] for d in demos] for r in bases])  # B-BIP seeds x demos
    b = bs.mean(axis=0)
    x = np.array([[r[d] for d in demos] for r in runs])  # seeds x demos
    ref = float(b.mean())
    seeds = [paired_vs(b, xs, 1) for xs in x]
    d_i = x.mean(axis=0) - b
    k, n = x.shape
    kb = bs.shape[0]
    mean = float(d_i.mean())
    var = ((float(x.mean(axis=1).var(ddof=1)) / k if k > 1 else 0.0)
           + (float(bs.mean(axis=1).var(ddof=1)) / kb if kb > 1 else 0.0)
           + float(d_i.var(ddof=1)) / n)
    half = float(stats.norm.ppf(0.975)) * math.sqrt(var)
    people = defaultdict(list)
    for d, v in zip(demos, d_i):
        people[person_of(d)].append(v)
    pm = np.array([np.mean(v) for v in people.values()])
    phalf = float(stats.t.ppf(0.975, len(pm) - 1) * pm.std(ddof=1) / math.sqrt(len(pm)))
    ci = [mean - half, mean + half]
    person_ci = [float(pm.mean()) - phalf, float(pm.mean()) + phalf]
    return {
        "n_demos": int(n), "n_seeds": int(k), "n_b_bip_seeds": int(kb), "n_people": int(len(pm)),
        "b_bip_mse": ref,
        "b_bip_mse_per_seed": [float(v) for v in bs.mean(axis=1)],
        "method_mse_per_seed": [float(v) for v in x.mean(axis=1)],
        "method_mse_seed_mean": float(x.mean()),
        "per_seed": seeds,
        "diff": mean,
        "ci95": ci,
        "relative_ci95": [v / ref for v in ci],
        "person_clustered_ci95": person_ci,
        "verdict": ("B-BIP lower" if min(ci + person_ci) > 0 else
                    method + " lower" if max(ci + person_ci) < 0 else "equal at this precision"),
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--baseline", nargs="+", required=True,
                    help="eval directories with B-BIP rows, one per filter seed")
    ap.add_argument("--method", default="LSTM")
    ap.add_argument("--evals", nargs="+", required=True, help="one eval directory per seed")
    ap.add_argument("--test-set", default="non_switching")
    ap.add_argument("--json")
    a = ap.parse_args()
    r = compare([per_demo(e, "B-BIP", a.test_set) for e in a.baseline],
                [per_demo(e, a.method, a.test_set) for e in a.evals], a.method)
    ref = r["b_bip_mse"]
    per = " / ".join(f"{v:.5f}" for v in r["b_bip_mse_per_seed"])
    print(f"{a.test_set}: {r['n_demos']} demos of {r['n_people']} people, B-BIP {ref:.5f}"
          + (f" (mean of {r['n_b_bip_seeds']} runs: {per})" if r["n_b_bip_seeds"] > 1 else ""))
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
