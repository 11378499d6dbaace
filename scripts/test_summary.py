#!/usr/bin/env python3
"""Sum the JUnit XML files catkin wrote and print 'N passed, N failed' as the last line.

Exit status 1 when any test failed or errored, or when no result was found at all."""
import os
import sys
import xml.etree.ElementTree as ET


def suites(root):
    if root.tag == "testsuite":
        yield root
    for s in root.iter("testsuite"):
        if s is not root:
            yield s


def main(result_dir):
    passed = failed = skipped = 0
    failures = []
    for dirpath, _, files in os.walk(result_dir):
        for name in sorted(files):
            if not name.endswith(".xml"):
                continue
            path = os.path.join(dirpath, name)
            try:
                root = ET.parse(path).getroot()
            except ET.ParseError as e:
                failed += 1
                failures.append("%s: unreadable result (%s)" % (path, e))
                continue
            leaf_suites = [s for s in suites(root) if s.find("testcase") is not None]
            if not leaf_suites and root.get("tests") is not None:
                # A result file with counts but no test cases (e.g. a missing-result marker).
                f = int(root.get("failures", 0)) + int(root.get("errors", 0))
                if f:
                    failed += f
                    failures.append("%s: %d failure(s)" % (path, f))
                continue
            for suite in leaf_suites:
                for case in suite.findall("testcase"):
                    label = "%s.%s" % (case.get("classname", "?"), case.get("name", "?"))
                    if case.find("failure") is not None or case.find("error") is not None:
                        failed += 1
                        failures.append(label)
                    elif case.find("skipped") is not None:
                        skipped += 1
                    else:
                        passed += 1
    for f in failures:
        print("FAILED: " + f)
    if passed + failed == 0:
        print("no test results found under %s" % result_dir)
        failed = 1
    line = "%d passed, %d failed" % (passed, failed)
    if skipped:
        line += ", %d skipped" % skipped
    print(line)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else "build/test_results"))
