"""The speech grammar: built from the knowledge's vocabulary, phrase-based, parsed by pocketsphinx, every
word in the dictionary, regenerated only when the vocabulary changes."""
import logging
import re
from pathlib import Path

import pytest
import yaml

from nifti_dialogue import grammar, lexicon
from nifti_dialogue.kb import Knowledge

pocketsphinx = pytest.importorskip("pocketsphinx")

DATA = Path(__file__).resolve().parents[1] / "data"
KB = {"robot": {"x": 0.0, "y": 0.0, "yaw": 0.0, "region": 1}, "start_region": 1,
      "regions": [{"id": 1, "x": 0.0, "y": 0.0}, {"id": 3, "x": 8.0, "y": 0.0}, {"id": 21, "x": 8.0, "y": 9.0}],
      "objects": [{"id": "car_1", "type": "car", "color": "red", "x": 5.0, "y": 2.0},
                  {"id": "container_1", "type": "container", "color": "yellow", "x": 6.0, "y": -2.0}]}


def kb(**changes):
    data = {k: list(v) if isinstance(v, list) else v for k, v in KB.items()}
    data.update(changes)
    return Knowledge.from_json(data)


@pytest.fixture(scope="module")
def decoder():
    return pocketsphinx.Decoder(lm=None, loglevel="FATAL")


def fsg(decoder, text):
    return decoder.parse_jsgf(text)


def test_grammar_parses_and_accepts_commands(decoder):
    g = fsg(decoder, grammar.build_grammar(kb()))
    for sentence in ("go to the red car", "approach the yellow container from the left", "explore region three",
                     "go to region twenty one", "move forward two metres", "back up a little",
                     "move left one and a half metres", "stop", "cancel the task", "resume", "come back", "go home",
                     "return to the start", "turn left", "where is the red car", "how many cars have you seen",
                     "what have you seen", "where are you", "what are you doing", "what is your plan",
                     "the red one", "the second one", "please go to the closest car", "go here",
                     "go to this point", "approach it", "go to the car near the container",
                     "go behind the red vehicle", "go to the red car and then explore",
                     "can you drive to the yellow box please", "go to the car on your left"):
        assert g.accept(sentence), sentence
    for fragment in ("go", "go to the", "what do", "go to the red", "red car go", "the the car"):
        assert not g.accept(fragment), fragment


def test_only_the_knowledge_colours_and_regions(decoder):
    g = fsg(decoder, grammar.build_grammar(kb()))
    assert not g.accept("go to the blue car")  # no blue object known
    assert not g.accept("go to region two")  # no region 2
    words = grammar.vocabulary(kb())
    assert {"red", "yellow", "car", "container", "one", "three", "twenty"} <= words
    assert not {"blue", "green", "purple"} & words
    assert {"vehicle", "truck", "box", "crate"} <= words  # the lexicon's words for the known types


def test_every_word_is_in_the_dictionary():
    words = grammar.vocabulary(kb())
    assert len(words) > 150
    assert grammar.missing_words(words) == []


def test_unknown_words_are_dropped_with_a_warning(decoder, caplog):
    odd = kb(objects=KB["objects"] + [{"id": "car_2", "type": "car", "color": "zorbled", "x": 1, "y": 1}])
    with caplog.at_level(logging.WARNING, logger="nifti_dialogue.grammar"):
        text = grammar.build_grammar(odd)
    assert "zorbled" not in text and "zorbled" in caplog.text
    assert fsg(decoder, text).accept("go to the red car")


def test_a_dictionary_without_a_word_drops_only_that_alternative(decoder):
    known = set(grammar.dictionary()) - {"navigate"}
    text = grammar.build_grammar(kb(), dictionary_words=known)
    g = fsg(decoder, text)
    assert "navigate" not in text and g.accept("drive to the red car") and not g.accept("navigate to the red car")


def test_key_changes_only_with_the_vocabulary():
    base = grammar.grammar_key(kb())
    assert grammar.grammar_key(kb()) == base  # stable
    moved = kb(objects=[dict(o, x=o["x"] + 3.0) for o in KB["objects"]])
    assert grammar.grammar_key(moved) == base  # same words: no rebuild
    same_colour = kb(objects=KB["objects"] + [{"id": "car_2", "type": "car", "color": "red", "x": 9, "y": 9}])
    assert grammar.grammar_key(same_colour) == base
    blue = kb(objects=KB["objects"] + [{"id": "car_2", "type": "car", "color": "blue", "x": 9, "y": 9}])
    region = kb(regions=KB["regions"] + [{"id": 7, "x": 3.0, "y": 3.0}])
    keys = {base, grammar.grammar_key(blue), grammar.grammar_key(region)}
    assert len(keys) == 3
    assert "blue" in grammar.vocabulary(blue) and "seven" in grammar.vocabulary(region)


def test_empty_knowledge_still_gives_a_grammar(decoder):
    for empty in (None, Knowledge()):
        g = fsg(decoder, grammar.build_grammar(empty))
        assert g.accept("explore") and g.accept("stop") and g.accept("how many cars have you seen")
        assert g.accept("go to the car") and not g.accept("go to region one")
        assert grammar.knowledge_words(empty)["colors"] == []


def test_region_numbers_are_words():
    words = grammar.knowledge_words(kb(regions=[{"id": 0, "x": 0, "y": 0}, {"id": 105, "x": 1, "y": 1}]))
    assert words["region_numbers"] == ["zero", lexicon.number_words(105)] == ["zero", "one hundred five"]


def test_phrase_based_rules():
    rules = grammar.grammar_rules(kb())
    # noun phrases and verb phrases are rules used by many others, not whole sentences
    uses = {name: sum("<%s>" % name in alt for alts in rules.values() for alt in alts) for name in rules}
    assert uses["object"] >= 8 and uses["region"] >= 5 and uses["distance"] >= 3 and uses["color"] >= 4
    assert {"opening", "closing", "task", "query", "control", "answer", "relation", "side_of"} <= set(rules)
    assert len(rules[grammar.ROOT_RULE]) == 1
    assert set(re.findall(r"<(\w+)>", rules[grammar.ROOT_RULE][0])) == {"NULL", "opening", "content", "closing"}


def test_benchmark_commands_are_in_their_grammar(decoder):
    data = yaml.safe_load((DATA / "asr_commands.yaml").read_text())
    g = fsg(decoder, grammar.build_grammar(Knowledge.from_json(data["knowledge"])))
    assert len(data["commands"]) >= 60
    missing = [c["text"] for c in data["commands"] if not g.accept(c["text"])]
    assert missing == []
    assert not any(g.accept(t) for t in data["out_of_grammar"])
