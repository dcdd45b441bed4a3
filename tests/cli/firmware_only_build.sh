#!/bin/sh
# A firmware-only build stands alone: -DBBIP_BUILD_HOST_TOOLS=OFF configures with the code
# generator given by path (as a cross build does), has neither bbip nor bbip-codegen among its
# targets, and builds what ships from it: the board application bbip-firmware (the firmware, the
# HAL and the default model's image) and the replay harness bbip-replay. The firmware's own tests
# in such a build are built and run by the aarch64 and cortex-m7 presets (scripts/test.sh),
# which are firmware-only builds for their targets.
# One compile at a time: it runs beside the can tests (tests/CMakeLists.txt, bus_timing).
#   firmware_only_build.sh SOURCE_DIR WORK BBIP_CODEGEN CXX
set -eu
src=$1 b=$2 codegen=$3 cxx=$4
rm -rf "$b"
cmake -S "$src" -B "$b" -G Ninja -DCMAKE_BUILD_TYPE=Release "-DCMAKE_CXX_COMPILER=$cxx" \
  -DBBIP_BUILD_HOST_TOOLS=OFF "-DBBIP_CODEGEN=$codegen" > "$b.log" 2>&1 || { cat "$b.log"; exit 1; }
targets=$(ninja -C "$b" -t targets all)
for t in bbip bbip-codegen; do
  if echo "$targets" | grep -q "^bin/$t:"; then
    echo "the firmware-only build has a target $t"
    exit 1
  fi
done
for t in bbip-firmware bbip-replay detmath_test; do
  echo "$targets" | grep -q "^bin/$t:" || { echo "the firmware-only build has no target $t"; exit 1; }
done
cmake --build "$b" -j 1 --target bbip-firmware bbip-replay >> "$b.log" 2>&1 || { cat "$b.log"; exit 1; }
test -f "$b/firmware/libbbip_firmware_default.a"
test -x "$b/bin/bbip-firmware" && test -x "$b/bin/bbip-replay"
echo "firmware-only build: configured without host tools, bbip-firmware and bbip-replay built"
