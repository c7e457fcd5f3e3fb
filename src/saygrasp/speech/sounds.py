"""How alike two words sound: coarse English phonetic keys and toneless Mandarin syllables.

English sounds are compared as coarse phonetic keys (voicing ignored: b/p, d/t, g/k, v/f, z/s;
four vowel classes), computed over the spelling of word n-grams *without* spaces, so wrong word
boundaries ("big cup" / "pick up") cost nothing. Mandarin is compared as toneless pinyin syllables
(pypinyin) with a per-syllable cost that is lower for the initials and finals Whisper confuses
(zh/z, n/l, ing/in, ...). The correction (correction_en.py, correction_zh.py), the sound-alike
readings (candidates.py) and the negation check (polarity.py) all measure with these.
"""

from __future__ import annotations

import functools
import re
from collections.abc import Callable, Sequence

_EN_RULES = (
    (r"^kn", "n"), (r"^wr", "r"), (r"^ps", "s"), (r"mb$", "m"), (r"ph", "f"), (r"gh(?=[^aeiou]|$)", ""),
    (r"tch", "c"), (r"ch", "c"), (r"sh", "s"), (r"th", "t"), (r"ck", "k"), (r"wh", "w"), (r"qu", "kw"), (r"x", "ks"),
    (r"c(?=[eiy])", "s"), (r"g(?=[eiy])", "j"), (r"(?<=[^aeiou])e$", ""), (r"(?<=[^aeiouy])y$", "i"),
)
_EN_CLASSES = str.maketrans({
    "b": "P", "p": "P", "d": "T", "t": "T", "g": "K", "k": "K", "q": "K", "c": "K", "v": "F", "f": "F",
    "z": "S", "s": "S", "j": "J", "m": "M", "n": "N", "l": "L", "r": "R", "w": "W", "h": "H", "y": "Y",
    "a": "a", "e": "e", "i": "e", "o": "o", "u": "u",
})
_VOWELS = frozenset("aeou")


@functools.lru_cache(maxsize=4096)
def phonetic_key(words: str) -> str:
    """Coarse sound key of an English word or phrase (spaces ignored): "big cup" == "pick up".

    Consonants by place, voicing ignored; vowels in four classes (a; e/i/y; o; u),
    a run of vowels keeps its first ("read" == "red", "fun" != "phone").
    """
    key = ""
    for word in words.lower().split():
        w = re.sub(r"[^a-z]", "", word)
        for pat, rep in _EN_RULES:
            w = re.sub(pat, rep, w)
        w = w.translate(_EN_CLASSES)
        w = re.sub(r"(?<=[^aeou])H", "", w)  # h after a consonant is silent or part of a digraph
        w = re.sub(r"([aeou])[aeou]+", r"\1", w)
        key += w
    return re.sub(r"(.)\1+", r"\1", key)  # doubled letters are one sound


def en_sub(x: str, y: str) -> float:
    """Substitution cost between key symbols: one vowel for another is half a change."""
    if x == y:
        return 0.0
    return 0.5 if x in _VOWELS and y in _VOWELS else 1.0


def levenshtein(a: Sequence[str], b: Sequence[str], sub_cost: Callable[[str, str], float] | None = None) -> float:
    """Edit distance between two strings or symbol lists; ``sub_cost(x, y)`` in [0, 1] for
    substitutions (default 0/1)."""
    prev = [float(j) for j in range(len(b) + 1)]
    for i, x in enumerate(a, 1):
        cur = [float(i)]
        for j, y in enumerate(b, 1):
            s = (0.0 if x == y else 1.0) if sub_cost is None else sub_cost(x, y)
            cur.append(min(prev[j] + 1.0, cur[j - 1] + 1.0, prev[j - 1] + s))
        prev = cur
    return prev[-1]


def key_distance_en(a: str, b: str) -> float:
    """Normalised distance (0 = same sound) between two phonetic keys."""
    if not a or not b:
        return 1.0
    return levenshtein(a, b, en_sub) / max(len(a), len(b))


def sound_distance_en(heard: str, phrase: str) -> float:
    """Normalised distance (0 = same sound) between two English strings, by phonetic key."""
    return key_distance_en(phonetic_key(heard), phonetic_key(phrase))


# ---------------------------------------------------------------- Mandarin

_INITIALS = ("zh", "ch", "sh", "b", "p", "m", "f", "d", "t", "n", "l", "g", "k", "h", "j", "q", "x", "r", "z", "c", "s", "y", "w")
# Pairs Whisper (and non-native or synthetic speech) often swap: half a mismatch.
_NEAR_INITIALS = {frozenset(p) for p in (("zh", "z"), ("ch", "c"), ("sh", "s"), ("n", "l"), ("f", "h"), ("l", "r"),
                                         ("b", "p"), ("d", "t"), ("g", "k"), ("j", "q"), ("q", "x"), ("j", "zh"),
                                         ("q", "ch"), ("x", "sh"), ("y", ""), ("w", ""))}
_PALATAL_RETROFLEX = {frozenset(p) for p in (("j", "zh"), ("q", "ch"), ("x", "sh"))}
_NEAR_FINALS = {frozenset(p) for p in (("ing", "in"), ("eng", "en"), ("ang", "an"), ("ong", "eng"), ("iang", "ian"),
                                       ("uang", "uan"), ("i", "ie"), ("u", "ou"), ("o", "uo"), ("e", "ei"), ("ao", "ou"),
                                       ("ian", "an"), ("in", "en"), ("ui", "ei"), ("iu", "ou"), ("i", "ei"))}


def _split_syllable(s: str) -> tuple[str, str]:
    for ini in _INITIALS:
        if s.startswith(ini) and len(s) > len(ini):
            return ini, s[len(ini):]
    return "", s


def syllable_cost(a: str, b: str) -> float:
    """0 for the same toneless syllable, up to 1: half for the initial, half for the final."""
    if a == b:
        return 0.0
    (ia, fa), (ib, fb) = _split_syllable(a), _split_syllable(b)
    if frozenset((ia, ib)) in _PALATAL_RETROFLEX:
        # j/q/x always carry a medial i that zh/ch/sh lack: xiao ~ shao differ in the initial only.
        fa, fb = (f[1:] if i in "jqx" and f.startswith("i") and len(f) > 1 else f for i, f in ((ia, fa), (ib, fb)))
    ci = 0.0 if ia == ib else (0.25 if frozenset((ia, ib)) in _NEAR_INITIALS else 0.5)
    cf = 0.0 if fa == fb else (0.25 if frozenset((fa, fb)) in _NEAR_FINALS else 0.5)
    return ci + cf


def pinyin(text: str) -> list[str]:
    """Toneless pinyin, one syllable per Han character (pypinyin resolves polyphones from context)."""
    # Deferred: pypinyin's tables take ~1-2 s to import, which commands without Mandarin never need.
    from pypinyin import Style, lazy_pinyin

    return lazy_pinyin(text, style=Style.NORMAL, errors=lambda chars: list(chars))


def sound_distance_zh(heard: list[str], word: list[str]) -> float:
    """Normalised distance between two syllable sequences."""
    if not heard or not word:
        return 1.0
    return levenshtein(heard, word, syllable_cost) / max(len(heard), len(word))
