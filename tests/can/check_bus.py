#!/usr/bin/python3
"""Checks a candump -L log of the robot bus against the board application's promises.

Every frame is decoded with the DBC (python3-can reads the log, python3-canmatrix the DBC); a
frame the DBC does not describe fails the check. Then, by scenario:
  hug           SYNC at the model's rate within 1 %, 14 RPDOs per SYNC, and every target position
                of the hug equal to the gated command `bbip replay` computes for the observations
                the firmware used (rebuilt from the log), in drive counts;
  estop         the RPDOs of the first tick after the e-stop frame are all quick stop;
  mocap_loss    hold on the first tick past the mocap timeout, the arms at rest, hugging
                again on the first sample after the gap;
  heartbeat     fault on the first tick past the heartbeat timeout of the silent drive, quick
                stop to every drive from that tick;
  back_pressure frames refused (the firmware's summary), every target that went out within the
                joints' speed limit for the ticks since that drive's last target, no crash;
  bus_off       fault on the bus-off error frame, start-up again after the restart.
Prints what it measured; exit 1 when a check fails.
  check_bus.py SCENARIO LOG --dbc DBC [--bbip BIN --model BLOB --work DIR] [--firmware-log F]
"""
import argparse
import math
import re
import subprocess
import sys
import warnings

warnings.filterwarnings("ignore")
import can  # noqa: E402  (python3-can)
import canmatrix  # noqa: E402  (python3-canmatrix)
import canmatrix.formats  # noqa: E402
import numpy as np  # noqa: E402

TICK_HZ = 120.0
SYNC, ESTOP, STATUS, TICK = 0x080, 0x001, 0x101, 0x102
QUICK_STOP, ENABLE_OPERATION = 0x0002, 0x000F
HUGGING, HOLD, FAULT, WAITING, READY = 3, 4, 6, 1, 2
FLAG_USED, FLAG_HOLD, FLAG_OVERRUN, FLAG_RESET = 0x01, 0x02, 0x10, 0x20
NO_SEQUENCE = 0xFFFF

failures = []


QUIET = False  # --summary: only failures and the summary


def say(text):
    if not QUIET:
        print(text)


checks_run = [0]


def check(ok, what):
    checks_run[0] += 1
    if not ok or not QUIET:
        print(("  ok    " if ok else "  FAIL  ") + what)
    if not ok:
        failures.append(what)


def load(log, dbc):
    db = canmatrix.formats.loadp_flat(dbc)
    frames = []
    unknown = {}
    # python-can keeps only bus-error frames' error flag: the flag of every error frame comes from
    # the log's own id field (8 hex digits with 0x20000000 set).
    flagged = []
    with open(log) as f:
        for line in f:
            if line.strip():
                cid = line.split()[2].split("#")[0]
                flagged.append(len(cid) == 8 and int(cid, 16) & 0x20000000 != 0)
    for m, err in zip(can.CanutilsLogReader(log), flagged):
        if m.is_error_frame or err:
            frames.append((m.timestamp, "error", m.arbitration_id & 0x1FFFFFFF, None, bytes(m.data)))
            continue
        f = db.frame_by_id(canmatrix.ArbitrationId(m.arbitration_id, extended=m.is_extended_id))
        if f is None or f.size != len(m.data):
            unknown[m.arbitration_id] = unknown.get(m.arbitration_id, 0) + 1
            continue
        raw = {k: int(v.raw_value) for k, v in f.decode(bytes(m.data)).items()}
        frames.append((m.timestamp, f.name, m.arbitration_id, raw, bytes(m.data)))
    return frames, unknown


