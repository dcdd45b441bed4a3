#!/usr/bin/python3
"""The report of `bbip eval`: results.json, results.md and the figures, from <eval>/per_demo.csv,
<eval>/traces/ and <eval>/lda.csv (all written by bbip eval).

Metric (paper, Table II): per demo, the MSE of all controlled DoFs over all frames; per method and
test set, the mean over demos +- its standard error. Significance: Tukey's range test (HSD) over
the methods on each test set, and Welch's t-test of every other method against B-BIP with a
Bonferroni correction. Every method is scored on the same demos, so the report also gives the
paired comparison with B-BIP: the mean over demos of (method - B-BIP) with its 95 % confidence
interval (Student t on the per-demo differences), the paired t-test and the Wilcoxon signed-rank
test (both Bonferroni-corrected), and the share of demos on which B-BIP's MSE is the lower. The
interval says how large a difference the test set can resolve. B-BIP's MSE as a fraction of BIP's
(the paper's headline, "at most half" on switching hugs) comes with a paired bootstrap interval:
20,000 resamples of the demos with replacement (numpy's default_rng, seed 0), the ratio of the
two means in each, its 2.5 and 97.5 percentiles, and the share of resamples at or below one half.

Figures: fig6_switching.png (paper Fig. 6 analogue, one switching demo: observed hand heights and
B-BIP's robot end-effector heights, the class probabilities as stacked areas, the observed
trajectory in the LDA plane over the class distributions) and fig5_lag.png (paper Fig. 5: per
method, the summed Pearson correlation between each of the person's hand heights and the same-side
robot end-effector height, as a function of the lag applied to the robot, averaged over the
switching demos).

Command speed (with --urdf): over the switching traces (`command_speed`) and over the
non-switching ones (`command_speed_non_switching`), each method's largest commanded joint speed as
a multiple of the URDF's velocity limit, and the share of ticks over a limit (command_speed.py
beside this script; the safety gate has to limit what the methods command).
"""
import argparse
import csv
import glob
import json
import math
import os
from collections import defaultdict

import numpy as np
from scipy import stats

import command_speed

ORDER = ["B-BIP", "B-BIP-gated", "B-BIP-paper", "BIP", "ProMP", "LSTM"]
# B-BIP's command after the safety gate: reported beside the methods, never compared with them
# (it is B-BIP, limited; the significance tests and the best marks are over the methods alone).
NOT_A_METHOD = {"B-BIP-gated"}


def load_per_demo(path):
    rows = defaultdict(lambda: defaultdict(dict))
    tenths = defaultdict(lambda: defaultdict(list))
    with open(path) as f:
        for r in csv.DictReader(f):
            rows[r["method"]][r["test_set"]][r["demo"]] = float(r["mse"])
            if r.get("mse_by_tenth"):
                tenths[r["method"]][r["test_set"]].append(
                    ([float(v) for v in r["mse_by_tenth"].split(";")],
                     [float(v) for v in r["p_true_by_tenth"].split(";")]
                     if r.get("p_true_by_tenth") else None))
    return rows, tenths


def by_tenth(tenths, methods):
    """Mean over demos of the MSE in each tenth of the demo, per method, on the non-switching
    set and on all switching demos; and B-BIP's mean probability of the true class."""
    out = {}
    for m in methods:
        out[m] = {}
        for name, keep in (("non_switching", lambda s: s == "non_switching"),
                           ("switching", lambda s: s != "non_switching")):
            rows = [t for s, lst in tenths[m].items() if keep(s) for t in lst]
            if rows:
                out[m][name] = [float(v) for v in np.mean([r[0] for r in rows], axis=0)]
                ps = [r[1] for r in rows if r[1]]
                if ps:
                    out[m][name + "_p_true"] = [float(v) for v in np.mean(ps, axis=0)]
    return out


def summary(values):
    v = np.asarray(values)
    se = float(v.std(ddof=1) / math.sqrt(len(v))) if len(v) > 1 else float("nan")
    return {"mse": float(v.mean()), "se": se, "n": int(len(v))}


