"""The speech command grammar (JSGF), built from the vocabulary of the current knowledge.

ROS-free; needs pocketsphinx only for its bundled pronunciation dictionary (cmudict), and works without it
(no word check then). The grammar is phrase-based: an utterance is an optional opening ("please", "can
you"), one content phrase and an optional closing. Content is a task or a sequence of two tasks ("go to the
red car and then explore"), a control ("stop"), a query ("where is the red car") or a clarification answer
("the second one"). Tasks are verb phrases over noun phrases (objects, regions, sides, distances). Rare
phrases carry JSGF weights (`PRIORS`) below their plain alternative.

What comes from the knowledge: the colours of its objects, the words of its object types (the lexicon's
TYPE_WORDS for each type, and the detectors' OBJECT_TYPES always, so that "how many cars have you seen"
is understood before any car is found) and its region numbers as words (`lexicon.number_words`).
`grammar_key(kb)` is a hash of the grammar text: a caller rebuilds its decoder only when it changes.

Every word must be in the dictionary: an alternative holding a word that is not is dropped with a warning
(knowledge words are checked one by one, so an unknown colour only loses that colour).
"""
import functools
import hashlib
import logging
import os
import re

from . import lexicon

__all__ = ["build_grammar", "vocabulary", "grammar_key", "grammar_rules", "dictionary", "missing_words",
           "knowledge_words", "grammar_key_of_text", "ROOT_RULE", "GRAMMAR_NAME"]

log = logging.getLogger(__name__)

GRAMMAR_NAME = "nifti_commands"
ROOT_RULE = "utterance"

# Distances: numbers spoken as words. Wider than needed costs accuracy; the planner moves 5 m at most.
DISTANCE_NUMBERS = tuple(range(1, 11))
CENTIMETRE_NUMBERS = (10, 20, 25, 30, 40, 50)

# Homophones (metres / meters, grey / gray) sound the same: the grammar has one spelling, the understanding
# reads both.

PRIORS = {
    "opening": 0.1,        # "please", "can you" before the command
    "closing": 0.1,        # "please", "thanks" after it
    "answer": 0.2,         # a bare noun phrase ("the red one"): only after a question back
    "second_task": 0.2,    # "... and then <task>"
    "relation": 0.2,       # "the car near the container"
    "rank": 0.3,           # "the second car", "the closest car"
    "synonym": 0.3,        # "vehicle", "box" for a type, "thing"
    "rare_ordinal": 0.3,   # fourth .. tenth
    "indefinite": 0.3,     # "a car"
    "demonstrative": 0.3,  # "that car", "it"
}
"""Weights of the less likely phrases against their plain alternative (1): a grammar that gives every phrase
the same chance lets noise and unclear speech end up as long, rare sentences ("the eighth auto that you saw")."""


def _rare(expression, weight):
    """An optional part that is usually absent: JSGF "[x]" with a weight."""
    return "( /%g/ <NULL> | /%g/ ( %s ) )" % (1.0 - weight, weight, expression)