class Ticks:
    """The firmware's ticks as the bus shows them: SYNC, then (in one batch) that tick's RPDOs in
    node order, STATUS and TICK. A tick starts at its SYNC, after the last tick's TICK frame, or,
    when the transmit queue refused both of those, where the RPDOs' node order starts again. A
    tick whose TICK frame was refused takes the index after the last one."""

    def __init__(self, frames, drives=14):
        self.ticks = []  # dicts: t_sync, index, seq, flags, state, rpdo {node: (cw, target)}
        cur = None
        last_node = 0

        def close():
            if cur is not None and (cur["rpdo"] or cur["index"] is not None):
                if cur["index"] is None:
                    cur["index"] = self.ticks[-1]["index"] + 1 if self.ticks else 0
                    cur.setdefault("flags", 0)
                    cur.setdefault("seq", NO_SEQUENCE)
                self.ticks.append(cur)

        def new(t):
            return {"t_sync": t, "rpdo": {}, "rpdo_count": 0, "index": None}

        for t, name, fid, raw, _ in frames:
            if fid == SYNC and name == "SYNC":
                if cur is not None and cur["index"] is None and cur["rpdo_count"] == 14 \
                        and not cur.get("extra_sync"):
                    cur["extra_sync"] = True  # the stop's latching SYNC after its RPDOs
                    continue
                close()
                cur = new(t)
                last_node = 0
            elif cur is None:
                continue
            elif name.startswith("RPDO1_"):
                node = fid - 0x200
                if node <= last_node or cur["index"] is not None:
                    close()
                    cur = new(None)
                last_node = node
                cur["rpdo"][node] = (raw[f"RPDO{node}_Controlword"], raw[f"RPDO{node}_TargetPosition"])
                cur["rpdo_count"] += 1
            elif fid == STATUS:
                cur["state"] = raw["Status_AppState"]
            elif fid == TICK:
                cur["index"] = raw["Tick_Slot"]
                cur["seq"] = raw["Tick_SequenceUsed"]
                cur["flags"] = raw["Tick_Flags"]
        close()


def mocap_samples(frames):
    """sequence -> the observed values as the firmware decodes them: float32(raw) * 1e-4f."""
    parts = {}
    for _, name, fid, raw, _ in frames:
        if name.startswith("MOCAP_"):
            k = fid - 0x020
            seq = raw[f"Mocap{k}_Sequence"]
            vals = [raw[f"Mocap{k}_Value{j}"] for j in range(3)]
            parts.setdefault(seq, {})[k] = vals
    out = {}
    unit = np.float32(1.0e-4)
    for seq, p in parts.items():
        vals = []
        for k in sorted(p):
            for r in p[k]:
                vals.append(np.float32("nan") if r == -32768 else np.float32(r) * unit)
        out[seq] = vals
    return out


def sync_rate(ticks):
    """The SYNC grid: each tick's SYNC time against its deadline number (slot), fitted by least
    squares; the slope is the period the firmware keeps. Also the jitter about the fit and the
    deadlines skipped (overruns the firmware measured on this machine)."""
    pts = [(t["index"], t["t_sync"]) for t in ticks if t["t_sync"] is not None and t.get("seq") is not None
           and "state" in t]
    if len(pts) < 10:
        return 0.0, 0.0, 0, len(pts)
    k = np.array([p[0] for p in pts], dtype=float)
    ts = np.array([p[1] for p in pts])
    slope, icpt = np.polyfit(k, ts - ts[0], 1)
    resid = (ts - ts[0]) - (slope * k + icpt)
    skipped = int(k[-1] - k[0] + 1 - len(k))
    return 1.0 / slope, float(np.percentile(np.abs(resid), 99) * 1e3), skipped, len(pts)


def common(frames, unknown, ticks):
    check(not unknown, "every frame is in the DBC" +
          (": unknown " + ", ".join(f"0x{k:03X} x{v}" for k, v in unknown.items()) if unknown else
           f" ({len(frames)} frames)"))
    rate, jitter, skipped, n = sync_rate(ticks)
    say(f"  SYNC: {n} ticks on the grid at {rate:.3f} Hz, jitter p99 {jitter:.2f} ms, "
        f"{skipped} deadlines skipped (overruns on this machine)")
    common.sync = (n, rate, jitter, skipped)
    return rate


