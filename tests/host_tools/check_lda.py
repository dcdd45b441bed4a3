#!/usr/bin/python3
"""Cross-check bbip's reduced-rank LDA against scikit-learn's LinearDiscriminantAnalysis.

Usage: check_lda.py DIR
DIR holds (written by tests/host_tools/train_test.cpp):
  frames.csv   label,x0,...   training frames
  priors.csv   one prior per line
  query.csv    x0,...         frames to score
  ours.csv     p0..p{C-1},z0..z{k-1}   bbip's class probabilities and projections of query
Exit 0 when probabilities agree to 1e-6 and projections up to sign per component to 1e-6.
"""
import sys

import numpy as np
from sklearn.discriminant_analysis import LinearDiscriminantAnalysis

d = sys.argv[1]
frames = np.loadtxt(d + "/frames.csv", delimiter=",", ndmin=2)
priors = np.loadtxt(d + "/priors.csv", ndmin=1)
query = np.loadtxt(d + "/query.csv", delimiter=",", ndmin=2)
ours = np.loadtxt(d + "/ours.csv", delimiter=",", ndmin=2)
y, X = frames[:, 0].astype(int), frames[:, 1:]
C = len(priors)
lda = LinearDiscriminantAnalysis(solver="svd", priors=priors).fit(X, y)
p = lda.predict_proba(query)
z = lda.transform(query)
k = z.shape[1]
p_ours, z_ours = ours[:, :C], ours[:, C:C + k]
dp = np.abs(p - p_ours).max()
dz = 0.0
for j in range(k):
    scale = max(1.0, np.abs(z[:, j]).max())
    dz = max(dz, min(np.abs(z[:, j] - z_ours[:, j]).max(), np.abs(z[:, j] + z_ours[:, j]).max()) / scale)
print("sklearn %s: max |p - p_bbip| = %.3g, max projection difference (up to sign, relative) = %.3g, k = %d"
      % (__import__("sklearn").__version__, dp, dz, k))
sys.exit(0 if (dp < 1e-6 and dz < 1e-6 and z_ours.shape[1] == k) else 1)
