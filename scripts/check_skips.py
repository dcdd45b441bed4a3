#!/usr/bin/python3
"""Fails a test run on a skip that does not say why: reads ctest's JUnit file (ctest
--output-junit FILE) and lists every test that did not run. A skipped test is explained when its
output has a line with "cannot run here: <reason>" (tests skip through GTEST_SKIP() << "cannot
run here: ..."); a skip without one, and a disabled test, fail the run. Exit 0 when every test
ran or every skip is explained, 1 otherwise.
    check_skips.py JUNIT.xml"""
import re
import sys
import xml.etree.ElementTree as ET

REASON = re.compile(r"cannot run here: (\S.*)")


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    try:
        cases = ET.parse(sys.argv[1]).getroot().iter("testcase")
    except (OSError, ET.ParseError) as e:
        sys.exit(f"check_skips: cannot read {sys.argv[1]}: {e}")
    ran = explained = 0
    unexplained = []
    for case in cases:
        name, status = case.get("name"), case.get("status")
        if status in ("run", "fail"):
            ran += 1
            continue
        out = case.findtext("system-out") or ""
        m = REASON.search(out) if status == "notrun" else None
        if m:
            explained += 1
            print(f"check_skips: {name} skipped: {m.group(1).strip()}")
        else:
            why = "disabled" if status == "disabled" else "no 'cannot run here:' reason"
            unexplained.append(f"{name} ({status}: {why})")
    for u in unexplained:
        print(f"check_skips: unexplained skip: {u}")
    print(f"check_skips: {ran} ran, {explained} skipped with a reason, "
          f"{len(unexplained)} skipped without one")
    sys.exit(1 if unexplained else 0)


if __name__ == "__main__":
    main()
