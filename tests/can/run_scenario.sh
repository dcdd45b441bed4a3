#!/usr/bin/env bash
# A `can` test: one bus scenario on a real kernel's SocketCAN (user-mode Linux here, see uml.sh),
# then check_bus.py on the captured log.
#   run_scenario.sh SCENARIO BIN_DIR SOURCE_DIR OUT_DIR
set -euo pipefail
SCENARIO=$1 BIN=$2 SRC=$3 OUT=$4
rm -rf "$OUT" && mkdir -p "$OUT"
DEMO=$SRC/tests/golden/left_high_to_right_high_s01_d01.csv
"$SRC/tests/can/uml.sh" "$SRC/tests/can/scenario_inner.sh" "$SCENARIO" "$BIN" "$DEMO" "$OUT"
for f in firmware drive_sim mocap; do sed "s/^/  $f: /" "$OUT/$f.log"; done
case "$SCENARIO" in
  watchdog)
    # softdog (soft_noboot) logs its expiry instead of rebooting: once, while the firmware was
    # stopped, and never while it ran.
    n=$(grep -c "softdog: Triggered" "$OUT/dmesg.log" || true)
    grep -q "watchdog /dev/watchdog[0-9]* armed" "$OUT/firmware.log" || { echo "FAIL: not armed"; exit 1; }
    echo "  softdog expiries: $n"
    [ "$n" -ge 1 ] || { echo "FAIL: the stopped firmware did not let the watchdog expire"; exit 1; }
    exit 0 ;;
esac
exec /usr/bin/python3 "$SRC/tests/can/check_bus.py" "$SCENARIO" "$OUT/bus.log" \
  --dbc "$SRC/firmware/board/bbip.dbc" --bbip "$BIN/bbip" \
  --model "$SRC/codegen/models/hug_default.blob" --work "$OUT" --firmware-log "$OUT/firmware.log" \
  --urdf "$SRC/host_tools/robots/bbip_dual_arm/robot.urdf" \
  --expect-recovery
