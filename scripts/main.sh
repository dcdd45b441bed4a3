#!/usr/bin/env bash
# The main job: set up, build, then scripts/main_job.sh (simulate the default hug dataset, train
# the default B-BIP model from it, verify the blob, and replay a switching hug through the
# firmware filter, B-BIP and plain BIP).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
cmake --preset release >/dev/null
cmake --build --preset release
scripts/main_job.sh build/release/bin/bbip out
