#!/bin/sh
# bbip codegen from the command line writes the two files.
#   codegen.sh BBIP BLOB OUT_DIR
set -eu
rm -rf "$3"
"$1" codegen "$2" --out "$3" --name hug
grep -q 'kMembersPerClass' "$3/model_dims.hpp"
grep -q 'alignas(16) const std::uint8_t kBlob' "$3/model_data.cpp"
