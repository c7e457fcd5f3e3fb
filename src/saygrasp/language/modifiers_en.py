"""English post-modifiers: what follows the noun phrase of a verb phrase.

    post-modifier := relation noun-phrase ["and" noun-phrase]     ("left of the mug", "between the cup and the bowl")
                   | "from the left" | "on the right" | "closest to me" | "farthest from you" | "number 2"
                   | "and" ["then"] verb-phrase                    ("... and put it on the plate")
                   | ("or" | "and") noun-phrase                    (a second object: asked about later)

``read_post_modifiers`` reads them into a ``Clause``: relations and destinations as ``PP``s (in
``pps``, or ``dest_pps`` after a second verb), the direction an ordinal counts from, a superlative
said after the noun, and the words it could not use (``misplaced_relation``, ``unread_reference``).
"""

from __future__ import annotations

from saygrasp.core import lexicon as L
from saygrasp.core.command import Selector
from saygrasp.language.phrases_en import MOVE_VERBS, NP, PP, WEAK_PREPS, Clause, PhraseReader
from saygrasp.language.tokens_en import longest_match

# Prepositions of motion: they say where an object goes, never where the one to pick lies.
_MOTION_PREPS = frozenset({"to", "toward", "towards"})
_SIDE_RELATION = {"left": "left_of", "right": "right_of", "front": "in_front_of", "back": "behind"}


def read_post_modifiers(reader: PhraseReader, toks: list[str], i: int, c: Clause, pps: list[PP]) -> None:
    """Read every post-modifier from ``i`` to the end of ``toks`` into ``c`` (relations into ``pps``)."""
    while i < len(toks):
        i = _post_modifier(reader, toks, i, c, pps)
        if i is None:  # a second verb phrase read the rest
            return


def _post_modifier(reader: PhraseReader, toks: list[str], i: int, c: Clause, pps: list[PP]) -> int | None:
    """Read the post-modifier at ``i``; the index after it (None when nothing is left to read)."""
    n = len(toks)
    tok = toks[i]
    nxt = toks[i + 1] if i + 1 < n else ""
    rest = tuple(toks[i : i + 4])
    if tok == "out" and nxt == "of":
        return _source(reader, toks, i, i + 2, pps, fallback=i + 2)
    if tok in ("up", "down", "out", "over", "away", "please", "again"):
        return i + 1
    if tok == "and" and (nxt in L.ACTION_VERBS_EN or nxt == "then"):
        _second_verb_phrase(reader, toks, i + 1 + (nxt == "then"), c)
        return None
    if tok in ("or", "and") and c.target is not None:
        obj, j = reader.parse_np(toks, i + 1 + (nxt == "either"))
        if obj is not None and obj.kind in ("noun", "wildcard"):
            c.extra_targets.append((tok, obj))
            return j
        return i + 1
    if tok == "from" and nxt in ("left", "right", "front", "back", "the") or rest[:2] == ("counting", "from"):
        return _counted_from(reader, toks, i, c, pps)
    if tok in ("in", "at") and _middle(toks, i + 1):
        c.middle = True
        return i + 3
    if tok == "number" and nxt in L.CARDINALS_EN and c.target is not None:
        c.target.selector = Selector(kind="ordinal", index=L.CARDINALS_EN[nxt], words=f"number {nxt}")
        return i + 2
    if tok in ("on", "at", "in", "to") and side_of(toks, i + 1) is not None:
        return _on_side(reader, toks, i, c, pps)
    if tok in ("closest", "nearest") and nxt in ("to", "me") and (nxt == "me" or (i + 2 < n and toks[i + 2] in L.SPEAKER_EN | {"you"})):
        # The robot ("you") is across the table: closest to it is farthest from the speaker.
        to_robot = nxt == "to" and toks[i + 2] == "you"
        c.superlative = ("farthest" if to_robot else "nearest", " ".join(toks[i : i + (2 if nxt == "me" else 3)]))
        return i + (2 if nxt == "me" else 3)
    if tok in ("farthest", "furthest") and nxt in ("from", "away", "to", "left", "right", "") or (
            # "the cup further to the left", with nothing to compare it to: the farthest that way.
            tok in ("farther", "further") and nxt in ("from", "away", "to", "left", "right")):
        return _farthest(toks, i, c)
    if tok == "most" and nxt in ("to", "left", "right"):
        return _most(toks, i, c)
    if tok in ("closest", "nearest") and not nxt:
        c.superlative = ("nearest", tok)
        return i + 1
    if tok in L.COLOURS_EN and c.target is not None and c.target.kind != "speaker":
        c.post_colours.append(L.COLOURS_EN[tok])
        return i + 1
    if longest_match(toks, i, L.RELATIONS_EN) is not None:
        return read_relation(reader, toks, i, c, pps)
    return i + 1


def _source(reader: PhraseReader, toks: list[str], i: int, j: int, pps: list[PP], fallback: int) -> int:
    """"out of the bowl", "from the plate": where the target is now, never a destination."""
    ref, j2 = reader.parse_np(toks, j)
    if ref is None:
        return fallback
    pps.append(PP("on", ref, words=toks[i:j2], source=True))
    return j2


def _second_verb_phrase(reader: PhraseReader, toks: list[str], j: int, c: Clause) -> None:
    """"... and put it on the plate", "... and then give it to me": the second verb says what to do."""
    sub = Clause()
    j = reader.parse_verb(toks, j, sub)
    obj, j = reader.parse_np(toks, j)
    if sub.action == "place" or sub.action == "give":
        c.action = sub.action if c.action != "give" or sub.action == "place" else c.action
        if sub.action == "give" and (sub.verb.endswith(" me")):
            c.to_speaker = True
    if obj is not None and obj.kind not in ("pronoun",) and c.target is not None:
        c.extra_targets.append(("and", obj))
    elif obj is not None and c.target is None:
        c.target = obj
    read_post_modifiers(reader, toks, j, c, c.dest_pps)