def scenario_hug(frames, ticks, a):
    rate = common(frames, unknown_ids, ticks)
    check(abs(rate - TICK_HZ) <= 0.01 * TICK_HZ, f"SYNC on a {TICK_HZ:.0f} Hz grid within 1 % ({rate:.3f} Hz)")
    # Every tick once the drives are up (ready, hugging, hold, halted, fault, stopping).
    running = [t for t in ticks if t.get("state") in (2, 3, 4, 5, 6, 7)]
    bad = [t for t in running if t["rpdo_count"] != 14 or len(t["rpdo"]) != 14]
    check(not bad, f"14 RPDOs (one per drive) in each of the {len(running)} ticks with the drives up"
          + (f": {len(bad)} ticks differ" if bad else ""))
    starts = [i for i, t in enumerate(ticks) if t["flags"] & FLAG_RESET]
    check(len(starts) == 1, f"one hug started ({len(starts)})")
    if not starts:
        return
    s = starts[0]
    # The hug's ticks: from its start while hugging.
    hug = []
    for t in ticks[s:]:
        if t.get("state") != HUGGING:
            break
        hug.append(t)
    used = [i for i, t in enumerate(hug) if t["flags"] & FLAG_USED]
    hug = hug[: used[-1] + 1]  # up to the last sample (the replay ends there)
    samples = mocap_samples(frames)
    # The capture must hold every tick of the hug: a gap in the slots the firmware did not report
    # as an overrun, a tick without its 14 RPDOs, or a used sample with a part missing means
    # candump lost frames, and the comparison below would misalign.
    lost = sum(1 for p, t in zip(hug, hug[1:]) if t["index"] - p["index"] > 1
               and not t["flags"] & FLAG_OVERRUN)
    lost += sum(1 for t in hug if len(t["rpdo"]) != 14)
    lost += sum(1 for t in hug if t["flags"] & FLAG_USED and len(samples.get(t["seq"], [])) < 9)
    check(lost == 0, f"the capture holds every tick of the hug ({lost} incomplete)")
    if lost:
        return
    inspect = subprocess.run([a.bbip, "inspect", a.model], capture_output=True, text=True, check=True)
    observed = re.search(r"^\s*observed: (.*)$", inspect.stdout, re.M).group(1).split()
    controlled = re.search(r"^\s*controlled: (.*)$", inspect.stdout, re.M).group(1).split()
    cpr = a.counts_per_rev / 6.283185307179586
    # Where the drives were when the hug started, and so where the gate starts: the targets of
    # the last tick before it, which in ready are the drives' actual positions.
    before = ticks[s - 1]
    check(before.get("state") == READY and len(before["rpdo"]) == 14,
          "the tick before the hug holds every drive where it is (ready)")
    q0 = [np.float32(before["rpdo"][j + 1][1] / cpr) for j in range(len(controlled))]
    demo = f"{a.work}/observed_by_firmware.csv"
    with open(demo, "w") as f:
        f.write(",".join(["t"] + observed) + "\n")
        for k, t in enumerate(hug):
            vals = samples[t["seq"]] if t["flags"] & FLAG_USED else None
            # A sample with a lost value is a tick the firmware's input check turned down: no row
            # (the replay's tick without a frame is the same predict-only tick).
            if vals is not None and all(np.isfinite(vals)):
                f.write(",".join([f"{k / TICK_HZ:.9f}"] + [repr(float(v)) for v in vals]) + "\n")
    out = f"{a.work}/replay_of_firmware_inputs.csv"
    subprocess.run([a.bbip, "replay", "--model", a.model, "--demo", demo, "--out", out,
                    "--initial-joints", ",".join(repr(float(q)) for q in q0)],
                   check=True, capture_output=True, text=True)
    rows = np.genfromtxt(out, delimiter=",", names=True)
    check(len(rows) == len(hug), f"the replay has the hug's {len(hug)} ticks ({len(rows)})")
    worst, worst_rad, compared = 0, 0.0, 0
    for k, t in enumerate(hug[: len(rows)]):
        for j, name in enumerate(controlled):
            cmd = np.float32(rows[f"cmd_{name}"][k])
            want = math.floor(float(cmd) * cpr + 0.5)
            got = t["rpdo"][j + 1][1]
            worst = max(worst, abs(got - want))
            worst_rad = max(worst_rad, abs(got / cpr - float(cmd)))
            compared += 1
    say(f"  hug: {len(hug)} ticks, {len(used)} with a mocap sample, {compared} targets compared")
    check_speeds(frames, a)
    check(worst == 0, f"every target equals the replay's gated command (largest difference "
          f"{worst} counts, {worst_rad:.2e} rad)")
    n, rate, jitter, skipped = common.sync
    fw = open(a.firmware_log).read() if a.firmware_log else ""
    m = re.search(r"(\d+) ticks, (\d+) overruns .*?(\d+) hugs, (\d+) samples used", fw)
    t = re.search(r"tick time mean ([0-9.]+) ms, max ([0-9.]+) ms", fw)
    if QUIET and m and t:
        print(f"  firmware: {m.group(1)} ticks, {m.group(2)} overruns, tick time mean {t.group(1)} ms, "
              f"max {t.group(2)} ms; {m.group(3)} hug, {m.group(4)} mocap samples used")
        print(f"  bus: {len(frames)} frames captured (the drives' TPDOs left out); SYNC on a "
              f"{rate:.3f} Hz grid, jitter p99 {jitter:.2f} ms")
        print(f"  drives: {compared} targets in the hug's {len(hug)} ticks; largest difference from "
              f"bbip replay's gated commands {worst} counts ({worst_rad:.1e} rad, the counts' rounding)")
    say(f"RESULT ticks={len(hug)} targets={compared} max_diff_counts={worst} "
        f"sync_hz={rate:.3f} frames={len(frames)}")


