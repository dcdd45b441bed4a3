#!/usr/bin/env bash
# A `can` test: one bus scenario on a real kernel's SocketCAN (user-mode Linux here, see uml.sh),
# then check_bus.py on the captured log.
#   run_scenario.sh [--summary] [--model BLOB] [--demo CSV] SCENARIO BIN_DIR SOURCE_DIR OUT_DIR
# --summary: the main job's few lines instead of every log and check. --model: the firmware
# runs this blob (of the default model's dimensions) instead of its embedded one.
set -euo pipefail
SUMMARY="" MODEL="" DEMO=""
while [ $# -gt 4 ]; do
  case "$1" in
    --summary) SUMMARY=--summary; shift ;;
    --model) MODEL=$2; shift 2 ;;
    --demo) DEMO=$2; shift 2 ;;
    *) echo "run_scenario.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
SCENARIO=$1 BIN=$(cd "$2" && pwd) SRC=$(cd "$3" && pwd) OUT=$4
mkdir -p "$OUT" && OUT=$(cd "$OUT" && pwd)
DEMO=$(realpath "${DEMO:-$SRC/tests/golden/left_high_to_right_high_s01_d01.csv}")
if [ -n "$MODEL" ]; then MODEL=$(realpath "$MODEL"); fi
# One run of the scenario and its checks.
attempt() {
  rm -rf "$OUT" && mkdir -p "$OUT"
  "$SRC/tests/can/uml.sh" "$SRC/tests/can/scenario_inner.sh" "$SCENARIO" "$BIN" "$DEMO" "$OUT" "$MODEL"
  if [ -z "$SUMMARY" ]; then
    for f in firmware drive_sim mocap; do sed "s/^/  $f: /" "$OUT/$f.log"; done
  fi
  case "$SCENARIO" in
    watchdog)
      # softdog (soft_noboot) logs its expiry instead of rebooting: never while the firmware ran
      # (it kicks every tick), and at least once while it was stopped.
      before=$(cat "$OUT/watchdog_before") after=$(cat "$OUT/watchdog_after")
      grep -q "watchdog /dev/watchdog[0-9]* armed" "$OUT/firmware.log" || { echo "FAIL: not armed"; return 1; }
      echo "  softdog expiries: $before while the firmware ran, $after after it was stopped 2.5 s"
      [ "$before" -eq 0 ] || { echo "FAIL: the watchdog expired while the firmware ran"; return 1; }
      [ "$after" -ge 1 ] || { echo "FAIL: the stopped firmware did not let the watchdog expire"; return 1; }
      return 0 ;;
  esac
  /usr/bin/python3 "$SRC/tests/can/check_bus.py" $SUMMARY "$SCENARIO" "$OUT/bus.log" \
    --dbc "$SRC/firmware/board/bbip.dbc" --bbip "$BIN/bbip" \
    --model "${MODEL:-$SRC/codegen/models/hug_default.blob}" --work "$OUT" --firmware-log "$OUT/firmware.log" \
    --urdf "$SRC/host_tools/robots/bbip_dual_arm/robot.urdf" \
    --expect-recovery
}

# The guest shares this machine's CPU. When the machine does not give it enough, the firmware
# (the guest's highest priority, FIFO 80) overruns its ticks and starves the simulated drives
# and the mocap player below it, and their heartbeats and samples stop: a starved test rig, not
# a firmware fault (on the host, the tick's p99 is under 1.5 ms, docs/performance.md). A failed
# run in which the firmware overran at least a tenth of its ticks is run again, at most three
# runs in all; a failure without that, or in the last run, fails the test.
for run in 1 2 3; do
  if attempt; then exit 0; fi
  summary=$(grep -E "^bbip-firmware: [0-9]+ ticks, [0-9]+ overruns" "$OUT/firmware.log" || true)
  ticks=$(echo "$summary" | sed -E 's/^bbip-firmware: ([0-9]+) ticks.*/\1/')
  overruns=$(echo "$summary" | sed -E 's/^bbip-firmware: [0-9]+ ticks, ([0-9]+) overruns.*/\1/')
  if [ "$run" -lt 3 ] && [ -n "$ticks" ] && [ "$((overruns * 10))" -ge "$ticks" ]; then
    echo "run_scenario.sh: run $run failed with the guest starved ($overruns overruns in $ticks ticks): running it again"
  else
    exit 1
  fi
done
