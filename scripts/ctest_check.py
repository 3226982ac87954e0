"""Fails a test run that ctest calls green but that did not run every test
(issue 19, part 7): ctest exits 0 when tests are skipped (SKIP_RETURN_CODE,
SKIP_REGULAR_EXPRESSION, which GoogleTest's GTEST_SKIP matches) or disabled,
and a machine where setup half-failed then looks like a passing one. Reads
the JUnit file `ctest --output-junit` writes and names every test that did
not run, with ctest's reason and the test's first line of output.
Usage: ctest_check.py JUNIT.xml   (exit 0: every test ran and passed)"""
import sys
import xml.etree.ElementTree as ET


def main():
    if len(sys.argv) != 2:
        print(__doc__)
        return 2
    path = sys.argv[1]
    try:
        suite = ET.parse(path).getroot()
    except (OSError, ET.ParseError) as e:
        print(f"ctest_check: cannot read ctest's JUnit file {path}: {e}")
        return 1
    cases = suite.findall("testcase")
    not_run, failed = [], []
    for c in cases:
        status = c.get("status", "?")
        if status == "run":
            continue
        if status == "fail":
            failed.append(c.get("name"))
            continue
        skipped = c.find("skipped")
        why = skipped.get("message", "") if skipped is not None else ""
        out = (c.findtext("system-out") or "").strip().splitlines()
        first = next((line for line in out if "SKIP" in line.upper()), out[0] if out else "")
        not_run.append(f"{c.get('name')} ({status}{': ' + why if why else ''}){': ' + first if first else ''}")
    declared = int(suite.get("tests", "-1"))
    errors = []
    if not cases:
        errors.append("no tests ran")
    if declared != len(cases):
        errors.append(f"the file declares {declared} tests but lists {len(cases)}")
    for e in errors:
        print(f"ctest_check: {e} ({path})")
    if not_run:
        print(f"ctest_check: {len(not_run)} of {len(cases)} tests did not run "
              "(a missing tool is a failure, not a skip):")
        for n in not_run:
            print(f"  {n}")
    if failed:
        print(f"ctest_check: {len(failed)} of {len(cases)} tests failed: {', '.join(failed)}")
    if errors or not_run or failed:
        return 1
    print(f"ctest_check: all {len(cases)} tests ran and passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
