#!/usr/bin/python3
"""Regenerates the numbers that the README and docs/ quote and checks that they still quote them.

    scripts/doc_numbers.py [--build build/release] [--work DIR] [--eval]

Every number checked here is measured by the command named beside it in the docs; this script
runs those commands and compares. The cheap ones (about 30 s: the main job, the golden replays,
the float/double and KDL tests, callgrind's instruction count) run by default and in the ctest
`honesty.doc_numbers`. --eval adds the B-BIP and BIP rows of the evaluation on the default
dataset (`bbip eval --methods B-BIP,BIP`, about 2 minutes): the switching means, their ratio and
its bootstrap interval. The LSTM and ProMP numbers, the seed studies and the timings are not
regenerated: each is quoted with its command, machine and date in docs/.

Also checked: the README's printout of the main job (`## What the main job prints`) is what
scripts/setup.sh and scripts/main_job.sh print, line for line, where '...' stands for any lines and a line ending in ' ...' for any line that
begins so,
durations ('in 0.35 s') may differ, and <repo> is the repository's folder. Exit 0 when every quote matches, 1 otherwise.
"""
import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "host_tools", "scripts"))
GOLDEN = os.path.join(ROOT, "tests", "golden", "left_high_to_right_high_s01_d01.csv")
DEFAULT_BLOB = os.path.join(ROOT, "codegen", "models", "hug_default.blob")
DURATION = re.compile(r"\bin \d+(\.\d+)? s\b")


def run(cmd, cwd=None):
    r = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"doc_numbers: {' '.join(cmd)} failed ({r.returncode}):\n{r.stdout}{r.stderr}")
    return r.stdout + r.stderr


def grab(pattern, text, what):
    m = re.search(pattern, text)
    if not m:
        sys.exit(f"doc_numbers: no {what} ('{pattern}') in the output:\n{text}")
    return m.groups() if len(m.groups()) > 1 else m.group(1)


def sig(v, digits):
    """v to `digits` significant digits as the docs write it: 3.12e-6, 6.8e-16, 0.0079."""
    s = f"{float(v):.{digits}g}"
    return re.sub(r"e([+-])0*(\d)", lambda m: "e" + ("-" if m.group(1) == "-" else "") + m.group(2), s)


def check_printout(readme, output):
    """The README's main-job block against the real output: '...' is any run of lines, and
    durations are masked."""
    block = re.search(r"## What the main job prints\s*```\n(.*?)```", readme, re.S)
    if not block:
        return ["README: no '## What the main job prints' block"]
    want = [l for l in block.group(1).splitlines() if not l.startswith("$ ")]
    have = output.replace(ROOT, "<repo>").splitlines()
    def mask(line):
        return DURATION.sub("in <t> s", line.rstrip())

    def same(h, w):  # a line shown cut short ends in ' ...'
        h, w = mask(h), mask(w)
        return h.startswith(w[:-4]) if w.endswith(" ...") else h == w

    errors, i, gap = [], 0, False
    for w in want:
        if w.strip() == "...":
            gap = True
            continue
        j = i
        while gap and j < len(have) and not same(have[j], w):
            j += 1
        if j >= len(have) or not same(have[j], w):
            errors.append(f"README printout: '{w}' is not what the main job prints there "
                          f"(next line printed: '{have[i] if i < len(have) else '<end>'}')")
            break
        i, gap = j + 1, False
    return errors


class Claims:
    def __init__(self):
        self.errors, self.ok = [], 0

    def quote(self, doc, pattern, want, tolerance=None):
        """`pattern` (one group per value) must find the doc's quote; each value must equal
        `want` (a string or a tuple of strings), or lie within `tolerance` (relative) of it."""
        # Whitespace runs count as one space, so rewrapping a paragraph changes nothing.
        text = re.sub(r"\s+", " ", open(os.path.join(ROOT, doc)).read())
        m = re.search(pattern, text)
        wants = want if isinstance(want, tuple) else (want,)
        if not m:
            self.errors.append(f"{doc}: no quote matching '{pattern}' (measured {wants})")
            return
        for got, w in zip(m.groups(), wants):
            if tolerance is None:
                good = got == w
            else:
                g, x = float(got.replace(",", "")), float(w)
                good = abs(g - x) <= tolerance * abs(x)
            if good:
                self.ok += 1
            else:
                self.errors.append(f"{doc}: quotes {got} where the command now gives {w} "
                                   f"('{pattern}')")


