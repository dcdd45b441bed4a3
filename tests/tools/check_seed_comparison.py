#!/usr/bin/python3
"""Checks host_tools/scripts/seed_comparison.py.

1. On made-up per_demo.csv files with a known answer, through the command line: a method 10 %
   above B-BIP on every demo is "B-BIP lower", 10 % below is "LSTM lower"; seeds that scatter
   +-10 % around B-BIP, B-BIP runs (filter seeds) that scatter +-10 %, and a difference carried
   by one person alone, are "equal at this precision" (both methods' seed spread and the person
   clustering are in the interval); the mean difference is the mean of the seeds' means minus
   the mean of B-BIP's runs.
2. On a real `bbip eval` directory (argument 1), compared with itself as the only seed: the
   difference is its LSTM mean minus its B-BIP mean from results.json.

  check_seed_comparison.py <eval dir with B-BIP and LSTM rows>
"""
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

SCRIPT = os.path.join(os.path.dirname(__file__), "..", "..", "host_tools", "scripts",
                      "seed_comparison.py")
failures = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        failures.append(what)


def write_eval(path, rows):
    os.makedirs(path, exist_ok=True)
    with open(os.path.join(path, "per_demo.csv"), "w") as f:
        f.write("method,test_set,demo,frames,mse,mse_by_tenth,p_true_by_tenth\n")
        for method, demo, mse in rows:
            f.write(f"{method},non_switching,{demo},300,{mse:.9g},,\n")


def run(bases, evals, tmp):
    out = os.path.join(tmp, "r.json")
    p = subprocess.run([sys.executable, SCRIPT, "--baseline", *bases, "--evals", *evals,
                        "--json", out], capture_output=True, text=True)
    print(p.stdout, end="")
    if p.returncode != 0:
        print(p.stderr)
        return None
    with open(out) as f:
        return json.load(f)


def synthetic(tmp):
    rng = np.random.default_rng(3)
    demos = [f"left_high/p{p:02d}_d{d:02d}.csv" for p in range(1, 11) for d in range(1, 11)]
    b = dict(zip(demos, 0.003 * np.exp(rng.normal(0, 0.3, len(demos)))))

    def case(name, factors, b_factors=(1.0,)):
        # factors: one per LSTM seed, each a function demo -> multiplier of B-BIP's MSE;
        # b_factors: one per B-BIP run (filter seed), multipliers of B-BIP's MSE
        dirs = []
        for s, fac in enumerate(factors):
            rows = [("LSTM", d, b[d] * fac(d) * (1 + 0.01 * rng.normal())) for d in demos]
            if s == 0:
                rows += [("B-BIP", d, b[d] * b_factors[0]) for d in demos]
            dirs.append(os.path.join(tmp, f"{name}_s{s + 1}"))
            write_eval(dirs[-1], rows)
        bases = [dirs[0]]
        for r, f in enumerate(b_factors[1:]):
            bases.append(os.path.join(tmp, f"{name}_b{r + 2}"))
            write_eval(bases[-1], [("B-BIP", d, b[d] * f) for d in demos])
        return run(bases, dirs, tmp), dirs

    r, dirs = case("above", [lambda d: 1.10] * 3)
    check(r is not None and r["verdict"] == "B-BIP lower", "10 % above on every demo: B-BIP lower")
    if r:
        seed_means = []
        for e in dirs:
            with open(os.path.join(e, "per_demo.csv")) as f:
                seed_means.append(np.mean([float(line.split(",")[4]) for line in f
                                           if line.startswith("LSTM,")]))
        want = float(np.mean(seed_means)) - float(np.mean(list(b.values())))
        check(abs(r["diff"] - want) < 1e-12 and r["ci95"][0] < r["diff"] < r["ci95"][1],
              f"the difference is the seeds' mean minus B-BIP's ({r['diff']:.3g} vs {want:.3g})")
        check(r["n_seeds"] == 3 and r["n_people"] == 10 and r["n_demos"] == 100, "counts")
    r, _ = case("below", [lambda d: 0.90] * 3)
    check(r is not None and r["verdict"] == "LSTM lower", "10 % below on every demo: LSTM lower")
    r, _ = case("seeds", [lambda d: 1.10, lambda d: 0.90, lambda d: 1.12, lambda d: 0.92])
    check(r is not None and r["verdict"] == "equal at this precision",
          "seeds scattering +-10 %: equal (the seed spread is in the interval)")
    r, _ = case("b_runs", [lambda d: 1.05] * 3, b_factors=(1.0, 1.02, 1.04))
    check(r is not None and abs(r["diff"] - (1.05 - 1.02) * np.mean(list(b.values())))
          < 2e-3 * np.mean(list(b.values())) and r["verdict"] == "B-BIP lower"
          and r["n_b_bip_seeds"] == 3,
          "three B-BIP runs: B-BIP is their mean (the method is 3 % above it)")
    r, _ = case("b_scatter", [lambda d: 1.05] * 3, b_factors=(1.0, 1.2, 0.85, 1.15, 0.9))
    check(r is not None and r["verdict"] == "equal at this precision",
          "B-BIP runs scattering +-15 %: equal (B-BIP's seed spread is in the interval)")
    r, _ = case("one_person", [lambda d: 1.8 if "/p01_" in d else 0.99] * 3)
    check(r is not None and r["verdict"] == "equal at this precision"
          and r["ci95"][0] > 0 > r["person_clustered_ci95"][0],
          "one person carries the difference: the demo interval excludes 0, the person-"
          "clustered one does not, so equal")
    # Different demos in a seed's run are refused.
    bad = os.path.join(tmp, "bad")
    write_eval(bad, [("LSTM", d, b[d]) for d in demos[:-1]])
    p = subprocess.run([sys.executable, SCRIPT, "--baseline", dirs[0], "--evals", bad],
                       capture_output=True, text=True)
    check(p.returncode != 0 and "same demos" in p.stderr, "a run on other demos is refused")


def real(eval_dir, tmp):
    r = run([eval_dir], [eval_dir], tmp)
    with open(os.path.join(eval_dir, "results.json")) as f:
        res = json.load(f)["methods"]
    want = res["LSTM"]["non_switching"]["mse"] - res["B-BIP"]["non_switching"]["mse"]
    check(r is not None and abs(r["diff"] - want) <= 1e-9 * max(1.0, abs(want)) + 1e-12,
          f"{eval_dir}: LSTM - B-BIP from results.json ({want:.3g})")


def main():
    with tempfile.TemporaryDirectory() as tmp:
        synthetic(tmp)
        if len(sys.argv) > 1:
            real(sys.argv[1], tmp)
    if failures:
        sys.exit(f"{len(failures)} check(s) failed")


if __name__ == "__main__":
    main()
