#!/bin/sh
# Bad input to the evaluator: a --test-dir with a non-finite value fails with the located message
# (exit code 1) before anything is trained; an unknown method is named.
#   eval_rejects_bad_input.sh BBIP EXPECT_RUN DATA BROKEN_DATASET WORK
set -eu
"$2" --rc 1 --match "bad.csv:3:2: column 'head_x': non-finite value 'nan'" --no-match trained \
  -- "$1" eval --data "$3" --test-dir "$4" --out "$5"
"$2" --rc 1 --match "unknown method 'Foo'" -- "$1" eval --data "$3" --out "$5" --methods B-BIP,Foo
