"""English normalisation: text to word tokens, clauses, fillers, and phrase look-ups in the lexicon.

``tokenize`` lower-cases, expands contractions, reads "lemon-yellow" as its colour, maps gerunds to
their verb ("picking" -> "pick") and joins "left most"; ``split_clauses`` cuts at punctuation and
clause words; ``strip_fillers`` drops politeness and hesitations; ``longest_match`` finds the longest
lexicon phrase at a position.
"""

from __future__ import annotations

import re

from saygrasp.core import lexicon as L
from saygrasp.core.text import words_en

_CONTRACTIONS = (
    (r"\bi'd\b", "i would"), (r"\bi'm\b", "i am"), (r"\bit's\b", "it is"), (r"\bthat's\b", "that is"),
    (r"\bwhat's\b", "what is"), (r"\bdon't\b", "do not"), (r"\bdoesn't\b", "does not"), (r"\bcan't\b", "can not"),
    (r"\bwon't\b", "will not"), (r"\blet's\b", "let us"), (r"\byou're\b", "you are"), (r"\b(\w+)'ll\b", r"\1 will"),
    (r"\bi've\b", "i have"), (r"\bcannot\b", "can not"), (r"\bthere's\b", "there is"), (r"\bwho's\b", "who is"),
)
_MERGE = {("left", "most"): "leftmost", ("right", "most"): "rightmost", ("front", "most"): "frontmost"}
CLAUSE_WORDS = frozenset({"but", "because", "although", "though", "since", "however"})
_GERUNDS = {"picking": "pick", "grabbing": "grab", "taking": "take", "lifting": "lift", "putting": "put",
            "placing": "place", "moving": "move", "handing": "hand", "passing": "pass", "bringing": "bring",
            "getting": "get", "fetching": "fetch", "giving": "give", "setting": "set", "dropping": "drop",
            "grasping": "grasp", "holding": "hold", "stacking": "stack"}


def tokenize(text: str) -> list[str]:
    t = text.lower().replace("’", "'").replace("‘", "'")
    for pat, rep in _CONTRACTIONS:
        t = re.sub(pat, rep, t)
    # "lemon-yellow", "sky-blue": the colour is the last part.
    t = re.sub(r"\b[a-z]+-(" + "|".join(L.COLOURS_EN) + r")\b", r"\1", t)
    t = re.sub(r"(?<=[a-z])-(?=[a-z])", " ", t)
    # A clitic the contractions above do not expand ("the mug's") comes apart at its apostrophe.
    tokens = [part for word in words_en(t, punctuation=True) for part in word.split("'")]
    out: list[str] = []
    for tok in tokens:
        tok = _GERUNDS.get(tok, tok)
        if out and _MERGE.get((out[-1], tok)):
            out[-1] = _MERGE[(out[-1], tok)]
        else:
            out.append(tok)
    # "lemon yellow sponge" as a recogniser writes "lemon-yellow": a shade word before a colour
    # before a noun is part of the colour, not a second object.
    return [tok for k, tok in enumerate(out)
            if not (tok in L.SHADES_EN and out[k + 1 : k + 2] and out[k + 1] in L.COLOURS_EN
                    and out[k + 2 : k + 3] and out[k + 2].isalpha() and out[k + 2] not in L.NP_BOUNDARY_EN)]


def split_clauses(tokens: list[str]) -> list[list[str]]:
    clauses, cur = [], []
    for tok in tokens:
        if tok in ",.;!?" or tok in CLAUSE_WORDS:
            clauses.append(cur)
            cur = []
        else:
            cur.append(tok)
    clauses.append(cur)
    return [c for c in clauses if c]


def strip_fillers(tokens: list[str]) -> list[str]:
    out: list[str] = []
    i = 0
    while i < len(tokens):
        for f in L.FILLERS_EN:
            if tuple(tokens[i : i + len(f)]) == f:
                # "like" in "i would like" is an action, not a filler.
                if f == ("like",) and out[-1:] in (["would"], ["i"]):
                    continue
                i += len(f)
                break
        else:
            out.append(tokens[i])
            i += 1
    return out


def longest_match(tokens: list[str], i: int, table: dict[tuple[str, ...], str]) -> tuple[str, int] | None:
    """Longest phrase of ``table`` starting at ``i``: (value, length)."""
    for n in (6, 5, 4, 3, 2, 1):
        key = tuple(tokens[i : i + n])
        if len(key) == n and key in table:
            return table[key], n
    return None
