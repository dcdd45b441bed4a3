#!/usr/bin/python3
"""The LSTM baseline of the paper's Table II, trained and run by `bbip eval`.

Architecture (paper, Section IV-B): an LSTM with 28 hidden units over the observed DoFs, a dropout
layer (rate 0.2), batch normalisation, a fully connected layer of 28 units (ReLU; the paper does
not name the activation) and a fully connected output layer, one unit per controlled DoF. The
network reads the observed frames of a demo from its start and predicts the controlled DoFs at
every frame (causal: the prediction at frame k sees frames 0..k only).

Training: every training demo as one sequence (mini-batches of 32, packed, no padding in the loss
or the batch statistics), inputs and outputs standardised with the training mean and standard
deviation, Adam (learning rate 5e-3), mean-squared error, a fixed number of epochs, one CPU
thread, seeded and with deterministic algorithms: the same seed gives the same predictions.

Usage (bbip eval writes the lists):
  lstm_baseline.py --train train.txt --test test.txt --observed a,b --controlled c,d \
      --epochs 40 --seed 1
train.txt: one demo CSV per line; test.txt: "<demo.csv>\t<predictions.csv>" per line.
"""
import argparse
import sys
import time

import numpy as np
import torch
from torch import nn
from torch.nn.utils.rnn import pack_sequence, pad_packed_sequence


def read_demo(path, observed, controlled):
    with open(path) as f:
        header = f.readline().strip().split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    col = {n: i for i, n in enumerate(header)}
    missing = [n for n in observed + controlled if n not in col]
    if missing:
        sys.exit(f"{path}: missing columns {missing}")
    return (data[:, [col[n] for n in observed]], data[:, [col[n] for n in controlled]])


class HugLstm(nn.Module):
    def __init__(self, n_in, n_out, hidden=28):
        super().__init__()
        self.lstm = nn.LSTM(n_in, hidden, batch_first=True)
        self.dropout = nn.Dropout(0.2)
        self.norm = nn.BatchNorm1d(hidden)
        self.dense = nn.Linear(hidden, hidden)
        self.out = nn.Linear(hidden, n_out)

    def forward(self, packed):
        h, lengths = pad_packed_sequence(self.lstm(packed)[0], batch_first=True)
        valid = torch.cat([h[i, : int(n)] for i, n in enumerate(lengths)])  # frames, hidden
        return self.out(torch.relu(self.dense(self.norm(self.dropout(valid))))), lengths


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--train", required=True)
    ap.add_argument("--test", required=True)
    ap.add_argument("--observed", required=True)
    ap.add_argument("--controlled", required=True)
    ap.add_argument("--epochs", type=int, default=40)
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args()
    observed, controlled = a.observed.split(","), a.controlled.split(",")
    torch.manual_seed(a.seed)
    np.random.seed(a.seed)
    torch.set_num_threads(1)
    torch.use_deterministic_algorithms(True)

    train = [read_demo(p.strip(), observed, controlled) for p in open(a.train) if p.strip()]
    xs = np.concatenate([x for x, _ in train])
    ys = np.concatenate([y for _, y in train])
    xm, xsd = xs.mean(0), xs.std(0) + 1e-9
    ym, ysd = ys.mean(0), ys.std(0) + 1e-9
    seqs = [(torch.tensor((x - xm) / xsd, dtype=torch.float32),
             torch.tensor((y - ym) / ysd, dtype=torch.float32)) for x, y in train]

    net = HugLstm(len(observed), len(controlled))
    opt = torch.optim.Adam(net.parameters(), lr=5e-3)
    rng = np.random.default_rng(a.seed)
    t0 = time.time()
    for epoch in range(a.epochs):
        net.train()
        order = rng.permutation(len(seqs))
        total, frames = 0.0, 0
        for b in range(0, len(order), 32):
            batch = sorted((seqs[i] for i in order[b:b + 32]), key=lambda s: -len(s[0]))
            packed = pack_sequence([s[0] for s in batch])
            target = torch.cat([s[1] for s in batch])
            pred, _ = net(packed)
            loss = ((pred - target) ** 2).mean()
            opt.zero_grad()
            loss.backward()
            opt.step()
            total += float(loss) * len(target)
            frames += len(target)
        if epoch == 0 or (epoch + 1) % 10 == 0 or epoch + 1 == a.epochs:
            print(f"  LSTM  epoch {epoch + 1}/{a.epochs}: training MSE {total / frames:.4f} "
                  f"(standardised), {time.time() - t0:.0f} s", flush=True)

    net.eval()
    with torch.no_grad():
        for line in open(a.test):
            if not line.strip():
                continue
            src, dst = line.rstrip("\n").split("\t")
            x, _ = read_demo(src, observed, controlled)
            t = np.loadtxt(src, delimiter=",", skiprows=1, ndmin=2)[:, 0]
            packed = pack_sequence([torch.tensor((x - xm) / xsd, dtype=torch.float32)])
            pred, _ = net(packed)
            y = pred.numpy().astype(np.float64) * ysd + ym
            np.savetxt(dst, np.column_stack([t, y]), delimiter=",", fmt="%.7f",
                       header=",".join(["t"] + controlled), comments="")


if __name__ == "__main__":
    main()