def _counted_from(reader: PhraseReader, toks: list[str], i: int, c: Clause, pps: list[PP]) -> int:
    """"from the left" (the direction an ordinal counts from), "from the left of the bowl" and "from the
    plate" (where the target is now)."""
    n = len(toks)
    j = i + (2 if toks[i] == "counting" else 1)
    while j < n and toks[j] in ("the", "your", "my"):
        j += 1
    if j < n and toks[j] in L.DIRECTIONS_EN and toks[j + 1 : j + 2] == ["of"]:
        before = len(pps)
        i = read_relation(reader, toks, i + 1, c, pps)
        for pp in pps[before:]:
            pp.source = True
        return i
    if j < n and toks[j] in L.DIRECTIONS_EN:
        c.direction = L.DIRECTIONS_EN[toks[j]]
        j += 1
        if j < n and toks[j] in ("side", "end", "edge", "hand"):
            j += 1
        return j
    return _source(reader, toks, i, i + 1, pps, fallback=i + 1)


def _on_side(reader: PhraseReader, toks: list[str], i: int, c: Clause, pps: list[PP]) -> int:
    """"on the left": a relation with "of", the speaker's side for a place, else the side to pick from."""
    side, j = side_of(toks, i + 1)
    if j < len(toks) and toks[j] == "of":
        return read_relation(reader, toks, i, c, pps)
    if c.action == "place" and (c.target is None or c.target.selector is None):
        c.side_pp = PP(_SIDE_RELATION[side], NP(kind="speaker", words=["me"]), words=toks[i:j])
        return j
    c.direction = c.direction or side
    c.superlative = c.superlative or (L.SIDE_SUPERLATIVES[side], " ".join(toks[i:j]))
    return j


def _farthest(toks: list[str], i: int, c: Clause) -> int:
    """"farthest from me", "furthest to the left"."""
    n = len(toks)
    nxt = toks[i + 1] if i + 1 < n else ""
    if nxt in ("left", "right") or (nxt == "to" and i + 3 < n and toks[i + 3] in ("left", "right")):
        side = nxt if nxt in ("left", "right") else toks[i + 3]
        c.superlative = (f"{side}most", " ".join(toks[i : i + (2 if nxt == side else 4)]))
        return i + (2 if nxt == side else 4)
    j = i + 1
    while j < n and toks[j] in ("from", "away", "me", "you"):
        j += 1
    c.superlative = ("farthest", " ".join(toks[i:j]))
    return j


def _most(toks: list[str], i: int, c: Clause) -> int:
    """"most to the left", "most on the right"."""
    n = len(toks)
    j = i + 1
    while j < n and toks[j] in ("to", "the", "on"):
        j += 1
    if j < n and toks[j] in ("left", "right"):
        c.superlative = (f"{toks[j]}most", " ".join(toks[i : j + 1]))
        return j + 1
    return i + 1


def _middle(toks: list[str], j: int) -> bool:
    """"in the middle" / "at the centre" with no "of": between which objects is not said."""
    return toks[j : j + 1] == ["the"] and toks[j + 1 : j + 2] in (["middle"], ["center"], ["centre"]) \
        and toks[j + 2 : j + 3] != ["of"]


def side_of(toks: list[str], j: int) -> tuple[str, int] | None:
    """"the left", "the far left", "your left", "the left side" -> ("left", index after)."""
    while j < len(toks) and toks[j] in ("the", "your", "my", "far", "very"):
        j += 1
    if j < len(toks) and toks[j] in L.DIRECTIONS_EN:
        side = toks[j]
        j += 1
        if j < len(toks) and toks[j] in ("side", "end", "edge", "hand"):
            j += 1
        return side, j
    return None


def read_relation(reader: PhraseReader, toks: list[str], i: int, c: Clause, pps: list[PP]) -> int:
    m = longest_match(toks, i, L.RELATIONS_EN)
    if m is None:
        return i + 1
    kind, k = m
    j = i + k
    # "put the apple on it": where to put it is asked about, not dropped (a pick's "in it" may
    # be the target's own: "the bowl that has the apple in it").
    placed_on_pronoun = c.action == "place" and j < len(toks) and toks[j] in L.PRONOUNS_EN
    if k == 1 and toks[i] in WEAK_PREPS and j < len(toks) and not (reader.starts_object(toks, j) or placed_on_pronoun):
        return j
    ref, j2 = reader.parse_np(toks, j)
    if ref is None:
        if j < len(toks) and toks[j] in ("the", "a", "an"):
            # A reference begun but not read ("next to the both"): dropping the relation would
            # act on a command nobody gave.
            c.unread_reference = c.unread_reference or " ".join(toks[i:])
        return i + k
    pp = PP(kind, ref, words=toks[i:j2])
    if (k == 1 and toks[i] in _MOTION_PREPS and c.action == "pick" and c.verb not in MOVE_VERBS and not c.dest_pps
            and ref.kind != "speaker"):  # "grab the apple, to me" is a give
        # "pick up the apple to the yellow one": "to" says where something goes, not where it lies, so it
        # locates nothing to pick (Whisper wrote it for "..., not the yellow one"): ask which is meant.
        c.misplaced_relation = c.misplaced_relation or " ".join(pp.words)
    if kind == "between" and j2 < len(toks) and toks[j2] == "and":
        ref2, j3 = reader.parse_np(toks, j2 + 1)
        if ref2 is not None:
            pp.ref2 = ref2
            pp.words = toks[i:j3]
            j2 = j3
    pps.append(pp)
    return j2
