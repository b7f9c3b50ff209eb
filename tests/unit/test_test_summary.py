"""tools/test_summary.py: counting JUnit results, and catkin_ws_setup.sh's argument handling."""
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / 'tools'))

import test_summary  # noqa: E402

JUNIT = """<?xml version="1.0"?>
<testsuite>
  <testcase classname="a" name="ok"/>
  <testcase classname="a" name="bad"><failure message="x"/></testcase>
  <testcase classname="a" name="broken"><error message="y"/></testcase>
  <testcase classname="a" name="later"><skipped/></testcase>
</testsuite>
"""


def test_counts_passed_failed_skipped(tmp_path):
    (tmp_path / 'r.xml').write_text(JUNIT)
    passed, failed, skipped, names = test_summary.count_results(tmp_path / 'r.xml')
    assert (passed, failed, skipped) == (1, 2, 1)
    assert names == [('a.bad', 'x'), ('a.broken', 'y')]


def test_failure_reason_is_the_tail_of_message_and_text(tmp_path):
    (tmp_path / 'r.xml').write_text('<testsuite><testcase classname="c" name="t"><failure message="boom">'
                                    'Traceback\n  line 1\n  line 2\nAssertionError: 3 != 4\n</failure>'
                                    '</testcase></testsuite>')
    _, _, _, names = test_summary.count_results(tmp_path / 'r.xml')
    assert names[0][0] == 'c.t'
    assert names[0][1].splitlines()[-1].strip() == 'AssertionError: 3 != 4'
    out = subprocess.run([sys.executable, str(ROOT / 'tools' / 'test_summary.py'), str(tmp_path)],
                         capture_output=True, text=True)
    assert 'FAILED: c.t' in out.stdout and 'AssertionError: 3 != 4' in out.stdout


def test_failure_reason_keeps_rosunits_first_line():
    text = ('False is not true : error(unknown_robot_position)\n  File "a.py", line 57\n    yield\n'
            '  File "b.py", line 42, in test\n    self.assertTrue(reply.accepted)\n')
    problem = test_summary.ET.fromstring('<failure>%s</failure>' % text)
    reason = test_summary.reason_of(problem)
    assert reason.splitlines()[0] == 'False is not true : error(unknown_robot_position)'
    assert reason.splitlines()[-1].strip() == 'self.assertTrue(reply.accepted)'


def test_unreadable_file_counts_as_failure(tmp_path):
    (tmp_path / 'r.xml').write_text('<testsuite><testcase')
    assert test_summary.count_results(tmp_path / 'r.xml')[1] == 1


def test_rostest_wrapper_counts_only_its_failures(tmp_path):
    wrapper = tmp_path / 'rostest-integration_smoke.xml'
    wrapper.write_text(JUNIT)
    assert test_summary.is_rostest_wrapper(wrapper)
    assert not test_summary.is_rostest_wrapper(tmp_path / 'rosunit-smoke.xml')
    passed, failed, skipped, _ = test_summary.count_results(wrapper, failures_only=True)
    assert (passed, failed, skipped) == (0, 2, 0)


def test_summary_line_and_exit_status(tmp_path):
    (tmp_path / 'r.xml').write_text(JUNIT)
    out = subprocess.run([sys.executable, str(ROOT / 'tools' / 'test_summary.py'), str(tmp_path)],
                         capture_output=True, text=True)
    assert out.stdout.splitlines()[-1] == '1 passed, 2 failed, 1 skipped'
    assert out.returncode == 1


def test_no_tests_is_a_failure(tmp_path):
    out = subprocess.run([sys.executable, str(ROOT / 'tools' / 'test_summary.py'), str(tmp_path)],
                         capture_output=True, text=True)
    assert out.stdout.strip() == '0 passed, 0 failed'
    assert out.returncode == 1


def test_setup_script_rejects_bad_arguments():
    for args in (['bogus'], ['test', 'demo'], ['--duration', 'x', 'demo'], ['--duration', '5']):
        out = subprocess.run(['bash', str(ROOT / 'catkin_ws_setup.sh')] + args, capture_output=True, text=True)
        assert out.returncode == 2, args
        assert 'usage:' in out.stderr
