#!/bin/sh
# bbip inspect on a corrupted copy of the small model: exit 1 and the status name. One byte in
# the middle of the blob, inside the ensembles (the bulk of it), not in padding.
#   inspect_corrupt.sh BBIP EXPECT_RUN MODEL_DIR
set -eu
cp "$3/model.blob" "$3/bad.blob"
printf '\377' | dd of="$3/bad.blob" bs=1 seek=$(($(stat -c %s "$3/bad.blob") / 2)) conv=notrunc 2> /dev/null
"$2" --rc 1 --match 'verification FAILED: section_crc_mismatch' -- "$1" inspect "$3/bad.blob"