def check_speeds(frames, a, after_gaps=()):
    """What each drive latched at each SYNC (the last RPDO before it): between two SYNCs, no
    drive's target moves faster than its joint's limit (one count of rounding). `after_gaps`:
    the times of SYNCs that follow a gap in the capture, where the firmware ticked but the log
    holds none of its frames; what the drives latched in the gap is not in the log, so no step
    is compared across it."""
    cpr = a.counts_per_rev / 6.283185307179586
    limits = joint_speed_limits(a)
    last, latched = {}, {}
    worst = 0.0
    for t, name, fid, raw, _ in frames:
        if name.startswith("RPDO1_"):
            node = fid - 0x200
            last[node] = raw[f"RPDO{node}_TargetPosition"]
        elif fid == SYNC and name == "SYNC":
            if t in after_gaps:  # the RPDOs before the gap's end are not what was latched
                last, latched = {}, {}
            for node, target in last.items():
                if node in latched:
                    step = max(abs(target - latched[node]) - 1, 0) / cpr * TICK_HZ
                    worst = max(worst, step / limits[node - 1])
                latched[node] = target
    check(worst <= 1.0, f"every drive's latched target moves within its joint's speed limit from "
          f"SYNC to SYNC ({worst:.3f} of the limit at most)")


def joint_speed_limits(a):
    """The controlled joints' velocity limits (rad/s) from the URDF, in the model's order."""
    import xml.etree.ElementTree as ET
    inspect = subprocess.run([a.bbip, "inspect", a.model], capture_output=True, text=True, check=True)
    controlled = re.search(r"^\s*controlled: (.*)$", inspect.stdout, re.M).group(1).split()
    joints = {j.get("name"): float(j.find("limit").get("velocity"))
              for j in ET.parse(a.urdf).getroot().iter("joint") if j.find("limit") is not None}
    return [joints[n] for n in controlled]


def first_after(ticks, t0):
    for i, t in enumerate(ticks):
        if t["t_sync"] is not None and t["t_sync"] > t0:
            return i
    return None


def scenario_estop(frames, ticks, a):
    common(frames, unknown_ids, ticks)
    te = [t for t, _, fid, raw, _ in frames if fid == ESTOP and raw["Estop_Engaged"] != 0]
    check(bool(te), "an e-stop frame is on the bus")
    if not te:
        return
    i = first_after(ticks, te[0])
    before = ticks[i - 1]
    check(all(cw == ENABLE_OPERATION for cw, _ in before["rpdo"].values()) and before["rpdo"],
          "the drives were enabled before the e-stop")
    first = ticks[i]
    check(len(first["rpdo"]) == 14 and all(cw == QUICK_STOP for cw, _ in first["rpdo"].values()),
          f"the first tick after the e-stop quick-stops all 14 drives "
          f"({(first['t_sync'] - te[0]) * 1e3:.2f} ms after it)")
    later = [t for t in ticks[i:] if t.get("state") == 5]
    check(all(all(cw == QUICK_STOP for cw, _ in t["rpdo"].values()) for t in later),
          f"every RPDO while halted is quick stop ({len(later)} ticks)")


