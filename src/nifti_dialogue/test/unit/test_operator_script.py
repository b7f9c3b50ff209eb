from pathlib import Path

import pytest

from nifti_dialogue.operator_script import ScriptError, ScriptPlayer, load_script, parse_script

DEFAULT = Path(__file__).resolve().parents[4] / "launch" / "operator" / "explore_and_report.yaml"


def play(player, events, until=200.0, step=0.5):
    """Runs the player over simulated time; events: {time: ("report", type) | ("idle", bool)}; returns
    [(time, said)] and the time it was done."""
    said, idle, t = [], True, 0.0
    while t <= until:
        for kind, value in events.get(t, ()):
            if kind == "report":
                player.reported(value)
            elif kind == "idle":
                idle = value
        turn = player.next_turn(t, idle)
        if turn is not None:
            said.append((t, turn.say))
            player.answered()
            idle = False if turn.say != "what do you see" else idle   # a task keeps the robot busy
        elif player.done(t, idle):
            return said, t
        t += step
    return said, None


def test_the_default_script_plays_the_papers_mission():
    player = ScriptPlayer(load_script(DEFAULT), idle_settle=2.0)
    events = {40.0: [("report", "container")], 60.0: [("report", "car")], 90.0: [("idle", True)],
              300.0: [("idle", True)], 330.0: [("idle", True)]}
    said, done = play(player, events, until=400.0)
    texts = [s for _, s in said]
    assert texts == ["explore the area and tell me what you find", "stop and go behind the car",
                     "continue exploring", "go back to the start"]
    times = [t for t, _ in said]
    assert times[0] == 0.0 and times[1] == 60.0          # after the car report, not the container's
    assert times[2] == 92.0 and times[3] == 302.0        # idle for idle_settle after the task ended
    assert done == 332.0


def test_without_a_car_report_the_default_script_moves_on_once_the_robot_is_done():
    player = ScriptPlayer(load_script(DEFAULT), idle_settle=2.0)
    events = {40.0: [("report", "container")], 90.0: [("idle", True)], 300.0: [("idle", True)],
              350.0: [("idle", True)]}
    said, done = play(player, events, until=400.0)
    assert said == [(0.0, "explore the area and tell me what you find"), (92.0, "continue exploring"),
                    (302.0, "go back to the start")]
    assert player.skipped == [1] and done == 352.0


def test_skip_when_idle_goes_with_at_or_after_report_only():
    with pytest.raises(ScriptError, match="skip_when_idle"):
        parse_script("turns:\n- {say: go, when_idle: true, skip_when_idle: true}\n")
    with pytest.raises(ScriptError, match="skip_when_idle"):
        parse_script("turns:\n- {say: go, at: 1, skip_when_idle: yes please}\n")
    assert parse_script("turns:\n- {say: go, at: 5, skip_when_idle: true}\n")[0].skip_when_idle


def test_report_triggers_count_reports_of_their_type():
    turns = parse_script("turns:\n- {say: first, after_report: car}\n- {say: second, after_report: car}\n")
    player = ScriptPlayer(turns)
    player.reported("car")
    assert player.next_turn(0.0, True).say == "first"
    assert player.next_turn(1.0, True) is None           # not answered yet
    player.answered()
    assert player.next_turn(2.0, True) is None           # waits for a second car
    player.reported("car")
    assert player.next_turn(3.0, True).say == "second"


def test_idle_counts_only_after_the_answer_and_delay_waits():
    turns = parse_script("turns:\n- {say: go, at: 1}\n- {say: back, when_idle: true, delay: 3}\n")
    player = ScriptPlayer(turns, idle_settle=2.0)
    assert player.next_turn(0.0, True) is None
    assert player.next_turn(1.0, True).say == "go"
    assert player.next_turn(5.0, True) is None           # idle, but the robot has not answered
    player.answered()
    assert player.next_turn(5.5, True) is None
    assert player.next_turn(7.5, True) is None           # idle 2 s: the trigger holds, now the delay
    assert player.next_turn(10.4, True) is None
    assert player.next_turn(10.5, True).say == "back"
    assert "answer" in player.waiting_for and not player.done(20.0, True)


@pytest.mark.parametrize("text, message", [
    ("turns: []", "non-empty list"),
    ("- say: hi", "mapping"),
    ("turns:\n- {say: hi}", "exactly one trigger"),
    ("turns:\n- {say: hi, at: 1, when_idle: true}", "exactly one trigger"),
    ("turns:\n- {say: '', at: 1}", "`say`"),
    ("turns:\n- {say: hi, at: -1}", "`at` must be a number"),
    ("turns:\n- {say: hi, at: .nan}", "`at` must be a number"),
    ("turns:\n- {say: hi, after_report: 'shell(x)'}", "object type"),
    ("turns:\n- {say: hi, when_idle: yes please}", "`when_idle` must be true"),
    ("turns:\n- {say: hi, at: 1, point: [1, .inf]}", "`point`"),
    ("turns:\n- {say: hi, at: 1, colour: red}", "unknown keys colour"),
    ("turns: [", "not YAML"),
])
def test_malformed_scripts_are_refused_with_the_turn_and_the_reason(text, message):
    with pytest.raises(ScriptError, match=message):
        parse_script(text)
