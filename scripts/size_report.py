#!/usr/bin/python3
"""Size and stack report of a firmware build: the image's text, data and bss; the model blob in
flash and the controller's state in RAM (their symbols' sizes); and the tick's deepest call path on
the stack, from GCC's call graph with stack use (-fcallgraph-info=su, BBIP_STACK_REPORT: the .ci
files beside the objects), checked against --stack-bound.

  size_report.py --build DIR --image FILE [--tools PREFIX] [--stack-bound BYTES]

PREFIX: the binutils prefix (arm-none-eabi-, aarch64-linux-gnu-; empty for the host's).
Functions the graph has no frame for (the C library's, a shared libccd's) are listed: their frames
are not in the total. Indirect calls (libccd's support-function callbacks) count as a call to the
deepest of the functions the firmware passes as callbacks.
"""
import argparse
import glob
import os
import re
import subprocess
import sys

ROOT = r"^_ZN4bbip2fw10ControllerI.*E4tickEPKfP"  # Controller<Shape, float>::tick
CALLBACKS = r"gjk_capsule_(support|center)"     # what libccd calls back (collision.hpp)


def demangle(names):
    out = subprocess.run(["c++filt"], input="\n".join(names), capture_output=True, text=True,
                         check=True).stdout.splitlines()
    return dict(zip(names, out))


def read_graph(build):
    frames, edges, where = {}, {}, {}
    for ci in glob.glob(os.path.join(build, "**", "*.ci"), recursive=True):
        text = open(ci, errors="replace").read()
        for m in re.finditer(r'node: \{ title: "([^"]*)" label: "([^"]*)"', text):
            title, label = m.group(1), m.group(2)
            name = title.split(":")[-1]
            s = re.search(r"\\n(\d+) bytes \(([a-z,]+)\)", label)
            if s:
                frames[name] = max(frames.get(name, 0), int(s.group(1)))
                where[name] = s.group(2)
        for m in re.finditer(r'edge: \{ sourcename: "([^"]*)" targetname: "([^"]*)"', text):
            src, dst = m.group(1).split(":")[-1], m.group(2).split(":")[-1]
            edges.setdefault(src, set()).add(dst)
    return frames, edges, where


def deepest(root, frames, edges):
    memo, on_path = {}, set()
    callbacks = [n for n in frames if re.search(CALLBACKS, n)]

    def go(n):
        if n in memo:
            return memo[n]
        if n in on_path:
            sys.exit(f"size_report.py: recursion through {n}: no static stack bound")
        on_path.add(n)
        best, path = 0, []
        targets = set(edges.get(n, ()))
        if "__indirect_call" in targets:
            targets.discard("__indirect_call")
            targets.update(callbacks)
        for t in targets:
            d, p = go(t)
            if d > best or not path:
                best, path = d, p
        on_path.discard(n)
        memo[n] = (frames.get(n, 0) + best, [n] + path)
        return memo[n]

    return go(root)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", required=True)
    ap.add_argument("--image", required=True)
    ap.add_argument("--tools", default="")
    ap.add_argument("--stack-bound", type=int)
    a = ap.parse_args()

    size = subprocess.run([a.tools + "size", a.image], capture_output=True, text=True,
                          check=True).stdout.splitlines()[1].split()
    text, data, bss = int(size[0]), int(size[1]), int(size[2])
    nm = subprocess.run([a.tools + "nm", "-S", "-C", a.image], capture_output=True, text=True,
                        check=True).stdout.splitlines()

    def symbol(pattern):
        for line in nm:
            parts = line.split(None, 3)
            if len(parts) == 4 and re.search(pattern, parts[3]):
                return int(parts[1], 16)
        return 0

    blob = symbol(r"^bbip::model::hug_default::kBlob$")
    state = symbol(r"g_controller$")
    print(f"{os.path.basename(a.image)}: text {text:,d} B, data {data:,d} B, bss {bss:,d} B")
    print(f"  in flash: text + data {text + data:,d} B, of it the model blob {blob:,d} B")
    print(f"  in RAM: data + bss {data + bss:,d} B, of it the controller's state {state:,d} B")
    frames, edges, where = read_graph(a.build)
    roots = [n for n in frames if re.search(ROOT, n)]
    if not roots:
        print("  stack: no call graph (configure with -DBBIP_STACK_REPORT=ON)")
        return 0 if a.stack_bound is None else 1
    depth, path = max(deepest(r, frames, edges) for r in roots)
    entries = [n for n in frames if n in ("Reset_Handler", "main")]
    whole = max((deepest(e, frames, edges) for e in entries), default=None)
    names = demangle(path)
    dynamic = [n for n in path if where.get(n, "static") != "static"]
    print(f"  stack: the tick's deepest path {depth:,d} B"
          + (f" (bound {a.stack_bound:,d} B)" if a.stack_bound else ""))
    for n in path:
        short = re.sub(r"\(.*", "", names[n])[:100]
        print(f"    {frames.get(n, 0):6d} B  {short}" + ("" if n in frames else "  (no frame info)"))
    reach, todo = set(), list(roots)
    while todo:
        n = todo.pop()
        if n in reach:
            continue
        reach.add(n)
        todo.extend(edges.get(n, ()))
    missing = sorted(n for n in reach if n not in frames and n != "__indirect_call")
    if missing:
        print("  reached from the tick without frame information (not in the total): "
              + ", ".join(missing))
    if whole:
        print(f"  stack from the program's entry ({whole[1][0]}), start-up and init included: "
              f"{whole[0]:,d} B, through " + re.sub(r"\(.*", "", demangle(whole[1][1:2] or
                                                                   whole[1][:1])[(whole[1][1:2] or
                                                                                  whole[1][:1])[0]])[:80])
    if dynamic:
        print("  frames of dynamic size on the path: " + ", ".join(dynamic))
        return 1
    if a.stack_bound is not None and depth > a.stack_bound:
        print(f"FAIL: the tick's stack {depth:,d} B is above the bound {a.stack_bound:,d} B")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