def scenario_mocap_loss(frames, ticks, a):
    common(frames, unknown_ids, ticks)
    holds = [i for i, t in enumerate(ticks) if t.get("state") == HOLD and ticks[i - 1].get("state") == HUGGING]
    check(len(holds) >= 1, f"the firmware held ({len(holds)} times)")
    if not holds:
        return
    h = holds[0]
    last_used = max(i for i in range(h) if ticks[i]["flags"] & FLAG_USED)
    gap = (ticks[h]["t_sync"] - ticks[last_used]["t_sync"]) * 1e3
    # On the first tick past the timeout: the tick before it had not reached it (within a
    # millisecond of timestamp noise). On the 120 Hz grid that is a hold within a tick of the
    # timeout; when the machine makes the firmware skip ticks (overruns), it is the first tick
    # the firmware ran after it.
    before = (ticks[h - 1]["t_sync"] - ticks[last_used]["t_sync"]) * 1e3
    check(before <= a.mocap_timeout_ms + 1.0,
          f"hold {gap:.1f} ms after the last sample, on the first tick past the timeout "
          f"({a.mocap_timeout_ms:.0f} ms; the tick before: {before:.1f} ms)")
    check(gap >= a.mocap_timeout_ms - 1e3 / TICK_HZ - 1.0, "not before the timeout")
    back = next((i for i in range(h, len(ticks)) if ticks[i]["flags"] & FLAG_USED), None)
    check(back is not None and ticks[back].get("state") == HUGGING,
          "hugging again on the first sample after the gap")
    if back is None:
        return
    held = ticks[h:back]
    tail = held[-12:]
    at_rest = all(t["rpdo"] == tail[0]["rpdo"] for t in tail)
    check(at_rest, f"the arms at rest before the person came back ({len(held)} ticks held)")


def scenario_heartbeat(frames, ticks, a):
    common(frames, unknown_ids, ticks)
    node = a.node
    hb = [t for t, _, fid, _, _ in frames if fid == 0x700 + node]
    faults = [i for i, t in enumerate(ticks) if t.get("state") == FAULT]
    check(bool(faults), "the firmware faulted")
    if not faults:
        return
    f = faults[0]
    last = max(t for t in hb if t < ticks[f]["t_sync"])
    gap = (ticks[f]["t_sync"] - last) * 1e3
    # On the first tick past the timeout (as the mocap hold above), within a tick: the
    # heartbeat's receive time falls anywhere in a tick.
    before = (ticks[f - 1]["t_sync"] - last) * 1e3
    check(before <= a.heartbeat_timeout_ms + 1e3 / TICK_HZ,
          f"fault {gap:.1f} ms after node {node}'s last heartbeat, on the first tick past the "
          f"timeout ({a.heartbeat_timeout_ms:.0f} ms; the tick before: {before:.1f} ms)")
    check(gap >= a.heartbeat_timeout_ms - 2e3 / TICK_HZ, "not before the timeout")
    check(all(cw == QUICK_STOP for cw, _ in ticks[f]["rpdo"].values()) and len(ticks[f]["rpdo"]) == 14,
          "quick stop to every drive in the fault's tick")
    if a.expect_recovery:
        rec = [i for i in range(f, len(ticks)) if ticks[i].get("state") == READY]
        check(bool(rec), "ready again after the drive came back")


def scenario_back_pressure(frames, ticks, a):
    common(frames, unknown_ids, ticks)
    text = open(a.firmware_log).read() if a.firmware_log else ""
    m = re.search(r"(\d+) refused by the queue on (\d+) ticks", text)
    refused = int(m.group(1)) if m else 0
    check(refused > 0, f"the transmit queue refused frames ({refused}, on {m.group(2) if m else 0} ticks)")
    check("ticks," in text, "the firmware ran to its summary (no crash)")
    check_speeds(frames, a)


def scenario_bus_off(frames, ticks, a):
    common(frames, unknown_ids, ticks)
    off = [t for t, kind, fid, _, _ in frames if kind == "error" and fid & 0x40]
    check(bool(off), "a bus-off error frame is on the bus")
    if not off:
        return
    i = first_after(ticks, off[0])
    states = [t.get("state") for t in ticks[i:]]
    check(FAULT in states[:2], "fault in the tick after bus-off")
    check(READY in states, "ready again after the restart")


def hugging_throughout(ticks):
    """One hug, hugging from its start to the last sample used."""
    starts = [i for i, t in enumerate(ticks) if t["flags"] & FLAG_RESET]
    check(len(starts) == 1, f"one hug started ({len(starts)})")
    used = [i for i, t in enumerate(ticks) if t["flags"] & FLAG_USED]
    if not starts or not used:
        return
    states = {ticks[i].get("state") for i in range(starts[0], used[-1] + 1)}
    check(states == {HUGGING}, f"hugging from the first sample to the last ({len(used)} used; "
          f"states {sorted(s for s in states if s is not None)})")


