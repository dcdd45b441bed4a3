#!/bin/sh
# One bus scenario, run inside user-mode Linux by run_scenario.sh (or natively on a CAN-enabled
# Linux): candump -L captures vcan0 while the drive simulator, the board application and the
# mocap player run a switching hug, with the scenario's fault on top.
#   scenario_inner.sh SCENARIO BIN_DIR DEMO OUT_DIR [MODEL]
set -u
SCENARIO=$1 BIN=$2 DEMO=$3 OUT=$4 MODEL=${5:-}
M=/usr/lib/uml/modules/$(uname -r)/kernel
DRIVE_ARGS="" FW_ARGS="" MOCAP_ARGS=""
if [ -n "$MODEL" ]; then FW_ARGS="--model $MODEL" MOCAP_ARGS="--model $MODEL"; fi
case "$SCENARIO" in
  heartbeat) DRIVE_ARGS="--silence 5@3.5:1.5" ;;
  drive_reboot) DRIVE_ARGS="--reboot 5@3.5 --reboot 11@3.5" ;;  # two drives, a second into the hug
  mocap_loss) MOCAP_ARGS="$MOCAP_ARGS --pause-at 1.5 --pause-for 1.0" ;;
  back_pressure) insmod $M/net/sched/sch_tbf.ko || exit 1 ;;
  watchdog)
    insmod $M/drivers/watchdog/softdog.ko soft_noboot=1 soft_margin=1 || exit 1
    # UML's own harddog holds /dev/watchdog (and cannot be opened here); softdog is the one in
    # /sys/class/watchdog.
    WD=/dev/$(ls /sys/class/watchdog | head -1)
    FW_ARGS="$FW_ARGS --watchdog $WD --watchdog-timeout 1" ;;
esac
# Priorities: the firmware first (--realtime: SCHED_FIFO 80), then the simulated drives (FIFO
# 60) and the mocap bridge (FIFO 50), which so read each tick's frames in one batch after the
# firmware's tick instead of preempting it frame by frame (a context switch in the guest costs
# about as much as the tick's arithmetic). The capture runs below them with a 64 MiB socket
# buffer and catches up when the run ends: a system call costs 65-170 us in the guest and
# candump makes two per frame. It leaves out the drives' TPDOs (0x181-0x1FF, which no check
# reads; can.dbc_frames checks their decoding). check_bus.py fails on a capture missing a tick.
candump -L -r 67108864 "vcan0,180~780,#FFFFFFFF" > "$OUT/bus.log" &
CANDUMP=$!
chrt -f 60 "$BIN/bbip" drive-sim --can vcan0 --max-speed 4.001 $DRIVE_ARGS > "$OUT/drive_sim.log" 2>&1 &
DRIVES=$!
# The mocap player starts first and waits: loading a program stalls the whole guest for a while
# (its page faults run in the guest's kernel), which must not happen in the middle of the hug.
chrt -f 50 "$BIN/bbip" mocap-play --can vcan0 --start-delay 2.5 $MOCAP_ARGS "$DEMO" > "$OUT/mocap.log" 2>&1 &
MOCAP=$!
sleep 1.0
"$BIN/bbip-firmware" --can vcan0 --realtime $FW_ARGS > "$OUT/firmware.log" 2>&1 &
FIRMWARE=$!
sleep 1.5
case "$SCENARIO" in
  estop) sleep 2.0; cansend vcan0 001#0100; sleep 1.0; cansend vcan0 001#0000 ;;
  bus_down)
    # The interface down for half a second, a second into the hug, then up again.
    # candump exits when its interface goes down: a second one captures from the moment it is
    # back, into the same log.
    sleep 1.0; ip link set vcan0 down; sleep 0.5; ip link set vcan0 up
    candump -L -r 67108864 "vcan0,180~780,#FFFFFFFF" >> "$OUT/bus.log" &
    CANDUMP=$! ;;
  spoof)
    # A second sender on the mocap ids, a second into the hug: three samples numbered from
    # 30,000 (far ahead of the bridge's), with the demo's first poses.
    sleep 1.0
    "$BIN/bbip" mocap-play --can vcan0 --first-sequence 30000 --pause-at 0.02 --pause-for 100 \
      "$DEMO" > "$OUT/spoof.log" 2>&1 ;;
  flood)
    # Another application on the same bus for two seconds of the hug: 4,000 frames with an
    # extended id the firmware does not know, one every 0.5 ms.
    sleep 0.5
    cangen vcan0 -e -I 1ABCDE00 -L 8 -D r -g 0.5 -n 4000 ;;
  bus_off) sleep 2.0; cansend vcan0 20000040#0000000000000000; sleep 0.5
           cansend vcan0 20000100#0000000000000000 ;;
  watchdog)
    # Expiries before the stop (the firmware kicking: none) and after it (stopped 2.5 s: one).
    sleep 1.0; dmesg | grep -c "softdog: Triggered" > "$OUT/watchdog_before"
    kill -STOP $FIRMWARE; sleep 2.5
    dmesg | grep -c "softdog: Triggered" > "$OUT/watchdog_after"; kill -CONT $FIRMWARE ;;
  back_pressure)
    # For one second of the hug, a transmit queue of one frame that drains slower than the bus's
    # load: vcan itself has no queue (qdisc noqueue), so txqueuelen 1 alone never fills; under a
    # token bucket it does, and sends fail with ENOBUFS as on a saturated controller.
    sleep 1.0
    ip link set vcan0 txqueuelen 1
    tc qdisc replace dev vcan0 root tbf rate 200kbit burst 256 limit 16 || exit 1
    sleep 1.0
    tc qdisc del dev vcan0 root ;;
esac
wait $MOCAP
case "$SCENARIO" in
  heartbeat|bus_off|estop|drive_reboot|bus_down) sleep 3.0 ;;
  *) sleep 0.5 ;;
esac
kill -TERM $FIRMWARE; wait $FIRMWARE; echo "firmware exit $?" >> "$OUT/firmware.log"
kill -TERM $DRIVES; wait $DRIVES
# The capture drains its queue: wait until the log stops growing.
size=-1
while [ "$(stat -c %s "$OUT/bus.log")" != "$size" ]; do size=$(stat -c %s "$OUT/bus.log"); sleep 0.5; done
kill $CANDUMP
dmesg > "$OUT/dmesg.log"
