"""English exclusions and content words.

Exclusions ("the apple, not the red one", "anything but the block", "except
the mug", "don't pick the cup, pick the bowl") are cut out of the token stream
*before* clauses are split and chosen: left in, a clause "not the red one" or
"the block" (after "but") is a clause like any other, and the clause chooser
picked it as the target. What is cut becomes ``Command.exclusions``; where it
stood a clause boundary is left, so the rest parses as if it had not been said.

``content_words`` lists the words of a command that must be used
(``accounting.py``).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from saygrasp.core import lexicon as L
from saygrasp.language.accounting import ContentWord
from saygrasp.language.phrases_en import PhraseReader
from saygrasp.language.shapes import shape_en
from saygrasp.language.tokens_en import longest_match, strip_fillers

# Markers whose following noun phrase is excluded, longest first.
_EXCEPT: tuple[tuple[str, ...], ...] = (
    ("but", "not"), ("and", "not"), ("except", "for"), ("other", "than"), ("apart", "from"), ("aside", "from"),
    ("instead", "of"), ("rather", "than"), ("except",), ("excepting",), ("excluding",), ("not",), ("never",),
)
# "but" means "except" after these ("anything but the block", "any apple but the red one").
_ANY = frozenset({"any", "every", "anything", "everything", "something", "whatever", "anyone", "everyone"})
# "can not reach the mug" is no exclusion: the negation belongs to another verb.
_MODALS = frozenset({"can", "could", "will", "would", "should", "must", "may", "might", "shall", "why", "if", "or"})
# Verbs of wanting after a negation ("i do not want the red apple").
_WANT = frozenset({"want", "need", "like", "have"})
_BOUNDARY = frozenset(",.;!?") | frozenset({"but", "because", "although", "though", "since", "however", "instead"})
NEGATION_WORDS = frozenset({"not", "never", "except", "excepting", "excluding"})


@dataclass
class Cut:
    """The tokens left after the exclusions were cut out, and what was cut."""

    tokens: list[str]
    spans: list[list[str]] = field(default_factory=list)  # the excluded words, one span per marker
    negated_action: str | None = None  # the action of a negated verb ("do not give me ..." -> give)
    dangling: str = ""  # a marker with nothing after it ("anything but"): what is excluded was not said


def _match_marker(toks: list[str], i: int) -> int:
    for m in _EXCEPT:
        if tuple(toks[i : i + len(m)]) == m:
            return len(m)
    if toks[i] == "but":
        back = []
        for t in reversed(toks[:i]):
            if t in ",.;!?":
                break
            back.append(t)
        if set(back) & _ANY:
            return 1
    return 0


def cut_exclusions(reader: PhraseReader, toks: list[str]) -> Cut:
    """Cut every "<marker> <noun phrase>" out of ``toks`` (see the module docstring)."""
    out: list[str] = []
    cut = Cut(out)
    i = 0
    n = len(toks)
    while i < n:
        k = _match_marker(toks, i) if toks[i].isalpha() else 0
        if k and toks[i] == "not" and out and out[-1] in _MODALS:
            k = 0
        if not k:
            out.append(toks[i])
            i += 1
            continue
        # A negated verb ("do not pick up the cup"): its object is excluded, its action kept for the rest.
        negated_verb = toks[i] in ("not", "never")
        j = i + k
        action = None
        if negated_verb:
            m = longest_match(toks, j, L.ACTIONS_EN)
            if m is not None:
                action, length = m
                j += length
            elif j < n and toks[j] in _WANT:
                action = "give"
                j += 1
            while j < n and toks[j] in L.PARTICLES_EN:
                j += 1
        end = j
        while end < n and toks[end] not in _BOUNDARY and not (end > j and toks[end] in L.ACTION_VERBS_EN):
            end += 1
        span = strip_fillers(toks[j:end])
        if not span and not negated_verb:
            cut.dangling = cut.dangling or " ".join(toks[max(0, i - 1) : j])
        np_, _ = reader.parse_np(span, 0) if span else (None, 0)
        if np_ is None or np_.kind in ("speaker", "robot", "location", "pronoun"):
            # Nothing to exclude follows ("not on the plate", "never mind"), or only a pronoun ("no,
            # not that, the cup" is a correction): leave the words as said.
            out.append(toks[i])
            i += 1
            continue
        if out and out[-1] in ("do", "does", "did"):
            out.pop()  # the "do" of "do not"
        if out and out[-1] not in ",.;!?":
            out.append(",")
        cut.spans.append(toks[j:end])
        if action is not None and cut.negated_action is None:
            cut.negated_action = action
        i = end
    return cut


# Words that carry no content of their own here: grammar, verbs, relations, fillers.
_GRAMMAR = frozenset({
    "side", "end", "edge", "hand", "middle", "center", "centre", "most", "far", "very", "number", "counting",
    "sitting", "lying", "located", "placed", "standing", "coloured", "colored", "sized", "looking", "pair",
    "top", "again", "please", "one", "ones", "thing", "things", "object", "objects", "item", "items",
    "either", "else", "then", "there", "here", "now", "same", "other", "another",
})
_RELATION_WORDS = frozenset(w for phrase in L.RELATIONS_EN for w in phrase)
_ACTION_WORDS = frozenset(w for phrase in L.ACTIONS_EN for w in phrase)
_FILLER_WORDS = frozenset(w for phrase in L.FILLERS_EN for w in phrase)
_SIDE_WORDS = {"leftmost": "left", "rightmost": "right", "frontmost": "front", "backmost": "back"}
_NOT_CONTENT = (L.STOPWORDS_EN | L.FUNCTION_WORDS_EN | _GRAMMAR | _RELATION_WORDS | _ACTION_WORDS | _FILLER_WORDS
                | L.PARTICLES_EN | L.DETERMINERS_EN | L.PRONOUNS_EN | L.CORRECTION_EN | L.QUANTITY_EN
                | frozenset(L.CARDINALS_EN) | L.SPEAKER_EN | L.LOCATIONS_EN | L.WILDCARD_HEADS_EN | L.STATEMENT_WORDS_EN
                | L.NP_BOUNDARY_EN | L.ACTION_VERBS_EN | NEGATION_WORDS | {"you", "yourself", "last"})


def _is_purpose(tokens: list[str], k: int, object_words: set[str]) -> bool:
    """"... a red apple to quench my thirst": "to" before a word that starts no object is a purpose
    clause, which says why, not which object."""
    nxt = tokens[k + 1] if k + 1 < len(tokens) else ""
    return tokens[k] == "to" and nxt.isalpha() and not (
        nxt in L.DETERMINERS_EN or nxt in L.SPEAKER_EN or nxt in L.PRONOUNS_EN or nxt in object_words
        or nxt in L.COLOURS_EN or nxt in L.SIZES_EN or nxt in L.DIRECTIONS_EN or nxt in ("you", "yourself"))


def content_words(tokens: list[str], object_words: set[str]) -> tuple[ContentWord, ...]:
    """The words of ``tokens`` that a command must use (``accounting.ContentWord``)."""
    out: list[ContentWord] = []
    grammar: set[int] = set()
    for k in range(len(tokens)):
        m = longest_match(tokens, k, L.ACTIONS_EN)
        if m is not None and m[1] > 1:  # "can i have": "can" is no soda can here
            grammar.update(range(k, k + m[1]))
    for k, tok in enumerate(tokens):
        prev = tokens[k - 1] if k else ""
        if _is_purpose(tokens, k, object_words):
            break
        if k in grammar or (not tok.isalpha() and tok not in L.ORDINALS_EN):
            continue
        if tok in _SIDE_WORDS:
            out.append(ContentWord(tok, "side", _SIDE_WORDS[tok]))
        elif tok in L.DIRECTIONS_EN and (tok != "back" or prev in ("the", "far", "very", "your", "my", "at", "in", "from")):
            # "put the phone back on the book": "back" after a verb or an object says "again".
            out.append(ContentWord(tok, "side", L.DIRECTIONS_EN[tok]))
        elif tok in L.ORDINALS_EN:
            out.append(ContentWord(tok, "ordinal", L.ORDINALS_EN[tok]))
        elif tok == "last":
            out.append(ContentWord(tok, "ordinal", -1))
        elif tok in L.SUPERLATIVES_EN and tok not in L.DIRECTIONS_EN:
            out.append(ContentWord(tok, "superlative", L.SUPERLATIVES_EN[tok]))
        elif tok in L.COLOURS_EN:
            # "the red and green ball" names a ball of two colours; "the red green apple" is no such thing.
            joined = prev == "and" and k >= 2 and tokens[k - 2] in L.COLOURS_EN
            out.append(ContentWord(tok, "colour", L.COLOURS_EN[tok], joined=joined))
        elif tok in L.SIZES_EN:
            out.append(ContentWord(tok, "size", L.SIZES_EN[tok]))
        elif shape_en(tok) and tok not in object_words and tok.rstrip("s") not in object_words:
            out.append(ContentWord(tok, "shape", " ".join(shape_en(tok))))
        elif tok in object_words or tok.rstrip("s") in object_words:
            out.append(ContentWord(tok, "noun", tok))
        elif tok not in _NOT_CONTENT and len(tok) > 1:
            out.append(ContentWord(tok, "noun", tok))
    return tuple(out)