def mocap_summary(a):
    fw = open(a.firmware_log).read() if a.firmware_log else ""
    m = re.search(r"mocap: (\d+) samples complete, (\d+) incomplete, (\d+) never used, (\d+) stale "
                  r"\(out of order\), (\d+) resyncs; (\d+) refused by the input check \((\d+) "
                  r"non-finite, (\d+) implausible\)", fw)
    check(m is not None, "the firmware's mocap summary")
    return [int(g) for g in m.groups()] if m else None


def scenario_drive_reboot(frames, ticks, a):
    common(frames, unknown_ids, ticks)
    starts = [i for i, t in enumerate(ticks) if t["flags"] & FLAG_RESET]
    check(len(starts) >= 1, "a hug started")
    if not starts:
        return
    t_hug = ticks[starts[0]]["t_sync"]
    # A drive's boot-up message: its heartbeat with NMT state 0.
    boots = [(t, fid - 0x700) for t, _, fid, _, data in frames
             if 0x701 <= fid <= 0x70E and data[:1] == b"\x00" and t > t_hug]
    first = [n for t, n in boots if t - boots[0][0] < 0.1] if boots else []
    check(len(first) >= 2, f"two drives boot up in the hug (nodes {sorted(set(first))})")
    if not boots:
        return
    i = first_after(ticks, boots[0][0])
    f = next((k for k in range(i, min(i + 3, len(ticks))) if ticks[k].get("state") == FAULT), None)
    check(f is not None, "fault within two ticks of the first boot-up")
    if f is None:
        return
    check(len(ticks[f]["rpdo"]) == 14 and all(cw == QUICK_STOP for cw, _ in ticks[f]["rpdo"].values()),
          "quick stop to every drive in the fault's tick")
    ready = next((k for k in range(f, len(ticks)) if ticks[k].get("state") == READY), None)
    check(ready is not None, "ready again once every drive is back")
    later = [k for k in starts if k > f]
    check(bool(later), "a new hug after the restart")
    if later:
        hugging_throughout(ticks[later[0] - 1:])
    check_speeds(frames, a)


def scenario_bus_down(frames, ticks, a):
    # The capture has a gap while the interface was down: no SYNC-rate check.
    check(not unknown_ids, "every frame is in the DBC")
    fw = open(a.firmware_log).read() if a.firmware_log else ""
    m = re.search(r"(\d+) other send failures", fw)
    failed = int(m.group(1)) if m else 0
    check(failed > 0, f"sends failed while the interface was down ({failed})")
    check("fault: drive heartbeat lost" in fw, "the drives' heartbeats lost: fault")
    check("restarting the drives" in fw, "the drives restarted once the bus was back")
    check("firmware exit 0" in fw, "the firmware ran to its end")
    starts = [i for i, t in enumerate(ticks) if t["flags"] & FLAG_RESET]
    check(len(starts) == 2, f"a second hug after the restart ({len(starts)} hugs)")
    faults = [i for i, t in enumerate(ticks) if t.get("state") == FAULT]
    check(bool(faults) and all(cw == QUICK_STOP for cw, _ in ticks[faults[0]]["rpdo"].values()),
          "quick stop to every drive while in fault")
    if len(starts) == 2:
        hugging_throughout(ticks[starts[1] - 1:])
    # candump exits when the interface goes down and drops what it had not yet written; the
    # second one starts after the interface is back. So the log misses ticks on both sides of
    # the time the interface was down, ticks in which the drives latched targets the log does
    # not hold (measured: 48 ticks beyond the 60 of the 0.5 s down, 5 to 11 of them before it).
    # (A missed deadline skips a tick too: the firmware sent nothing then, and the check holds
    # across it.)
    gaps = [(p, t) for p, t in zip(ticks, ticks[1:]) if t["index"] - p["index"] > 30]
    check(len(gaps) == 1, f"one gap of more than 30 ticks in the capture: the interface down "
          f"({', '.join(str(t['index'] - p['index']) for p, t in gaps)} ticks)")
    check_speeds(frames, a, after_gaps={t["t_sync"] for _, t in gaps})


