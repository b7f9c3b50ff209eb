#!/usr/bin/env python3
"""Print one 'N passed, N failed' line over all JUnit XML result files below a folder.

Exit status: 0 when nothing failed and at least one test ran, 1 otherwise.
"""
import sys
import xml.etree.ElementTree as ET
from pathlib import Path


def reason_of(problem, tail=4):
    """A failure's message (rosunit puts it on the text's first line) and the last lines of its text (the
    traceback's end), for a log's tail."""
    lines = [line.rstrip() for line in (problem.text or '').strip().splitlines() if line.strip()]
    message = (problem.get('message') or '').strip()
    kept = ([message] if message else lines[:1]) + lines[-tail:]
    return '\n    '.join(dict.fromkeys(kept)) if kept else '(no message)'


def count_results(path, failures_only=False):
    """(passed, failed, skipped, [(failed test name, its reason)]) in one JUnit XML file."""
    passed = failed = skipped = 0
    names = []
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as err:
        return 0, 1, 0, [(str(path), 'unreadable result file: %s' % err)]
    for case in root.iter('testcase'):
        name = '%s.%s' % (case.get('classname', ''), case.get('name', ''))
        problem = case.find('failure')
        if problem is None:
            problem = case.find('error')
        if problem is not None:
            failed += 1
            names.append((name, reason_of(problem)))
        elif failures_only:
            continue
        elif case.find('skipped') is not None:
            skipped += 1
        else:
            passed += 1
    return passed, failed, skipped, names


def is_rostest_wrapper(path):
    """rostest's own file holds one case per test node: it fails when the node gave no results.

    The node's cases are in rosunit-*.xml beside it, so the wrapper counts only for its failures."""
    return Path(path).name.startswith('rostest-')


def main(argv):
    if len(argv) != 2:
        print('usage: test_summary.py RESULTS_DIR', file=sys.stderr)
        return 2
    total_passed = total_failed = total_skipped = 0
    failed_names = []
    for path in sorted(Path(argv[1]).rglob('*.xml')):
        passed, failed, skipped, names = count_results(path, failures_only=is_rostest_wrapper(path))
        total_passed += passed
        total_failed += failed
        total_skipped += skipped
        failed_names += names
    for name, reason in failed_names:
        print('FAILED: %s\n    %s' % (name, reason))
    line = '%d passed, %d failed' % (total_passed, total_failed)
    if total_skipped:
        line += ', %d skipped' % total_skipped
    print(line)
    return 0 if total_failed == 0 and total_passed > 0 else 1


if __name__ == '__main__':
    sys.exit(main(sys.argv))