def paired_vs(b, x, corrections):
    """The paired comparison of x with b (per-demo MSEs of the same demos, in the same order):
    mean and 95 % interval of x - b, relative to b's mean too, the paired t-test and Wilcoxon
    signed-rank p-values times `corrections` (capped at 1), and the share of demos with b < x."""
    d = np.asarray(x) - np.asarray(b)
    n = len(d)
    mean = float(d.mean())
    half = float(stats.t.ppf(0.975, n - 1) * d.std(ddof=1) / math.sqrt(n))
    ref = float(np.mean(b))
    # Both tests need a non-zero difference; identical predictions give p = 1.
    differs = bool(np.any(d != 0))
    wil = float(stats.wilcoxon(x, b).pvalue) if differs else 1.0
    tt = float(stats.ttest_rel(x, b).pvalue) if differs else 1.0
    return {"diff": mean, "ci95": [mean - half, mean + half],
            "relative_ci95": [(mean - half) / ref, (mean + half) / ref],
            "t_bonferroni": min(1.0, tt * corrections),
            "wilcoxon_bonferroni": min(1.0, wil * corrections),
            "b_bip_lower_share": float(np.mean(d > 0))}


def ratio_bootstrap(b, x, draws=20000, seed=0):
    """mean(b) / mean(x) over the same demos, with its paired bootstrap 95 % interval and the
    share of resamples at or below 0.5."""
    b, x = np.asarray(b), np.asarray(x)
    idx = np.random.default_rng(seed).integers(0, len(b), size=(draws, len(b)))
    r = b[idx].mean(axis=1) / x[idx].mean(axis=1)
    lo, hi = np.percentile(r, [2.5, 97.5])
    return {"ratio": float(b.mean() / x.mean()), "bootstrap_ci95": [float(lo), float(hi)],
            "share_at_or_below_half": float(np.mean(r <= 0.5)), "draws": draws, "seed": seed}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--eval", required=True)
    ap.add_argument("--no-figures", action="store_true")
    ap.add_argument("--urdf", help="the robot's URDF: report commanded joint speeds")
    ap.add_argument("--unit", default="",
                    help="the controlled columns' unit (the config's dataset.units), e.g. rad")
    a = ap.parse_args()
    per, tenths = load_per_demo(os.path.join(a.eval, "per_demo.csv"))
    methods = [m for m in ORDER if m in per] + [m for m in per if m not in ORDER]
    folders = sorted({s for m in methods for s in per[m] if s != "non_switching"})
    sets = {}
    for m in methods:
        sets[m] = {}
        if "non_switching" in per[m]:
            sets[m]["non_switching"] = per[m]["non_switching"]
        pooled = {}
        for s in folders:
            pooled.update({s + "/" + k: v for k, v in per[m].get(s, {}).items()})
            sets[m][s] = per[m].get(s, {})
        if pooled:
            sets[m]["switching"] = pooled
    names = ["non_switching", "switching"] + folders
    results = {"methods": {m: {s: summary(list(sets[m][s].values()))
                               for s in names if sets[m].get(s)} for m in methods}}
    # Significance on the two headline sets.
    sig = {}
    for s in ["non_switching", "switching"]:
        ms = [m for m in methods if sets[m].get(s) and m not in NOT_A_METHOD]
        if len(ms) < 2:
            continue
        keys = sorted(sets[ms[0]][s])
        samples = [np.array([sets[m][s][k] for k in keys]) for m in ms]
        entry = {}
        if all(len(x) > 1 for x in samples):
            th = stats.tukey_hsd(*samples)
            entry["tukey_hsd"] = {f"{ms[i]} vs {ms[j]}": float(th.pvalue[i, j])
                                  for i in range(len(ms)) for j in range(i + 1, len(ms))}
            if "B-BIP" in ms:
                b = samples[ms.index("B-BIP")]
                entry["welch_bonferroni_vs_B-BIP"] = {
                    m: float(min(1.0, stats.ttest_ind(b, samples[i], equal_var=False).pvalue
                                 * (len(ms) - 1)))
                    for i, m in enumerate(ms) if m != "B-BIP"}
                entry["paired_vs_B-BIP"] = {
                    m: paired_vs(b, samples[i], len(ms) - 1)
                    for i, m in enumerate(ms) if m != "B-BIP"}
                if "BIP" in ms:
                    entry["b_bip_over_bip"] = ratio_bootstrap(b, samples[ms.index("BIP")])
        sig[s] = entry
    results["significance"] = sig
    results["mse_by_tenth"] = by_tenth(tenths, methods)
    lag = None if a.no_figures else figures(a.eval, methods)
    if lag:
        results["lag"] = lag
    traces = os.path.join(a.eval, "traces")
    for key, d in (("command_speed", traces),
                   ("command_speed_non_switching", os.path.join(traces, "non_switching"))):
        if a.urdf and glob.glob(os.path.join(d, "*.csv")):
            results[key] = command_speed.speeds_of_dirs([d], command_speed.urdf_limits(a.urdf))
    gate = os.path.join(a.eval, "gate.json")
    if os.path.exists(gate):  # what B-BIP's safety gate did over the test demos (bbip eval)
        with open(gate) as f:
            results["gate"] = json.load(f)
    results["unit"] = a.unit  # of the controlled columns; the MSEs are in its square
    with open(os.path.join(a.eval, "results.json"), "w") as f:
        json.dump(results, f, indent=2)
    write_markdown(a.eval, results, methods, names, squared(a.unit))
    print(open(os.path.join(a.eval, "results.md")).read())


