"""The words the dialogue understands: object types and colours, sides, directions, numbers, fillers.

ROS-free. The understanding (`understanding.py`) and the speech grammar (`grammar.py`) both read these tables,
so a word added here is understood when typed and when spoken.
"""
import re

__all__ = ["OBJECT_TYPES", "TYPE_WORDS", "COLORS", "SIDE_WORDS", "DIRECTION_WORDS", "REGION_WORDS",
           "NUMBER_WORDS", "ORDINAL_WORDS", "FILLER_PHRASES", "DEFAULT_SMALL_MOVE", "UNIT_WORDS",
           "parse_number", "number_words", "normalize_words"]

# Object types the robot's detectors know, with the words an operator may use for them. A word that names
# no known type but a thing ("truck" is a car here; "tree" is not known) is refused as an unknown type.
TYPE_WORDS = {
    "car": "car", "cars": "car", "vehicle": "car", "vehicles": "car", "automobile": "car", "automobiles": "car",
    "auto": "car", "autos": "car", "truck": "car", "trucks": "car", "van": "car", "vans": "car",
    "container": "container", "containers": "container", "box": "container", "boxes": "container",
    "crate": "container", "crates": "container",
    "object": None, "objects": None, "thing": None, "things": None, "item": None, "items": None,
}
OBJECT_TYPES = ("car", "container")
# Types other robots detect that ours does not: named so that the refusal can say so.
OTHER_THINGS = ("person", "people", "victim", "victims", "man", "woman", "tree", "trees", "barrel", "barrels",
                "door", "doors", "wall", "walls", "window", "windows", "helicopter", "bike", "bicycle", "dog",
                "cat", "fire", "table", "chair", "sign", "pole", "rock", "rocks", "building", "house", "motorbike",
                "motorcycle", "bus", "train", "plane", "boat", "ball", "unicorn", "dragon", "elephant")

COLORS = ("red", "blue", "green", "yellow", "white", "black", "grey", "orange", "silver", "brown", "purple",
          "pink")
COLOR_SYNONYMS = {"gray": "grey", "violet": "purple"}

SIDE_WORDS = {"front": "front", "back": "back", "rear": "back", "behind": "back", "left": "left", "right": "right"}
IMPOSSIBLE_SIDES = ("above", "over", "under", "underneath", "below", "beneath", "inside", "into", "top", "bottom",
                    "through", "on top", "within")

DIRECTION_WORDS = {"forward": "forward", "forwards": "forward", "ahead": "forward", "straight": "forward",
                   "back": "back", "backward": "back", "backwards": "back", "reverse": "back", "left": "left",
                   "right": "right"}

REGION_WORDS = ("room", "region", "area", "node", "zone", "place", "part", "section", "rooms", "regions", "areas",
                "nodes", "zones", "places")

DEFAULT_SMALL_MOVE = 1.0
"""m: "a bit", "a little", "a few steps", or a move without a distance."""

UNIT_WORDS = {"m": 1.0, "meter": 1.0, "meters": 1.0, "metre": 1.0, "metres": 1.0, "cm": 0.01,
              "centimeter": 0.01, "centimeters": 0.01, "centimetre": 0.01, "centimetres": 0.01, "step": 0.5,
              "steps": 0.5, "foot": 0.3048, "feet": 0.3048}

_UNITS = {"zero": 0, "oh": 0, "one": 1, "two": 2, "three": 3, "four": 4, "five": 5, "six": 6, "seven": 7,
          "eight": 8, "nine": 9, "ten": 10, "eleven": 11, "twelve": 12, "thirteen": 13, "fourteen": 14,
          "fifteen": 15, "sixteen": 16, "seventeen": 17, "eighteen": 18, "nineteen": 19}
_TENS = {"twenty": 20, "thirty": 30, "forty": 40, "fifty": 50, "sixty": 60, "seventy": 70, "eighty": 80,
         "ninety": 90}
NUMBER_WORDS = dict(_UNITS, **_TENS, hundred=100)

ORDINAL_WORDS = {"first": 1, "second": 2, "third": 3, "fourth": 4, "fifth": 5, "sixth": 6, "seventh": 7,
                 "eighth": 8, "ninth": 9, "tenth": 10, "1st": 1, "2nd": 2, "3rd": 3, "4th": 4, "5th": 5,
                 "6th": 6, "7th": 7, "8th": 8, "9th": 9, "10th": 10, "last": -1}

