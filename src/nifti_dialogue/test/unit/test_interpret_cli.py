"""The interpret command line tool: one JSON line per utterance, fresh or one conversation, bad files."""
import json
import subprocess
import sys
from pathlib import Path

SCRIPT = Path(__file__).resolve().parents[2] / "scripts" / "interpret"
KB = {"robot": {"x": 0.0, "y": 0.0, "yaw": 0.0, "region": 1}, "start_region": 1,
      "regions": [{"id": 1, "x": 0.0, "y": 0.0}, {"id": 2, "x": 8.0, "y": 0.0}],
      "objects": [{"id": "car_1", "type": "car", "color": "red", "x": 5.0, "y": 2.0, "region": 2},
                  {"id": "car_2", "type": "car", "color": "blue", "x": 6.0, "y": -2.0, "region": 2}]}


def run(tmp_path, *args, stdin=None):
    kb = tmp_path / "kb.json"
    kb.write_text(json.dumps(KB))
    out = subprocess.run([sys.executable, str(SCRIPT), "--kb", str(kb), *args], input=stdin, capture_output=True,
                         text=True, timeout=60)
    return out.returncode, [json.loads(line) for line in out.stdout.splitlines()], out.stderr


def test_arguments_are_fresh_conversations(tmp_path):
    rc, lines, _ = run(tmp_path, "go to the car", "the red one")
    assert rc == 0 and [line["kind"] for line in lines] == ["clarify", "clarify"]
    assert lines[0]["utterance"] == "go to the car" and lines[0]["say"].endswith("?")
    assert lines[1]["say"] == "What should I do with the red car?"  # no verb: the robot asks, never guesses


def test_conversation_from_stdin(tmp_path):
    rc, lines, _ = run(tmp_path, "--conversation", stdin="go behind the car\nthe blue one\nwhere is it\n")
    assert rc == 0
    assert [line["kind"] for line in lines] == ["clarify", "task", "query"]
    assert lines[1]["task"] == "approach_object" and lines[1]["arguments"] == ["car_2", "back"]
    assert lines[2]["query"] == "where" and "blue car" in lines[2]["say"]


def test_point_and_selected(tmp_path):
    _, lines, _ = run(tmp_path, "--point", "3.5", "-1", "go here")
    assert lines[0]["task"] == "go_here" and lines[0]["arguments"] == ["3.5", "-1.0"]
    _, lines, _ = run(tmp_path, "--selected", "car_1", "approach it from the right")
    assert lines[0]["arguments"] == ["car_1", "right"]


def test_bad_knowledge_base_is_an_error_not_a_traceback(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text('{"objects": [{"type": "car"}]}')
    out = subprocess.run([sys.executable, str(SCRIPT), "--kb", str(bad), "stop"], capture_output=True, text=True)
    assert out.returncode == 2 and "no id" in out.stderr and "Traceback" not in out.stderr
