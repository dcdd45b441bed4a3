#!/bin/sh
# Fixture small_model: bbip train on the small dataset, into a model folder written anew.
#   train_small.sh BBIP EXPECT_RUN DATA MODEL_DIR
set -eu
rm -rf "$4"
mkdir -p "$4"
"$2" --match 'model [0-9a-f]+: 3 classes' -- "$1" train --data "$3" --out "$4/model.blob"
