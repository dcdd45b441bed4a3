#!/bin/sh
# A firmware-only build stands alone: -DBBIP_BUILD_HOST_TOOLS=OFF configures and builds the
# firmware, the default model's image and the firmware's tests, with the code generator given by
# path (as a cross build does), makes neither bbip nor bbip-codegen, and its tests pass.
#   firmware_only_build.sh SOURCE_DIR WORK BBIP_CODEGEN CXX
set -eu
src=$1 b=$2 codegen=$3 cxx=$4
rm -rf "$b"
cmake -S "$src" -B "$b" -G Ninja -DCMAKE_BUILD_TYPE=Release "-DCMAKE_CXX_COMPILER=$cxx" \
  -DBBIP_BUILD_HOST_TOOLS=OFF "-DBBIP_CODEGEN=$codegen" > "$b.log" 2>&1 || { cat "$b.log"; exit 1; }
cmake --build "$b" >> "$b.log" 2>&1 || { cat "$b.log"; exit 1; }
test -f "$b/firmware/libbbip_firmware_default.a"
for t in bbip bbip-codegen; do
  if [ -e "$b/bin/$t" ]; then
    echo "the firmware-only build made $t"
    exit 1
  fi
done
ctest --test-dir "$b" --output-on-failure