def fmt(e):
    return f"{e['mse']:.5f} ± {e['se']:.5f} (n={e['n']})" if e else "–"


def squared(unit):
    """How the report writes an MSE's unit: rad², or the config's unit squared."""
    return f"{unit}²" if unit else "the controlled columns' units squared"


def write_markdown(out, results, methods, names, mse_unit):
    R = results["methods"]
    lines = ["# bbip eval: results", "",
             f"MSE of the controlled DoFs ({mse_unit}, predicted at every frame from the frames so far) "
             "against the demonstrated response; mean ± standard error over demos.", ""]
    cols = [s for s in names if any(s in R[m] for m in methods)]
    lines.append("| method | " + " | ".join(cols) + " |")
    lines.append("|---" * (len(cols) + 1) + "|")
    best = {s: min((R[m][s]["mse"], m) for m in methods if s in R[m] and m not in NOT_A_METHOD)[1]
            for s in cols}
    for m in methods:
        cells = []
        for s in cols:
            c = fmt(R[m].get(s))
            cells.append(f"**{c}**" if best[s] == m else c)
        lines.append(f"| {m} | " + " | ".join(cells) + " |")
    lines.append("")
    if "gate" in results:
        g = results["gate"]
        lines.append(
            f"B-BIP-gated is B-BIP's command after the safety gate (not compared with the methods). "
            f"Over the {g['ticks']} ticks of the test demos the gate changed the command on "
            f"{100 * g['changed'] / max(g['ticks'], 1):.1f} % of them (by "
            f"{g['mean_largest_deviation_rad']:.3f} on the most changed joint, on average) and "
            f"braked or held on "
            f"{g['braking_or_held']}; peak joint speed {g['peak_speed_over_limit']:.3f} and "
            f"acceleration {g['peak_acceleration_over_limit']:.3f} × the limits; "
            f"{g['ticks_outside_position_limits']} ticks outside a position limit, "
            f"{g['ticks_within_a_margin']} with a pair within its margin.")
        lines.append("")
    for s, entry in results["significance"].items():
        if "tukey_hsd" in entry:
            lines.append(f"Tukey HSD p-values, {s}: " + ", ".join(
                f"{k} {v:.2g}" for k, v in entry["tukey_hsd"].items()))
            lines.append("")
        if "welch_bonferroni_vs_B-BIP" in entry:
            lines.append(f"Welch t-test vs B-BIP (Bonferroni), {s}: " + ", ".join(
                f"{k} {v:.2g}" for k, v in entry["welch_bonferroni_vs_B-BIP"].items()))
            lines.append("")
        if "b_bip_over_bip" in entry:
            e = entry["b_bip_over_bip"]
            lo, hi = e["bootstrap_ci95"]
            lines.append(f"B-BIP's MSE over BIP's, {s}: {e['ratio']:.3f} (paired bootstrap 95 % "
                         f"interval {lo:.3f}–{hi:.3f}, {e['draws']} draws, seed {e['seed']}; "
                         f"{100 * e['share_at_or_below_half']:.0f} % of the draws at or below "
                         "one half)")
            lines.append("")
        if "paired_vs_B-BIP" in entry:
            lines.append(f"Paired with B-BIP over the same demos, {s}: method − B-BIP, mean and "
                         "95 % interval (relative to B-BIP's mean); paired t and Wilcoxon "
                         "p-values (Bonferroni); share of demos where B-BIP is lower:")
            lines.append("")
            lines.append(f"| method | method − B-BIP ({mse_unit}) | 95 % interval | relative | "
                         "paired t | Wilcoxon | B-BIP lower on |")
            lines.append("|---" * 7 + "|")
            for m, e in entry["paired_vs_B-BIP"].items():
                lo, hi = e["ci95"]
                rlo, rhi = e["relative_ci95"]
                lines.append(f"| {m} | {e['diff']:+.6f} | {lo:+.6f} … {hi:+.6f} | "
                             f"{100 * rlo:+.1f} % … {100 * rhi:+.1f} % | "
                             f"{e['t_bonferroni']:.2g} | {e['wilcoxon_bonferroni']:.2g} | "
                             f"{100 * e['b_bip_lower_share']:.0f} % |")
            lines.append("")
    lines.append("MSE by tenth of each demo's duration (mean over demos):")
    lines.append("")
    lines.append("| method | set | " + " | ".join(f"{k}/10" for k in range(1, 11)) + " |")
    lines.append("|---" * 12 + "|")
    for m, e in results["mse_by_tenth"].items():
        for s in ("non_switching", "switching"):
            if s in e:
                lines.append(f"| {m} | {s} | " + " | ".join(f"{v:.4f}" for v in e[s]) + " |")
            if s + "_p_true" in e:
                lines.append(f"| {m} p(true class) | {s} | " +
                             " | ".join(f"{v:.2f}" for v in e[s + "_p_true"]) + " |")
    lines.append("")
    if "lag" in results:
        lines.append("Response lag over the switching demos (Fig. 5): lag of the robot behind "
                     "the person that maximises the summed hand/end-effector height correlation.")
        lines.append("")
        lines.append("| trajectory | best lag (s) | summed correlation (max 2) |")
        lines.append("|---|---|---|")
        for m, e in results["lag"].items():
            lines.append(f"| {m} | {e['lag_s']:.3f} | {e['correlation']:.3f} |")
        lines.append("")
    for key, demos in (("command_speed", "switching"),
                       ("command_speed_non_switching", "non-switching")):
        if key in results:
            lines.append(f"Commanded joint speed over the {demos} demos: per trajectory, the "
                         "largest |dq/dt| as a multiple of the URDF velocity limit (median and "
                         "maximum over demos), and the share of ticks with a joint over its "
                         "limit.")
            lines.append("")
            lines.append(command_speed.markdown(results[key]))
            lines.append("")
    with open(os.path.join(out, "results.md"), "w") as f:
        f.write("\n".join(lines))


