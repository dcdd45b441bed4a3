#!/bin/sh
# The suite's structure holds (check_test_properties.py on this build), and the check finds each
# problem it looks for in a made-up listing.
#   test_properties.sh CHECK_TEST_PROPERTIES_PY BUILD_DIR EXPECT_RUN BAD_LISTING_JSON
set -eu
"$1" "$2"
"$3" --rc 1 --match 'no.label: no label' \
  --match 'depends.only: DEPENDS on makes.data without requiring its fixture' \
  --match 'regex.only: PASS_REGULAR_EXPRESSION' \
  --match "needs.missing: fixture 'nobody' has no setup test" --match '4 problems' -- "$1" "$4"
