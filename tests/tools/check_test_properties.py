#!/usr/bin/python3
"""Checks the ctest suite's structure (ctest --show-only=json-v1 of a build folder), so that every
label and every test runs alone:
- every test has a label;
- a test that needs another test's output requires that test's fixture (FIXTURES_REQUIRED), so
  ctest runs the setup first under -L and -R; DEPENDS alone only orders tests that were selected
  anyway;
- every required fixture has a setup test;
- no test passes on PASS_REGULAR_EXPRESSION, which ignores the exit code (tools/expect_run.sh
  checks both).
    check_test_properties.py BUILD_DIR | FILE.json   (FILE.json: that listing, saved)"""
import json
import subprocess
import sys


def props(test):
    return {p["name"]: p["value"] for p in test.get("properties", [])}


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    if sys.argv[1].endswith(".json"):
        out = open(sys.argv[1]).read()
    else:
        out = subprocess.run(["ctest", "--test-dir", sys.argv[1], "--show-only=json-v1"],
                             check=True, capture_output=True, text=True).stdout
    tests = {t["name"]: props(t) for t in json.loads(out)["tests"]}
    setups = {}
    for name, p in tests.items():
        for f in p.get("FIXTURES_SETUP", []):
            setups.setdefault(f, []).append(name)
    errors = []
    for name, p in tests.items():
        if not p.get("LABELS"):
            errors.append(f"{name}: no label")
        if "PASS_REGULAR_EXPRESSION" in p:
            errors.append(f"{name}: PASS_REGULAR_EXPRESSION ignores the exit code")
        required = p.get("FIXTURES_REQUIRED", [])
        for f in required:
            if f not in setups:
                errors.append(f"{name}: fixture '{f}' has no setup test")
        for d in p.get("DEPENDS", []):
            if not set(tests.get(d, {}).get("FIXTURES_SETUP", [])) & set(required):
                errors.append(f"{name}: DEPENDS on {d} without requiring its fixture")
    for e in errors:
        print(f"check_test_properties: {e}")
    print(f"check_test_properties: {len(tests)} tests, {len(setups)} fixtures, "
          f"{len(errors)} problems")
    sys.exit(1 if errors else 0)


if __name__ == "__main__":
    main()