def scenario_spoof(frames, ticks, a):
    common(frames, unknown_ids, ticks)
    hugging_throughout(ticks)
    m = mocap_summary(a)
    if m:
        complete, incomplete, never, stale, resyncs, refused, nonfinite, implausible = m
        # The spoofed poses are the demo's first: whether the input check's speed gate refuses
        # them depends on how far the person has moved since (reported, not checked).
        say(f"  mocap: {complete} complete, {incomplete} incomplete, {stale} stale, {resyncs} "
            f"resyncs; {implausible} refused as implausible")
        check(resyncs >= 1, f"the bridge's own numbers taken again after the spoofed ones ({resyncs} resyncs)")
        check(stale >= 2, f"the bridge's samples behind the spoofed numbers dropped as out of order ({stale})")
    check_speeds(frames, a)


def scenario_flood(frames, ticks, a):
    flood = {k: v for k, v in unknown_ids.items() if k == 0x1ABCDE00}
    rest = {k: v for k, v in unknown_ids.items() if k != 0x1ABCDE00}
    rate = common(frames, rest, ticks)
    check(sum(flood.values()) >= 3000, f"the flood is on the bus ({sum(flood.values())} frames)")
    check(abs(rate - TICK_HZ) <= 0.01 * TICK_HZ, f"SYNC on a {TICK_HZ:.0f} Hz grid within 1 % ({rate:.3f} Hz)")
    hugging_throughout(ticks)
    check_speeds(frames, a)


def check_dbc(path, dbc):
    """Lines of 'candump line | Signal=raw ...' (tests/firmware/protocol_frames.cpp): each frame
    decodes by the DBC to exactly those raw values."""
    import tempfile
    lines = [l.rstrip("\n").split(" | ") for l in open(path) if l.strip()]
    with tempfile.NamedTemporaryFile("w", suffix=".log", delete=False) as f:
        for frame, _ in lines:
            f.write(frame + "\n")
    frames, unknown = load(f.name, dbc)
    check(not unknown and len(frames) == len(lines), f"{len(lines)} frames, every one in the DBC")
    for (frame, expect), (_, name, _, raw, _) in zip(lines, frames):
        want = {k: int(v) for k, v in (e.split("=") for e in expect.split())}
        check(raw == want, f"{name}: {want if raw == want else raw}")


unknown_ids = {}


def main():
    global unknown_ids
    p = argparse.ArgumentParser()
    p.add_argument("--summary", action="store_true", help="only failures and a summary")
    p.add_argument("scenario")
    p.add_argument("log")
    p.add_argument("--dbc", required=True)
    p.add_argument("--bbip")
    p.add_argument("--model")
    p.add_argument("--work", default="/tmp")
    p.add_argument("--counts-per-rev", type=float, default=524288.0)
    p.add_argument("--mocap-timeout-ms", type=float, default=250.0)
    p.add_argument("--heartbeat-timeout-ms", type=float, default=200.0)
    p.add_argument("--node", type=int, default=5)
    p.add_argument("--expect-recovery", action="store_true")
    p.add_argument("--firmware-log")
    p.add_argument("--urdf")
    a = p.parse_args()
    global QUIET
    QUIET = a.summary
    if a.scenario == "dbc":
        check_dbc(a.log, a.dbc)
        print(f"check_bus dbc: {len(failures)} check(s) failed" if failures else "check_bus dbc: all checks passed")
        return 1 if failures else 0
    frames, unknown_ids = load(a.log, a.dbc)
    ticks = Ticks(frames).ticks
    say(f"check_bus {a.scenario}: {a.log}, {len(frames)} frames, {len(ticks)} ticks")
    {"hug": scenario_hug, "estop": scenario_estop, "mocap_loss": scenario_mocap_loss,
     "heartbeat": scenario_heartbeat, "back_pressure": scenario_back_pressure,
     "bus_off": scenario_bus_off, "spoof": scenario_spoof, "drive_reboot": scenario_drive_reboot,
     "bus_down": scenario_bus_down,
     "flood": scenario_flood}[a.scenario](frames, ticks, a)
    if failures:
        print(f"check_bus {a.scenario}: {len(failures)} check(s) failed")
        return 1
    print(f"  checks: all {checks_run[0]} passed" if QUIET else f"check_bus {a.scenario}: all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
