#!/usr/bin/env bash
# The main job: set up, build, simulate the default hug dataset, train the default B-BIP model
# from it and verify the blob. (When the filter runtime lands, it also replays a switching hug
# through the firmware and prints the result.)
set -euo pipefail
cd "$(dirname "$0")/.."
mkdir -p out
scripts/setup.sh
cmake --preset release >/dev/null
cmake --build --preset release
OUT=${BBIP_OUT:-out/hug_default}
build/release/bin/bbip synth --out "$OUT"
build/release/bin/bbip train --data "$OUT" --out out/model.blob
build/release/bin/bbip inspect out/model.blob
