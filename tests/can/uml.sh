#!/usr/bin/env bash
# Runs a command inside user-mode Linux (Debian's user-mode-linux: a real Linux kernel as a user
# process, the host's / as its root through hostfs) with SocketCAN and a vcan0 bus up, and exits
# with the command's exit code (DESIGN.md section 5). Used by the `can` tests and the main job.
#   tests/can/uml.sh COMMAND [ARGS...]
# COMMAND runs as root inside the guest, with this machine's files, from the current directory.
# On a kernel with CAN (AF_CAN works and vcan can be made), BBIP_NATIVE_CAN=1 runs COMMAND here
# instead, on a vcan0 made here.
set -euo pipefail
if [ $# -lt 1 ]; then echo "usage: $0 COMMAND [ARGS...]" >&2; exit 2; fi
if [ "${BBIP_NATIVE_CAN:-0}" = 1 ]; then
  modprobe vcan 2>/dev/null || true
  ip link show vcan0 >/dev/null 2>&1 || ip link add dev vcan0 type vcan
  ip link set up vcan0
  exec "$@"
fi
UML=$(command -v linux.uml || true)
if [ -z "$UML" ]; then echo "uml.sh: linux.uml not found (apt-get install user-mode-linux)" >&2; exit 2; fi
work=$(mktemp -d /tmp/bbip-uml.XXXXXX)
trap 'rm -rf "$work"' EXIT
{
  printf '#!/bin/sh\n'
  printf 'export PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin HOME=/root\n'
  printf 'cd %q\n' "$PWD"
  printf 'mount -t proc proc /proc; mount -t sysfs sys /sys; mount -t tmpfs tmp /dev/shm 2>/dev/null\n'
  printf 'M=/usr/lib/uml/modules/$(uname -r)/kernel\n'
  printf 'for m in net/can/can.ko net/can/can-raw.ko drivers/net/can/dev/can-dev.ko drivers/net/can/vcan.ko; do insmod $M/$m || exit 1; done\n'
  printf 'ip link add dev vcan0 type vcan && ip link set up vcan0 || exit 1\n'
  printf '%q ' "$@"
  printf '> %q 2>&1\n' "$work/out"
  printf 'echo $? > %q\n' "$work/rc"
  printf 'halt -f\n'
} > "$work/init"
chmod +x "$work/init"
# The guest's console is /dev/null; the command's output comes back through $work/out.
"$UML" mem=512M root=/dev/root rootfstype=hostfs rootflags=/ rw init="$work/init" \
  con=null con0=null >/dev/null 2>&1 </dev/null || true
cat "$work/out" 2>/dev/null || true
if [ ! -s "$work/rc" ]; then echo "uml.sh: the guest did not finish (no exit code)" >&2; exit 1; fi
exit "$(cat "$work/rc")"