def _static_rules(w):
    """The rules that do not depend on the knowledge, with the priors `w`."""
    return {
        # --- frame -----------------------------------------------------------------------------------------
        "utterance": [_rare("<opening>", w["opening"]) + " <content> " + _rare("<closing>", w["closing"])],
        "opening": ["please", "(can | could | would | will) you [please]", "okay", "robot", "now"],
        "closing": ["please", "now", "thanks", "thank you"],
        "content": ["/1/ <task_chain>", "/1/ <control>", "/1/ <query>", "/%g/ <answer>" % w["answer"]],
        # --- tasks -----------------------------------------------------------------------------------------
        "task_chain": [_rare("first", 0.05) + " <task> " + _rare("<chain_link> <task>", w["second_task"])],
        "chain_link": ["and", "then", "and then", "after that", "and after that"],
        "task": ["<goto>", "<approach>", "<visit>", "<explore>", "<move>", "<turn>", "<return>"],
        "goto_verb": ["go", "drive", "move", "head", "navigate"],
        "goto": ["<goto_verb> [back] to <target>", "<goto_verb> <side_of> <object>",
                 "<goto_verb> (here | there)", "come here"],
        "target": ["<object>", "<region>", "<point>"],
        "point": ["(this | that) (point | place | spot | position)", "the (point | place | spot) i clicked"],
        "approach": ["approach <object> " + _rare("from the <side>", 0.3), "approach <object> from behind",
                     "get close to <object>"],
        "visit": ["visit <region>", "visit <object>", "visit (every | each) (region | room | area)",
                  "visit all [the] (regions | rooms | areas)", "visit everything"],
        "explore": ["explore " + _rare("<explore_place>", 0.3), "(start | keep | go) exploring", "look around"],
        "explore_place": ["<region>", "the (area | map | building | environment | surroundings | rest)",
                          "(around | everything)"],
        "move": ["(move | go | drive) <direction> " + _rare("<distance>", 0.5),
                 "(move | go | drive) <distance> <direction>",
                 "back up " + _rare("<distance>", 0.3), "reverse " + _rare("<distance>", 0.3)],
        "direction": ["forward", "forwards", "ahead", "straight ahead", "back", "backward", "backwards",
                      "left", "right", "to the (left | right)"],
        "turn": ["turn (left | right | around)", "turn to the (left | right)"],
        "return": ["come back " + _rare("home | to the start", 0.3), "go home", "go back home",
                   "return " + _rare("home | to the start", 0.5),
                   "go back to the (start | starting point | beginning)", "return to (base | the starting point)",
                   "go back to where you started"],
        # --- controls --------------------------------------------------------------------------------------
        "control": ["stop " + _rare("that | it | now | moving | the task | the plan | everything", 0.2),
                    "cancel " + _rare("that | it | the task | the plan | the mission | everything", 0.3),
                    "halt", "abort", "pause", "wait", "hold on", "never mind", "freeze",
                    "resume " + _rare("the task | the plan | the mission", 0.2),
                    "continue " + _rare("the task | the plan | the mission", 0.2), "carry on", "keep going"],
        # --- queries ---------------------------------------------------------------------------------------
        "query": ["what have you (seen | found) " + _rare("so far", 0.1), "what did you (see | find)",
                  "what do you see",
                  "how many <type_plural> " + _rare("(have you (seen | found) | did you (see | find) | are there | "
                                                    "do you see)", 0.7),
                  "where (is | was) <object>", "where are [the] [<color>] <type_plural>",
                  "where are you", "what are you doing", "what is your (plan | status | task)",
                  "what are you planning", "what is the plan", "is there <object_any>",
                  "are there any [<color>] <type_plural>", "have you (seen | found) <object_any>"],
        # --- clarification answers -------------------------------------------------------------------------
        "answer": ["<object>", "<region>", "yes", "no", "the <ordinal>", "<ordinal> one", "<side>",
                   "from the <side>", "the <side> side", "none of them", "neither"],
        # --- noun phrases ----------------------------------------------------------------------------------
        "object": ["/1/ (/1/ the | /%g/ a) " % w["indefinite"] + _rare("<rank>", w["rank"])
                   + " [<color>] (<type_word> | one) " + _rare("<relation>", w["relation"]),
                   "/%g/ (that | this) [<color>] (<type_word> | one)" % w["demonstrative"],
                   "/%g/ it" % w["demonstrative"], "/%g/ them" % (w["demonstrative"] / 3)],
        "object_any": ["(a | an | any) [<color>] <type_word>", "the [<color>] <type_word>"],
        "rank": ["<ordinal>", "<superlative>"],
        "superlative": ["closest", "nearest", "farthest", "other"],
        "relation": ["(near | next to | by | close to | beside) <simple_object>",
                     "on (your | the) (left | right)", "in <region>", "behind you", "in front of you"],
        "simple_object": ["the [<color>] <type_word>", "<region>"],
        "region": ["[the] <region_word> <region_number>", "the start", "the starting point"],
        "region_word": ["region", "room", "area", "zone", "node", "place"],
        "side": ["front", "back", "rear", "left", "right"],
        "side_of": ["[to] the (front | back | rear | left | right) [side] of", "behind", "in front of",
                    "(near | next to | beside)"],
        "distance": ["<number> <unit>", "one <unit_one>", "<number> and a half <unit>",
                     "(a | one) and a half <unit>", "half a <unit_one>", "a <unit_one>",
                     "a (bit | little | little bit | few steps)", "<centimetre_number> centimetres"],
        "unit": ["metres", "steps", "feet"],
        "unit_one": ["metre", "step", "foot"],
    }


