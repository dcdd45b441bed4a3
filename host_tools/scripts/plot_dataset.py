#!/usr/bin/python3
"""Figure and separability check for a bbip dataset (docs/dataset.md).

Usage: plot_dataset.py --data DIR --out FIGURE.png [--separability [--history]]

The figure: per-class mean +- sd over normalised phase of both wrist heights, the head's
lateral position and two joints per arm, and one switching demo. --separability also prints
how well the class can be told from one observed frame at each phase: a linear discriminant
(scikit-learn) trained on the frames of half the people and scored on the other half.
--history adds what more than one frame can tell: the same split, every 6th frame, with a linear
and a quadratic discriminant (QDA, reg_param 0.1) on standardised features: the frame; the frame
and its slope (y_t - y_{t-5}, the filter's look-ahead span); and those with the frames 0.25 s and
0.5 s earlier (y_{t-30}, y_{t-60}); their accuracy and their mean probability of the true class
(comparable with a filter's class probabilities, though these classifiers are told the tenth).
Needs Debian's python3-numpy, python3-matplotlib (and python3-sklearn for --separability).
"""
import argparse
import csv
import glob
import os
import sys

import numpy as np

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def load(path):
    with open(path) as f:
        header = next(csv.reader(f))
    return header, np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)


def resample(values, n=100):
    x = np.linspace(0.0, 1.0, len(values))
    xs = np.linspace(0.0, 1.0, n)
    return np.stack([np.interp(xs, x, values[:, k]) for k in range(values.shape[1])], axis=1)


def classes(root):
    return sorted(d for d in os.listdir(root)
                  if os.path.isdir(os.path.join(root, d)) and d != "switching")


def held_out_split(root, observed, features, step=1):
    """Per phase tenth: (train X, train y, test X, test y), odd-numbered people train, even test."""
    bins = np.linspace(0, 1, 11)
    rows = {b: ([], [], [], []) for b in range(10)}
    for ci, c in enumerate(classes(root)):
        for f in sorted(glob.glob(os.path.join(root, c, "*.csv"))):
            header, v = load(f)
            person = os.path.basename(f).split("_")[0]
            test = int(person.lstrip("ps")) % 2 == 0
            x = features(v[:, [header.index(o) for o in observed]])
            phase = np.linspace(0, 1, len(v))
            for b in range(10):
                sel = (phase >= bins[b]) & (phase < bins[b + 1] if b < 9 else phase <= 1)
                sel[np.arange(len(v)) % step != 0] = False
                rows[b][2 if test else 0].append(x[sel])
                rows[b][3 if test else 1].append(np.full(int(sel.sum()), ci))
    return bins, [tuple(np.concatenate(r) for r in rows[b]) for b in range(10)]


def lagged(y, k):
    """y_{t-k} for every t (the first frame before the start)."""
    return y[np.maximum(np.arange(len(y)) - k, 0)]


def separability(root, observed):
    from sklearn.discriminant_analysis import LinearDiscriminantAnalysis
    bins, rows = held_out_split(root, observed, lambda y: y)
    print("phase bin   LDA accuracy on held-out people (one frame, chance = %.2f)"
          % (1.0 / len(classes(root))))
    for b, (xtr, ytr, xte, yte) in enumerate(rows):
        acc = LinearDiscriminantAnalysis().fit(xtr, ytr).score(xte, yte)
        print("  %.1f-%.1f     %.3f" % (bins[b], bins[b + 1], acc))


