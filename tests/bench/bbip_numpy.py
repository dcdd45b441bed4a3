#!/usr/bin/python3
"""The reference anchor of the tick benchmark (docs/performance.md): one B-BIP update tick at the
paper's scale (3 classes of 146, 147 and 146 members, 9 observed and 14 controlled DoFs, 9 basis
functions: state 209), vectorised in numpy (float32) on one thread, timed tick by tick. The
same work as the firmware's tick (firmware/include/bbip/fw/): predict, basis values, predicted
observations, innovation Cholesky per class, the prior predictive evidence with the look-ahead
and three blend levels per class pair, the smoothed posterior, the blended EnKF update and the
output blend. Not the same bits (numpy's sums run in their own order); the time is the point.

  bbip_numpy.py [--ticks N] [--json]
"""
import argparse
import json
import os
import sys
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # one core, as the firmware runs
os.environ.setdefault("OMP_NUM_THREADS", "1")
import numpy as np  # noqa: E402

C, DO, DC, NB = 3, 9, 14, 9
MEMBERS = (146, 147, 146)
NS = 2 + (DO + DC) * NB
F = np.float32


class Model:
    def __init__(self, rng):
        self.centres = np.linspace(0, 1, NB, dtype=F)
        self.inv2w = F(1 / (2 * 0.01))
        self.prior = [rng.normal(0, 0.3, (n, NS)).astype(F) for n in MEMBERS]
        for p in self.prior:
            p[:, 0] = rng.uniform(0, 0.05, len(p))
            p[:, 1] = rng.uniform(0.004, 0.008, len(p))
        a = rng.normal(0, 0.01, (DO, DO)).astype(F)
        self.R = (a @ a.T + 1e-4 * np.eye(DO)).astype(F)
        self.Lr = np.linalg.cholesky(self.R).astype(F)
        self.N = self.R.copy()
        self.vmax = F(0.02)
        self.q = F(1e-6)


def basis(m, phase):
    d = phase[:, None] - m.centres[None, :]
    return np.exp(-(d * d) * m.inv2w)


def loglik(mean, cov, e):
    L = np.linalg.cholesky(cov)
    u = np.linalg.solve(L, e - mean)
    return -0.5 * float(u @ u) - float(np.log(np.diag(L)).sum())


def tick(m, X, prob, recent, y, rng, levels=3, ahead=24.0, frames=6, tau=5.0):
    # Predict: every member, process noise on the phase velocity.
    for x in X:
        z = np.sqrt(m.q) * rng.standard_normal(len(x)).astype(F)
        x[:, 0] = np.clip(x[:, 0] + x[:, 1] + F(0.5) * z, 0, 1)
        x[:, 1] += z
    recent[:-1] = recent[1:]
    recent[-1] = y
    w = np.arange(frames, dtype=F) - F((frames - 1) / 2)
    w /= (w * w).sum()
    e = y + F(ahead) * (w @ recent)
    gain = F(ahead / (frames - 1))
    H, S, means, covs = [], [], [], []
    for c, x in enumerate(X):
        phi = basis(m, x[:, 0])
        h = np.einsum("nb,nob->no", phi, x[:, 2:2 + DO * NB].reshape(-1, DO, NB))
        ha = h - h.mean(0)
        S.append(np.linalg.cholesky(ha.T @ ha / F(len(x) - 1) + m.R))
        H.append((h, ha))
        # The prior predictive: each member's training demo at its phase, extrapolated.
        past = basis(m, np.clip(x[:, 0] - F(frames - 1) * x[:, 1], 0, 1))
        pa = (1 + gain) * phi - gain * past
        d = np.einsum("nb,nob->no", pa, m.prior[c][:, 2:2 + DO * NB].reshape(-1, DO, NB))
        means.append(d.mean(0))
        dd = d - means[-1]
        covs.append(dd.T @ dd / F(len(x) - 1))
    lg, share = [], []
    for c in range(C):
        lg.append(np.log(0.5 / C) + loglik(means[c], covs[c] + m.N, e))
        share.append({c: 1.0})
    for a in range(C):
        for b in range(a + 1, C):
            for lv in range(1, levels + 1):
                al = lv / (levels + 1)
                mu = (1 - al) * means[a] + al * means[b]
                cv = (1 - al) ** 2 * covs[a] + al ** 2 * covs[b] + m.N
                lg.append(np.log(0.5 / 3 / levels) + loglik(mu, cv, e))
                share.append({a: 1 - al, b: al})
    lg = np.array(lg)
    ex = np.exp(lg - lg.max())
    post = np.zeros(C)
    for h, s in enumerate(share):
        for c, f in s.items():
            post[c] += ex[h] * f
    prob += (1 - np.exp(-1 / tau)) * (post / ex.sum() - prob)
    # The blended EnKF update of each class.
    for c, x in enumerate(X):
        h, ha = H[c]
        n = len(x)
        dx = x - x.mean(0)
        P = ha.T @ dx / F(n - 1)
        v = y + rng.standard_normal((n, DO)).astype(F) @ m.Lr.T - h
        g = np.linalg.solve(S[c].T, np.linalg.solve(S[c], v.T)).T * F(prob[c])
        x += g @ P
        x[:, 0] = np.clip(x[:, 0], 0, 1)
        x[:, 1] = np.clip(x[:, 1], 0, m.vmax)
    # The output blend.
    out = np.zeros(DC, dtype=F)
    for c, x in enumerate(X):
        ph = x[:, 0].mean() + x[:, 1].mean() * F(6)
        phi = basis(m, np.array([min(max(ph, 0), 1)], dtype=F))[0]
        wm = x[:, 2 + DO * NB:].mean(0).reshape(DC, NB)
        out += F(prob[c]) * (wm @ phi)
        np.sqrt(((x[:, 0] - x[:, 0].mean()) ** 2).sum() / (len(x) - 1))
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--ticks", type=int, default=2000)
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args()
    rng = np.random.default_rng(1)
    m = Model(rng)
    X = [p.copy() for p in m.prior]
    prob = np.full(C, 1 / C)
    recent = np.zeros((6, DO), dtype=F)
    us = []
    for t in range(a.ticks):
        y = np.array([0.7, 0, 0.85, 0.55, -0.2, 0.1 + 0.4 * (t % 480) / 480, 0.55, 0.2, 0.3],
                     dtype=F)
        t0 = time.perf_counter()
        out = tick(m, X, prob, recent, y, rng)
        us.append((time.perf_counter() - t0) * 1e6)
        if not np.all(np.isfinite(out)):
            sys.exit("bbip_numpy.py: non-finite output")
        if (t + 1) % 480 == 0:
            X = [p.copy() for p in m.prior]
            prob[:] = 1 / C
    us.sort()
    res = {"p50_us": us[len(us) // 2], "p99_us": us[min(len(us) - 1, len(us) * 99 // 100)],
           "ticks": len(us), "numpy": np.__version__}
    print(json.dumps(res) if a.json else
          f"numpy B-BIP tick, paper scale: median {res['p50_us']:.0f} us, p99 {res['p99_us']:.0f} us "
          f"over {len(us)} ticks (numpy {np.__version__}, one thread)")


if __name__ == "__main__":
    main()
