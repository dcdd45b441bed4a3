#!/bin/sh
# Runs a command and checks its exit code and its output, both (ctest's PASS_REGULAR_EXPRESSION
# alone ignores the exit code: a sanitizer report after the expected line would pass).
#   expect_run.sh [--rc N] [--match ERE]... [--no-match ERE]... -- command [args...]
# --rc N: the exit code the command must give (default 0). --match: a line of the output (stdout
# and stderr together) must match the extended regular expression; --no-match: no line may.
# The output is printed, so a failure shows it.
set -u
rc_want=0
matches=""
rejects=""
nl='
'
while [ $# -gt 0 ]; do
  case "$1" in
    --rc) rc_want=$2; shift 2 ;;
    --match) matches="$matches$2$nl"; shift 2 ;;
    --no-match) rejects="$rejects$2$nl"; shift 2 ;;
    --) shift; break ;;
    *) echo "expect_run.sh: unknown option '$1'" >&2; exit 2 ;;
  esac
done
if [ $# -eq 0 ]; then
  echo "expect_run.sh: no command" >&2
  exit 2
fi
out=$("$@" 2>&1)
rc=$?
printf '%s\n' "$out"
status=0
if [ "$rc" -ne "$rc_want" ]; then
  echo "expect_run.sh: exit code $rc, expected $rc_want" >&2
  status=1
fi
printf '%s' "$matches" | while IFS= read -r re; do
  printf '%s\n' "$out" | grep -Eq -- "$re" || { echo "expect_run.sh: no line matches '$re'" >&2; exit 1; }
done || status=1
printf '%s' "$rejects" | while IFS= read -r re; do
  if printf '%s\n' "$out" | grep -Eq -- "$re"; then
    echo "expect_run.sh: a line matches '$re'" >&2
    exit 1
  fi
done || status=1
exit $status