def history_separability(root, observed):
    import warnings
    from sklearn.discriminant_analysis import (LinearDiscriminantAnalysis,
                                               QuadraticDiscriminantAnalysis)
    # The slope and the lagged frames are collinear with the frame early in a hug (nothing moves
    # yet); reg_param keeps QDA's covariances invertible, so sklearn's warning says nothing here.
    warnings.filterwarnings("ignore", "Variables are collinear")
    def with_slope(y):
        return np.hstack([y, y - lagged(y, 5)])

    variants = [
        ("frame", lambda y: y),
        ("+slope", with_slope),
        ("+0.25,0.5s", lambda y: np.hstack([with_slope(y), lagged(y, 30), lagged(y, 60)])),
    ]
    acc, ptrue = {}, {}
    for name, feat in variants:
        bins, rows = held_out_split(root, observed, feat, step=6)
        for b, (xtr, ytr, xte, yte) in enumerate(rows):
            m, sd = xtr.mean(0), xtr.std(0) + 1e-9
            ztr, zte = (xtr - m) / sd, (xte - m) / sd
            for kind, clf in (("LDA", LinearDiscriminantAnalysis()),
                              ("QDA", QuadraticDiscriminantAnalysis(reg_param=0.1))):
                proba = clf.fit(ztr, ytr).predict_proba(zte)
                acc[(name, kind, b)] = clf.score(zte, yte)
                ptrue[(name, kind, b)] = proba[np.arange(len(yte)), yte.astype(int)].mean()
    cols = [(n, k) for n, _ in variants for k in ("LDA", "QDA")]
    for title, table in (("accuracy", acc), ("mean probability of the true class", ptrue)):
        print("phase bin   %s on held-out people, every 6th frame: " % title +
              "  ".join("%s %s" % c for c in cols))
        for b in range(10):
            print("  %.1f-%.1f     " % (bins[b], bins[b + 1]) +
                  "  ".join("%.3f" % table[(n, k, b)] for n, k in cols))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--data", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--separability", action="store_true")
    ap.add_argument("--history", action="store_true",
                    help="with --separability: also frames with their slope and history")
    args = ap.parse_args()

    cls = classes(args.data)
    if not cls:
        sys.exit("no class folders in %s" % args.data)
    panels = [("left_wrist_z", "person's left wrist z [m]"),
              ("right_wrist_z", "person's right wrist z [m]"),
              ("head_y", "head y [m]"),
              ("left_s1", "robot left_s1 [rad]"),
              ("left_e0", "robot left_e0 [rad]"),
              ("right_s1", "robot right_s1 [rad]")]
    fig, axes = plt.subplots(3, 3, figsize=(13, 10))
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    phase = np.linspace(0, 1, 100)
    for ci, c in enumerate(cls):
        demos = []
        for f in sorted(glob.glob(os.path.join(args.data, c, "*.csv"))):
            header, v = load(f)
            demos.append(resample(v))
        stack = np.stack(demos)
        for pi, (col, label) in enumerate(panels):
            ax = axes.flat[pi]
            k = header.index(col)
            m, s = stack[:, :, k].mean(0), stack[:, :, k].std(0)
            ax.plot(phase, m, color=colors[ci], label="%s (%d)" % (c, len(demos)))
            ax.fill_between(phase, m - s, m + s, color=colors[ci], alpha=0.25)
            ax.set_title(label)
            ax.set_xlabel("normalised time")
    axes.flat[0].legend(fontsize=8)

    sw = sorted(glob.glob(os.path.join(args.data, "switching", "*", "*.csv")))
    if sw:
        header, v = load(sw[0])
        t = v[:, 0]
        title = os.path.relpath(sw[0], args.data)
        for ax, cols in zip(axes.flat[6:], [("left_wrist_z", "right_wrist_z"),
                                            ("left_s1", "right_s1"), ("head_y",)]):
            for col in cols:
                ax.plot(t, v[:, header.index(col)], label=col)
            ax.set_title("switching: " + title, fontsize=8)
            ax.set_xlabel("t [s]")
            ax.legend(fontsize=8)
    else:
        for ax in axes.flat[6:]:
            ax.axis("off")
    fig.tight_layout()
    fig.savefig(args.out, dpi=80)
    print("wrote", args.out)
    if args.separability:
        observed = [h for h in header if h.startswith(("head_", "left_wrist", "right_wrist"))]
        separability(args.data, observed)
        if args.history:
            history_separability(args.data, observed)


if __name__ == "__main__":
    main()