def pairs_of(header):
    """(observed hand z column, robot ee_z suffix) pairs by side name, e.g. left_wrist_z with
    ee_z:left_gripper; empty when the dataset has no such columns."""
    ee = [h.split(":", 2)[2] for h in header if h.startswith("truth:ee_z:")]
    out = []
    for side in ("left", "right"):
        hand = [h for h in header if ":" not in h and h.endswith("_z") and side in h
                and "head" not in h]
        tip = [e for e in ee if side in e]
        if hand and tip:
            out.append((hand[0], tip[0]))
    return out


def figures(out, methods):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    traces = sorted(glob.glob(os.path.join(out, "traces", "*.csv")))
    if not traces:
        return None
    lag_result = None
    data = [np.genfromtxt(t, delimiter=",", names=True, deletechars="", dtype=float)
            for t in traces]
    header = list(data[0].dtype.names)
    pairs = pairs_of(header)
    # Fig. 5: lag (robot behind the person, seconds) vs summed correlation.
    if pairs:
        lags = np.arange(-120, 121)  # frames at 120 Hz: -1 s .. +1 s
        fig, ax = plt.subplots(figsize=(6, 3.5))
        lag_result = {}
        for m in ["truth"] + methods:
            if f"{m}:ee_z:{pairs[0][1]}" not in header:
                continue
            curves = []
            for d in data:
                c = []
                for L in lags:
                    total = 0.0
                    for hand, tip in pairs:
                        h, r = d[hand], d[f"{m}:ee_z:{tip}"]
                        if L >= 0:
                            h, r = h[: len(h) - L], r[L:]
                        else:
                            h, r = h[-L:], r[: len(r) + L]
                        total += np.corrcoef(h, r)[0, 1] if h.std() > 0 and r.std() > 0 else 0
                    c.append(total)
                curves.append(c)
            mean = np.nanmean(np.array(curves), axis=0)
            k = int(np.nanargmax(mean))
            label = "demonstrated robot" if m == "truth" else m
            lag_result[label] = {"lag_s": float(lags[k] / 120.0), "correlation": float(mean[k])}
            ax.plot(lags / 120.0, mean, label=f"{label} (max {mean[k]:.2f} at {lags[k]/120:.2f} s)")
        ax.set_xlabel("lag of the robot behind the person (s)")
        ax.set_ylabel("summed correlation")
        ax.set_title(f"Responsiveness over {len(data)} switching demos")
        ax.legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(os.path.join(out, "fig5_lag.png"), dpi=120)
        plt.close(fig)
    # Fig. 6: one switching demo through B-BIP.
    probs = [h for h in header if h.startswith("p:")]
    if "B-BIP" in methods and probs:
        d, name = data[0], os.path.basename(traces[0])
        t = d["t"]
        fig = plt.figure(figsize=(10, 5))
        a1 = fig.add_subplot(2, 2, 1)
        for hand, tip in pairs:
            a1.plot(t, d[hand], label=f"person {hand}")
            a1.plot(t, d[f"B-BIP:ee_z:{tip}"], "--", label=f"robot {tip} (B-BIP)")
        a1.set_ylabel("height (m)")
        a1.legend(fontsize=6)
        a1.set_title(name.replace(".csv", ""), fontsize=8)
        a2 = fig.add_subplot(2, 2, 3, sharex=a1)
        a2.stackplot(t, *[d[p] for p in probs], labels=[p[2:] for p in probs])
        a2.set_ylim(0, 1)
        a2.set_xlabel("t (s)")
        a2.set_ylabel("class probability")
        a2.legend(fontsize=6, loc="upper left")
        lda_path = os.path.join(out, "lda.csv")
        rows = list(csv.reader(open(lda_path)))
        proj = np.array([[float(v) for v in r[2:]] for r in rows[1:] if r[0] == "projection"])
        if proj.shape[1] >= 2:
            obs_names = [r[1] for r in rows[1:] if r[0] == "projection"]
            xbar = np.array([float(v) for v in next(r for r in rows if r[0] == "mean")[2:]])
            Y = np.column_stack([d[n] for n in obs_names])
            Z = (Y - xbar) @ proj
            a3 = fig.add_subplot(1, 2, 2)
            for r in rows[1:]:
                if r[0] == "class_mean":
                    mu = np.array([float(v) for v in r[2:4]])
                    sd = np.array([float(v) for v in next(q for q in rows if q[0] == "class_sd"
                                                          and q[1] == r[1])[2:4]])
                    for k in (1, 2):
                        a3.add_patch(matplotlib.patches.Ellipse(mu, 2 * k * sd[0], 2 * k * sd[1],
                                                                fill=False, alpha=0.6 / k))
                    a3.annotate(r[1], mu, fontsize=7)
            a3.plot(Z[:, 0], Z[:, 1], "k-", lw=1)
            step = max(1, len(Z) // 12)
            for i in range(0, len(Z) - step, step):
                a3.annotate("", Z[i + step, :2], Z[i, :2], arrowprops={"arrowstyle": "->"})
            a3.set_xlabel("LDA z0")
            a3.set_ylabel("LDA z1")
            a3.autoscale()
        fig.tight_layout()
        fig.savefig(os.path.join(out, "fig6_switching.png"), dpi=120)
        plt.close(fig)
    return lag_result


if __name__ == "__main__":
    main()
