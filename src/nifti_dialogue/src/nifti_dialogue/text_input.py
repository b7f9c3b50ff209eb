"""Checks on text from outside before it is parsed: length, control characters, characters that are not English.

ROS-free. Text is data: nothing here (or anywhere in the dialogue) evaluates it.
"""
import unicodedata

__all__ = ["MAX_CHARS", "check_text", "InputRejected"]

MAX_CHARS = 300
"""Longest utterance accepted; operators' commands are a sentence or two."""

# Typographic characters folded to ASCII before the check (phones and word processors insert them).
_FOLD = {"\u2018": "'", "\u2019": "'", "\u201c": '"', "\u201d": '"', "\u2013": "-", "\u2014": "-", "\u00a0": " ",
         "\u2026": "..."}
_ALLOWED_PUNCTUATION = set(".,!?'\"-:;()")
_CODE_CHARACTERS = set("(){}[]<>=|&$`\\/*#%^~@;+")


class InputRejected(ValueError):
    """The text cannot be taken as an utterance; str() is the reason, said to the operator."""


def check_text(text):
    """The text, folded to plain ASCII and with its whitespace collapsed; InputRejected when it is too long,
    holds control characters or non-English characters, or looks like code rather than words."""
    if text is None:
        return ""
    if not isinstance(text, str):
        raise InputRejected("the utterance is not text")
    if len(text) > MAX_CHARS:
        raise InputRejected(f"that is too long for me ({len(text)} characters; at most {MAX_CHARS}): "
                            "please say it in a short sentence")
    folded = "".join(_FOLD.get(ch, ch) for ch in text)
    if any(unicodedata.category(ch) == "Cc" and ch not in "\t\n\r" for ch in folded):
        raise InputRejected("the text holds control characters; please type plain words")
    if any(ord(ch) > 127 for ch in folded):
        decomposed = unicodedata.normalize("NFKD", folded)
        if any(ord(ch) > 127 and unicodedata.category(ch) != "Mn" for ch in decomposed):
            raise InputRejected("I only understand English words written in plain letters")
        raise InputRejected("I only understand English words without accents; please type plain letters")
    code = sorted({ch for ch in folded if ch in _CODE_CHARACTERS} - {"(", ")", ";"})
    if code or _looks_like_code(folded):
        shown = " ".join(code) if code else "( )"
        raise InputRejected(f"that looks like code, not a sentence (it uses {shown}); I only take words")
    return " ".join(folded.split())


def _looks_like_code(text):
    """Parentheses right after a word (a call) or a semicolon between words and quotes: not a sentence."""
    for i, ch in enumerate(text):
        if ch == "(" and i > 0 and text[i - 1].isalnum():
            return True
    return ";" in text and ("'" in text or '"' in text)