# Politeness and filler: removed before parsing (longest first), so that they never change the meaning.
FILLER_PHRASES = sorted([
    "please", "kindly", "can you", "could you", "would you", "will you", "would you mind", "can u", "could u",
    "i want you to", "i would like you to", "i'd like you to", "i need you to", "you should", "you must",
    "you need to", "try to", "go ahead and", "now", "right now", "immediately", "quickly", "slowly",
    "okay", "ok", "hey", "hi", "hello", "robot", "nifti", "thanks", "thank you", "just", "for me", "alright",
    "all right", "well", "um", "uh", "so", "yes", "carefully", "again"], key=lambda p: -len(p.split()))

_CONTRACTIONS = {"what's": "what is", "where's": "where is", "who's": "who is", "it's": "it is",
                 "that's": "that is", "there's": "there is", "i'd": "i would", "you've": "you have",
                 "i've": "i have", "don't": "do not", "doesn't": "does not", "didn't": "did not",
                 "can't": "cannot", "won't": "will not", "let's": "let us", "you're": "you are",
                 "how's": "how is", "car's": "car", "container's": "container", "vehicle's": "vehicle",
                 "box's": "box", "they're": "they are", "here's": "here is", "isn't": "is not"}

_TOKEN = re.compile(r"[,;!?]|\.(?!\d)|[a-z]+_\d+|\d+(?:\.\d+)?(?:st|nd|rd|th|m|cm)?|[a-z]+(?:'[a-z]+)?")


def normalize_words(text, breaks=False):
    """Lower-case word tokens of ASCII text: contractions expanded, digits kept, punctuation dropped
    ("," for each , ; ! ? or full stop with `breaks`); "2m" -> ["2", "m"], "twenty-one" -> ["twenty", "one"]."""
    out = []
    for tok in _TOKEN.findall(text.lower().replace("-", " ")):
        if tok in ",;!?.":
            if breaks and out and out[-1] != ",":
                out.append(",")
        elif tok in _CONTRACTIONS:
            out.extend(_CONTRACTIONS[tok].split())
        elif tok.endswith("'s"):
            out.append(tok[:-2])
        elif re.fullmatch(r"\d+(?:\.\d+)?(?:m|cm)", tok):
            number = re.match(r"\d+(?:\.\d+)?", tok).group(0)
            out.extend([number, tok[len(number):]])
        else:
            out.append(tok.replace("'", ""))
    return out


def parse_number(words, i):
    """A number starting at words[i]: digits ("12", "1.5") or words ("twelve", "twenty one", "one and a half",
    "half a", "a", "one point five"); (value, words used) or (None, 0)."""
    if i >= len(words):
        return None, 0
    w = words[i]
    if re.fullmatch(r"\d+(?:\.\d+)?", w):
        value, n = float(w), 1
    elif w == "half" and i + 1 < len(words) and words[i + 1] in ("a", "an"):
        return 0.5, 2
    elif w in ("a", "an") and i + 1 < len(words) and words[i + 1] in UNIT_WORDS:
        return 1.0, 1
    elif w in _TENS:
        value, n = float(_TENS[w]), 1
        if i + 1 < len(words) and words[i + 1] in _UNITS and 0 < _UNITS[words[i + 1]] < 10:
            value, n = value + _UNITS[words[i + 1]], 2
    elif w in _UNITS and w != "oh":
        value, n = float(_UNITS[w]), 1
        if i + 1 < len(words) and words[i + 1] == "hundred":
            value, n = value * 100, 2
    elif w == "hundred":
        value, n = 100.0, 1
    else:
        return None, 0
    j = i + n
    if j + 1 < len(words) and words[j] == "point" and words[j + 1] in _UNITS:
        digits = ""
        k = j + 1
        while k < len(words) and words[k] in _UNITS and _UNITS[words[k]] < 10:
            digits += str(_UNITS[words[k]])
            k += 1
        return value + float("0." + digits), k - i
    if j + 2 < len(words) and words[j] == "and" and words[j + 1] in ("a", "one") and words[j + 2] == "half":
        return value + 0.5, n + 3
    return value, n


def number_words(n):
    """An integer 0..999 as the words parse_number reads ("twenty one"): the speech grammar's numbers."""
    n = int(n)
    if n < 0 or n > 999:
        raise ValueError("number_words takes 0..999")
    if n < 20:
        return next(w for w, v in _UNITS.items() if v == n and w != "oh")
    if n < 100:
        tens = next(w for w, v in _TENS.items() if v == n - n % 10)
        return tens if n % 10 == 0 else f"{tens} {number_words(n % 10)}"
    rest = n % 100
    head = f"{number_words(n // 100)} hundred"
    return head if rest == 0 else f"{head} {number_words(rest)}"