@functools.lru_cache(maxsize=4)
def dictionary(path=None):
    """The pronunciation dictionary as {word: [pronunciation, ...]}; pocketsphinx's bundled cmudict by default.
    Empty (with a warning) when it cannot be read."""
    if path is None:
        try:
            import pocketsphinx
        except ImportError:
            log.warning("pocketsphinx not installed: the grammar's words are not checked against a dictionary")
            return {}
        path = os.path.join(pocketsphinx.get_model_path(), "en-us", "cmudict-en-us.dict")
    words = {}
    try:
        with open(path, encoding="utf-8", errors="replace") as f:
            for line in f:
                parts = line.split()
                if len(parts) < 2:
                    continue
                word = re.sub(r"\(\d+\)$", "", parts[0])
                words.setdefault(word, []).append(" ".join(parts[1:]))
    except OSError as exc:
        log.warning("cannot read the pronunciation dictionary %s (%s): words not checked", path, exc)
        return {}
    return words


_REF = re.compile(r"<([A-Za-z_]+)>")
_WORD = re.compile(r"[a-z']+")


def _words_of(text):
    """The literal words of a JSGF expression (no rule references, no operators)."""
    return _WORD.findall(_REF.sub(" ", text))


def knowledge_words(kb):
    """What the knowledge `kb` adds to the grammar, as sorted lists: {"colors", "types", "type_words" (singular),
    "type_plurals", "region_numbers" (as words)}. Types are the KB's and always the detectors' OBJECT_TYPES."""
    colors, types, region_ids = set(), set(lexicon.OBJECT_TYPES), set()
    if kb is not None:
        colors = {lexicon.COLOR_SYNONYMS.get(c, c) for c in kb.colors()}
        types |= {t for t in kb.types() if t}
        for r in kb.regions:
            if 0 <= r.id <= 999:
                region_ids.add(r.id)
            else:
                log.warning("region %d has no spoken number (0..999): not in the grammar", r.id)
    singular, plural = set(), set()
    for t in types:
        for w in {w for w, kind in lexicon.TYPE_WORDS.items() if kind == t} | {t}:
            (plural if _is_plural(w) else singular).add(w)
        plural.add(_plural(t))
    return {"colors": sorted(colors), "types": sorted(types), "type_words": sorted(singular),
            "type_plurals": sorted(plural), "region_numbers": [lexicon.number_words(i) for i in sorted(region_ids)]}


def _is_plural(word):
    return word.endswith("s") and (word[:-1] in lexicon.TYPE_WORDS or word[:-2] in lexicon.TYPE_WORDS)


def _plural(word):
    return word + ("es" if word.endswith(("s", "x", "ch", "sh")) else "s")


def _weighted(words, likely, rare_weight=0.3):
    """JSGF alternatives with weights: 1 for the `likely` words, `rare_weight` for the others."""
    return ["/%g/ %s" % (1.0 if w in likely else rare_weight, w) for w in words]


