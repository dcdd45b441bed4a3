#!/bin/sh
# scripts/check_skips.py tells an explained skip (passes) from a bare one and a disabled test
# (both fail the run).
#   skip_check.sh CHECK_SKIPS_PY EXPECT_RUN JUNIT_DIR
set -eu
"$2" --rc 0 --match 'skipped: no original Baxter URDF' -- "$1" "$3/explained.xml"
"$2" --rc 1 --match 'unexplained skip: A.SkipsSilently' -- "$1" "$3/unexplained.xml"
"$2" --rc 1 --match 'unexplained skip: A.DISABLED_Off' -- "$1" "$3/disabled.xml"
