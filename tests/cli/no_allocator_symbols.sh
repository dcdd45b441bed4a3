#!/bin/sh
# The firmware libraries reference no allocator and no exception runtime, and the check looked
# at the real filter (its tick symbol is there).
#   no_allocator_symbols.sh CHECK_NO_ALLOCATORS FIRMWARE_LIB VERIFY_LIB MODEL_LIB
set -eu
"$1" "$2" "$3" "$4"
nm -C "$2" | grep -q 'default_filter_tick'