def grammar_rules(kb=None, dictionary_words=None):
    """The grammar as {rule: [alternative, ...]} after the dictionary check; `dictionary_words` a set or dict of
    known words (default: pocketsphinx's cmudict; an empty one checks nothing)."""
    known = dictionary() if dictionary_words is None else dictionary_words
    words = knowledge_words(kb)
    ordinals = [w for w in lexicon.ORDINAL_WORDS if w.isalpha()]
    rules = _static_rules(PRIORS)
    # The type's own word is the likely one; synonyms ("vehicle", "box") and "thing" are less so.
    rules["type_word"] = _weighted(words["type_words"] + ["object", "thing"], set(words["types"]),
                                   PRIORS["synonym"])
    rules["type_plural"] = _weighted(words["type_plurals"] + ["objects", "things"],
                                     {_plural(t) for t in words["types"]}, PRIORS["synonym"])
    rules["color"] = words["colors"]
    rules["region_number"] = words["region_numbers"]
    rules["ordinal"] = _weighted(ordinals, {"first", "second", "third", "last"}, PRIORS["rare_ordinal"])
    rules["number"] = [lexicon.number_words(n) for n in DISTANCE_NUMBERS if n != 1]
    rules["centimetre_number"] = [lexicon.number_words(n) for n in CENTIMETRE_NUMBERS]
    return _checked(rules, known)


def _checked(rules, known):
    """Rules without the alternatives holding unknown words, or referring to rules left empty."""
    if known:
        for name, alts in rules.items():
            kept = []
            for alt in alts:
                unknown = [w for w in _words_of(alt) if w not in known]
                if unknown:
                    log.warning("grammar rule <%s>: %r dropped, not in the dictionary: %s", name, alt,
                                " ".join(sorted(set(unknown))))
                else:
                    kept.append(alt)
            rules[name] = kept
    changed = True
    while changed:  # drop references to empty rules (a KB without colours has no <color>)
        changed = False
        empty = {n for n, alts in rules.items() if not alts}
        for name, alts in rules.items():
            if any(set(_REF.findall(a)) & empty for a in alts):
                kept = [_without_optional_refs(a, empty) for a in alts]
                rules[name] = [a for a in kept if a is not None]
                changed = True
    if not rules.get(ROOT_RULE):
        raise ValueError("the grammar is empty: no utterance rule left after the dictionary check")
    return {n: alts for n, alts in rules.items() if alts}


def _without_optional_refs(alt, empty):
    """`alt` with "[<rule>]" removed for empty rules, None when an empty rule is required."""
    for name in empty:
        alt = re.sub(r"\[\s*<%s>\s*\]" % name, " ", alt)
        if "<%s>" % name in alt:
            alt = _drop_ref_in_group(alt, name)
            if alt is None:
                return None
    return re.sub(r"\s+", " ", alt).strip()


def _drop_ref_in_group(alt, name):
    """Remove "<name>" from an alternation group "(a | <name>)"; None when that is not possible."""
    ref = "<%s>" % name
    out = re.sub(r"\|\s*%s(?=\s*[)\]])" % re.escape(ref), "", alt)
    out = re.sub(r"(?<=[(\[])\s*%s\s*\|" % re.escape(ref), "", out)
    return None if ref in out else out


def build_grammar(kb=None, dictionary_words=None):
    """JSGF text of the command grammar for the knowledge `kb` (a kb.Knowledge or None); public rule
    <utterance>."""
    rules = grammar_rules(kb, dictionary_words)
    lines = ["#JSGF V1.0;", "", "grammar %s;" % GRAMMAR_NAME, ""]
    for name, alts in rules.items():
        head = "public <%s> = " % name if name == ROOT_RULE else "<%s> = " % name
        lines.append(head + " | ".join("( %s )" % a if "|" in a else a for a in alts) + ";")
    return "\n".join(lines) + "\n"


def vocabulary(kb=None, dictionary_words=None):
    """Every word the grammar can recognize."""
    words = set()
    for alts in grammar_rules(kb, dictionary_words).values():
        for alt in alts:
            words.update(_words_of(alt))
    return words


def grammar_key(kb=None, dictionary_words=None):
    """A stable hash of the grammar: equal keys, equal grammars."""
    return grammar_key_of_text(build_grammar(kb, dictionary_words))


def grammar_key_of_text(text):
    return hashlib.sha1(text.encode("utf-8")).hexdigest()[:16]


def missing_words(words, dictionary_words=None):
    """The words of `words` (an iterable or a text) not in the dictionary."""
    known = dictionary() if dictionary_words is None else dictionary_words
    if isinstance(words, str):
        words = _words_of(words.lower())
    return sorted({w for w in words if w not in known})