def instructions_per_tick(bin_dir, work, toggle="one_tick*"):
    """Callgrind's count inside the flash image's controller tick (tick_count: the default model,
    exact sizes) for 240 and 60 frames of the golden demo, per tick of the difference (the first
    ticks, before the look-ahead has its frames, cancel). `toggle` names what is counted: the
    whole tick, or its safety gate step ('*SafetyGate*step*')."""
    if shutil.which("valgrind") is None:
        sys.exit("doc_numbers: valgrind is not installed (scripts/setup.sh installs it)")
    rows = open(GOLDEN).read().splitlines(keepends=True)
    counts = {}
    for n in (240, 60):
        demo = os.path.join(work, f"g{n}.csv")
        with open(demo, "w") as f:
            f.writelines(rows[:n + 1])
        out = run(["valgrind", "--tool=callgrind", f"--callgrind-out-file={work}/cg{n}{len(toggle)}.out",
                   f"--toggle-collect={toggle}", os.path.join(bin_dir, "tick_count"), demo])
        counts[n] = int(grab(r"Collected : (\d+)", out, "callgrind total"))
    return (counts[240] - counts[60]) / 180.0


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--build", default=os.path.join(ROOT, "build", "release"))
    ap.add_argument("--work", help="scratch folder (default: a new temporary one, removed)")
    ap.add_argument("--eval", action="store_true", help="also the B-BIP/BIP evaluation rows")
    a = ap.parse_args()
    bin_dir = os.path.join(os.path.abspath(a.build), "bin")
    bbip = os.path.join(bin_dir, "bbip")
    work = os.path.abspath(a.work) if a.work else tempfile.mkdtemp(prefix="bbip_doc_numbers_")
    os.makedirs(work, exist_ok=True)
    readme = open(os.path.join(ROOT, "README.md")).read()
    c = Claims()

    # The main job, in the folder layout the README shows (out/...).
    job = run([os.path.join(ROOT, "scripts", "setup.sh")])
    job += run([os.path.join(ROOT, "scripts", "main_job.sh"), bbip, "out"], cwd=work)
    c.errors += check_printout(readme, job)
    glitches = int(grab(r"marker glitches injected: (\d+)", job, "glitch count"))
    demos = int(grab(r"(\d+) demos read in", job, "demo count"))
    dropped = int(grab(r"dropped (\d+) \(", job, "dropped count"))
    c.quote("docs/training.md",
            r"all\s+(\d+) injected glitches are dropped \([^)]*\) and (\d+) of the (\d+) natural demos",
            (str(glitches), str(dropped - glitches), str(demos - glitches)))
    mse = re.findall(r"faults\), MSE ([0-9.]+) rad\^2", job)
    c.quote("README.md", r"On this hug B-BIP's error is ([0-9.]+) rad² and plain BIP's ([0-9.]+)\.",
            tuple(f"{float(v):.4f}" for v in mse[:2]))
    gated = re.findall(r"; command MSE ([0-9.]+) rad\^2", job)
    c.quote("README.md", r"within every joint limit, are at ([0-9.]+) and ([0-9.]+)\.",
            tuple(f"{float(v):.4f}" for v in gated[:2]))

    # The golden replays (the committed model and demo) with the default and the older evidences.
    golden = []
    for opts in ([], ["--evidence-lookahead", "0", "--class-smoothing", "0"],
                 ["--evidence-lookahead", "0", "--class-smoothing", "0", "--class-blends", "0"]):
        out = run([bbip, "replay", "--model", DEFAULT_BLOB, "--demo", GOLDEN, "--out", os.devnull]
                  + opts)
        golden.append(grab(r"MSE ([0-9.]+) rad\^2", out, "golden MSE"))
    c.quote("docs/runtime.md", r"switching demo and default model \(MSE ([0-9.]+) rad²; ([0-9.]+) "
            r"with the frame alone, ([0-9.]+) with\s+the pure classes\)", tuple(golden))

    # Float against double, and the FK against KDL.
    out = run([os.path.join(bin_dir, "filter_test"), "--gtest_filter=*DoublePrecision*"])
    ctl, prob, phase = grab(r"float vs double over \d+ ticks: controlled (\S+) rad, class "
                            r"probability (\S+), phase (\S+)", out, "float vs double")
    c.quote("docs/runtime.md", r"controlled DoFs (\S+) rad, phase (\S+), class probability "
            r"([0-9.e-]+)", (sig(ctl, 3), sig(phase, 2), sig(prob, 2)))
    out = run([os.path.join(bin_dir, "kinematics_test"), "--gtest_filter=*Kdl*"])
    worst = max(float(v) for v in re.findall(r"position (\S+) m", out))
    c.quote("docs/training.md", r"worst position\s+error (\S+) m over\s+2000 random",
            sig(worst, 2))

    # Instructions per tick of the default model.
    ipt = instructions_per_tick(bin_dir, work)
    # The count varies by a few instructions per tick with the machine (glibc picks its memcpy
    # by CPU): 0.5 % is far above that and far below any change of the code's work.
    c.quote("docs/runtime.md", r"instructions per tick, default model \| ([0-9,]+):",
            str(ipt), tolerance=0.005)
    gate = instructions_per_tick(bin_dir, work, "*SafetyGate*step*")
    c.quote("docs/safety.md", r"the gate's step costs ([0-9,]+) instructions per tick",
            str(gate), tolerance=0.005)

    if a.eval:
        ev = os.path.join(work, "eval")
        run([bbip, "eval", "--data", os.path.join(work, "out", "hug_default"), "--out", ev,
             "--methods", "B-BIP,BIP", "--no-figures"])
        r = json.load(open(os.path.join(ev, "results.json")))
        rows = {m: tuple(f"{r['methods'][m][s]['mse']:.5f}" for s in ("non_switching", "switching"))
               for m in ("B-BIP", "BIP")}
        e = r["significance"]["switching"]["b_bip_over_bip"]
        lo, hi = e["bootstrap_ci95"]
        c.quote("README.md", r"\| B-BIP \| \**([0-9.]+) ± [0-9.]+\** \| \**([0-9.]+) ±", rows["B-BIP"])
        c.quote("README.md", r"\| BIP \| \**([0-9.]+) ± [0-9.]+\** \| \**([0-9.]+) ±", rows["BIP"])
        c.quote("README.md", r"at ([0-9.]+) × BIP's error", f"{e['ratio']:.3f}")
        c.quote("README.md", r"bootstrap 95 % interval ([0-9.]+)–([0-9.]+)\)",
                (f"{lo:.3f}", f"{hi:.3f}"))
        c.quote("docs/results.md", r"puts the ratio's 95 % interval at ([0-9.]+)–([0-9.]+);\s+"
                r"(\d+) % of the draws", (f"{lo:.3f}", f"{hi:.3f}",
                                          f"{100 * e['share_at_or_below_half']:.0f}"))

    for err in c.errors:
        print(f"doc_numbers: STALE: {err}")
    print(f"doc_numbers: {c.ok} quoted numbers match, {len(c.errors)} do not")
    if not a.work and not c.errors:
        shutil.rmtree(work, ignore_errors=True)
    elif not a.work:
        print(f"doc_numbers: the commands' files are kept in {work}")
    sys.exit(1 if c.errors else 0)


if __name__ == "__main__":
    main()
