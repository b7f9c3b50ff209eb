"""Which words the dialogue knows, and which words are English at all (to tell gibberish from requests
the robot cannot do).

ROS-free. English words come from the pronunciation dictionary that PyPI's pocketsphinx ships (CMUdict,
about 130,000 words), loaded on first use; without pocketsphinx every word counts as English.
"""
import functools
import os

from .lexicon import (COLOR_SYNONYMS, COLORS, DIRECTION_WORDS, FILLER_PHRASES, NUMBER_WORDS, ORDINAL_WORDS,
                      OTHER_THINGS, REGION_WORDS, SIDE_WORDS, TYPE_WORDS, UNIT_WORDS)

__all__ = ["KNOWN_WORDS", "is_english_word"]

_FUNCTION_WORDS = """
a an the this that these those it its them their there here you your me my i we us our he she they
to of in on at by for from with into onto over under behind near next beside between through around along
and or then after before when once while until as if so but not no yes
is are was were be been am do does did have has had can could would will shall should may might must
what where which who how why many much any some all every each both either one ones other another more most
go goes going went gone drive driving move moving head heading navigate get travel proceed walk roll come
coming return returning approach approaching reach visit visiting find inspect check take bring steer step
turn back reverse explore exploring exploration search scout survey look map tour patrol stop halt cancel
abort resume continue tell report show let pause wait freeze carry keep sweep advance retreat say list
describe name count give stay hold stand still enough never mind forget
start starting beginning base home origin entrance point spot place location position waypoint marker click
clicked selected marked highlighted pointed showed
area everything anything something nothing whole entire complete side end hand front rear left right
ahead forward forwards backward backwards straight up down around round
closest nearest farthest furthest close far nearby
seen found saw see discovered detected spotted noticed located know doing plan task status mission goal job
busy idle done finished working happening
metre metres meter meters bit little few tad slightly half point
shortest fastest quickest widest wide safest safe broadest route path way passage passages
now please robot
"""

KNOWN_WORDS = frozenset(
    _FUNCTION_WORDS.split() + list(TYPE_WORDS) + list(COLORS) + list(COLOR_SYNONYMS) + list(SIDE_WORDS)
    + list(DIRECTION_WORDS) + list(REGION_WORDS) + list(NUMBER_WORDS) + list(ORDINAL_WORDS) + list(UNIT_WORDS)
    + [w for p in FILLER_PHRASES for w in p.split()] + list(OTHER_THINGS))


@functools.lru_cache(maxsize=1)
def _english():
    try:
        import pocketsphinx
    except ImportError:
        return None
    path = os.path.join(pocketsphinx.get_model_path(), "en-us", "cmudict-en-us.dict")
    if not os.path.exists(path):
        path = os.path.join(pocketsphinx.get_model_path(), "cmudict-en-us.dict")
    words = set()
    try:
        with open(path, encoding="utf-8", errors="replace") as f:
            for line in f:
                head = line.split(" ", 1)[0]
                words.add(head.split("(", 1)[0])
    except OSError:
        return None
    return frozenset(words)


def is_english_word(word):
    """True when the word is in the English pronunciation dictionary (or when no dictionary is installed)."""
    english = _english()
    return english is None or word in english or word.isdigit()
