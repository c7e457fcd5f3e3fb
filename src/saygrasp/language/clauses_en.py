"""English clauses: one verb phrase with its noun phrase and post-modifiers, and the clause list.

    command     := filler* verb-phrase ("and" ["then"] verb-phrase)*
    verb-phrase := ACTION noun-phrase post-modifier*

Commas cut a spoken command into pieces; ``rejoin_fragments`` joins the pieces of one clause again,
``apply_corrections`` lets "no wait, the cup" replace what it corrects, ``merge_clauses`` joins a
clause that continues the one before ("..., the yellow one"), and ``choose`` picks the clause of a
rambling command to act on by TextRank keywords (the second paper's fallback).
"""

from __future__ import annotations

from saygrasp.core import lexicon as L
from saygrasp.language.exclusions_en import content_words
from saygrasp.language.grounding import Grounder
from saygrasp.language.modifiers_en import read_post_modifiers
from saygrasp.language.phrases_en import WEAK_PREPS, Clause, PhraseReader
from saygrasp.language.textrank import textrank
from saygrasp.language.tokens_en import longest_match, strip_fillers

# After a bare side ("to the left,") these may be a misheard "of": ask back.
_DANGLING_PREPS = frozenset({"on", "of", "in", "onto", "at"})
# A command that follows another may open with a connective ("and the one next to it", "also the
# mug"); it joins the command to the conversation and says nothing about the object.
_OPENING_CONNECTIVES = frozenset({"and", "also", "plus"})


def parse_clause(reader: PhraseReader, toks: list[str]) -> Clause:
    c = Clause()
    c.for_me = any(toks[k : k + 2] == ["for", "me"] for k in range(len(toks)))
    toks = strip_fillers(toks)
    while len(toks) > 1 and toks[0] in _OPENING_CONNECTIVES:
        toks = toks[1:]
    c.tokens = list(toks)
    if toks[:2] == ["do", "not"] or toks[:1] in (["never"], ["not"]) or toks[:2] == ["not", "the"]:
        c.negated = True
        toks = toks[2:] if toks[:2] == ["do", "not"] else toks[1:]
    i = reader.parse_verb(toks, 0, c)
    if c.action is None:
        i = reader.unknown_verb(toks, i, c)
    c.statement = c.action is None and bool(toks) and (toks[0] in L.STATEMENT_WORDS_EN or any(
        t in L.STATEMENT_WORDS_EN - {"is", "are", "do", "does"} for t in toks))
    target, i = reader.parse_np(toks, i)
    if c.action is None:
        # A clause that does not start with a verb may still hold one later ("yo, grab the mug").
        for k in range(1, len(toks)):
            if toks[k] in L.ACTION_VERBS_EN:
                sub = parse_clause(reader, toks[k:])
                if sub.action:
                    sub.for_me = sub.for_me or c.for_me
                    return sub
    if target is None and c.action is None:
        target, i = reader.find_np(toks, i)
    c.target = target
    c.quantity = target.quantity if target is not None else ""
    read_post_modifiers(reader, toks, i, c, c.pps)
    return c


def describing_fragment(parsed: list[Clause], chosen: Clause, object_words: set[str]) -> str | None:
    """A clause set aside that describes an object by ellipsis ("..., out of the red one", "..., heart,
    pink, one", "..., put out the green one"), or places one ("..., the left of it, ..."): its colour, size,
    side, rank or relation would narrow the command, or, with a "not" the recogniser lost, invert it.
    Rambling speech is set aside by TextRank only where it describes no such object: statements ("the
    table is big") and other commands naming their own object stay set aside."""
    aside = [cl for cl in parsed if cl is not chosen and not cl.statement
             and not (cl.action is not None and cl.target is not None and cl.target.kind == "noun")]
    ones = bool({"one", "ones"} & {t for cl in aside for t in cl.tokens})  # "right, now ...": nothing described
    for cl in aside:
        words = content_words(cl.tokens, object_words)
        if ones and any(w.kind in ("colour", "size", "shape", "side", "ordinal", "superlative") for w in words):
            return " ".join(cl.tokens)
        # "pick up the cup, the left of it, ...": a relation a misheard comma split off the object it places.
        if any(w.kind == "side" and _positional(cl.tokens, w.text) for w in words):
            return " ".join(cl.tokens)
    return None


def _positional(tokens: list[str], side: str) -> bool:
    """Whether a side word places something: "the left", "left of" (not "I left it")."""
    return any(t == side and ((k and tokens[k - 1] == "the") or tokens[k + 1:k + 2] == ["of"])
               for k, t in enumerate(tokens))


def dangling_side(clauses: list[list[str]]) -> tuple[str, str, str] | None:
    """"to the left, on the mug": a side without its "of", then a relation piece.

    It may be "left of the mug" with the "of" misheard or mis-punctuated, or
    "on the left" and "on the mug" both: either guess could be wrong, so ask.
    Returns (side, the piece as said, its reference) or None.
    """
    for a, b in zip(clauses, clauses[1:]):
        if len(a) < 2 or a[-1] not in L.DIRECTIONS_EN or a[-2] not in ("the", "in"):
            continue
        if b[0] in _DANGLING_PREPS and longest_match(b, 0, L.ACTIONS_EN) is None and len(b) > 1:
            m = longest_match(b, 0, L.RELATIONS_EN)
            ref = b[m[1]:] if m else b[1:]
            if ref:
                return a[-1], " ".join(b), " ".join(ref)
    return None


def rejoin_fragments(reader: PhraseReader, clauses: list[list[str]]) -> list[list[str]]:
    """Join pieces that a comma cut out of one clause.

    Whisper punctuates pauses: "Pick up, the red apple, left of the mug." A
    bare verb ("pick up,") continues into the next piece, and a piece that
    starts with a relation ("left of the mug") belongs to the noun phrase
    before it. Left split, the relation would be lost and a guess made.
    """
    out: list[list[str]] = []
    for c in clauses:
        if out and (_starts_with_relation(c) or _is_bare_verb(reader, out[-1]) or _continues_np(c)
                    or _for_speaker(c) or _relative_clause(c) or _noun_after_colour(out[-1], c)):
            out[-1] = out[-1] + c
        else:
            out.append(c)
    return out


def _noun_after_colour(before: list[str], tokens: list[str]) -> bool:
    """"the orange, orange": a lone noun after a piece that ends in a colour is that colour's noun.
    Whisper writes a comma between two same words ("orange orange"); split, the colour is lost."""
    if len(tokens) != 1 or not before or before[-1] not in L.COLOURS_EN:
        return False
    word = tokens[0]
    # A second colour ("the red, green") is a correction or a list, unless it repeats the first.
    return (word.isalpha() and (word not in L.COLOURS_EN or word == before[-1]) and word not in L.STOPWORDS_EN
            and word not in L.PRONOUNS_EN and word not in L.SPEAKER_EN and word not in L.CORRECTION_EN
            and word not in L.DIRECTIONS_EN and word not in L.WILDCARD_HEADS_EN)


def _relative_clause(tokens: list[str]) -> bool:
    """", which is on the plate" / ", that's closest to the bowl": Whisper puts a comma before a
    relative clause; it still says where the object before the comma is."""
    return len(tokens) > 2 and tokens[0] in ("which", "that", "who") and tokens[1] in ("is", "are")


def _for_speaker(tokens: list[str]) -> bool:
    """", for me" / ", to me": who the object is for belongs to the verb before the comma."""
    return len(tokens) == 2 and tokens[0] in ("for", "to") and tokens[1] in L.SPEAKER_EN - {"here"}


def _continues_np(tokens: list[str]) -> bool:
    """", and the banana" / ", or the cup": a second object, not a new command."""
    return (len(tokens) > 1 and tokens[0] in ("and", "or") and tokens[1] != "then"
            and longest_match(tokens, 1, L.ACTIONS_EN) is None and tokens[1] not in L.PRONOUNS_EN)


def _starts_with_relation(tokens: list[str]) -> bool:
    m = longest_match(tokens, 0, L.RELATIONS_EN)
    # One weak preposition ("to", "in", "on") starts too many other things.
    return m is not None and (m[1] > 1 or tokens[0] not in WEAK_PREPS)


def _is_bare_verb(reader: PhraseReader, tokens: list[str]) -> bool:
    clause = parse_clause(reader, tokens)
    return clause.action is not None and clause.target is None and not clause.pps and not clause.dest_pps


def apply_corrections(clauses: list[list[str]]) -> list[list[str]]:
    """"pick up the mug, no wait, the cup": the cup replaces the mug."""
    out: list[list[str]] = []
    correcting = False
    for c in clauses:
        if set(c) <= L.CORRECTION_EN:
            correcting = bool(out)
            continue
        if correcting and out:
            before = out.pop()
            starts_with_verb = longest_match(c, 0, L.ACTIONS_EN) is not None
            if not starts_with_verb:
                # Keep the verb of the corrected clause, replace what followed it.
                m = longest_match(before, 0, L.ACTIONS_EN)
                verb = before[: m[1]] if m else []
                c = verb + c
        out.append(c)
        correcting = False
    return out


def merge_clauses(parsed: list[Clause]) -> list[Clause]:
    """Join clauses that continue the one before.

    "pick up the banana, the yellow one": an appositive adds modifiers;
    "pick up the cup, then put it next to the bottle": "it" is the cup.
    """
    out: list[Clause] = []
    for cl in parsed:
        prev = out[-1] if out else None
        t = cl.target
        if prev is not None and prev.target is not None and prev.target.kind == "noun" and t is not None:
            if cl.action is None and t.kind == "wildcard":
                prev.target.colours += t.colours
                prev.target.sizes += t.sizes
                prev.target.shapes += t.shapes
                prev.target.selector = prev.target.selector or t.selector
                prev.direction = prev.direction or cl.direction
                prev.superlative = prev.superlative or cl.superlative
                prev.pps += cl.pps
                prev.post_colours += cl.post_colours
                prev.tokens += cl.tokens
                continue
            if t.kind == "pronoun" and cl.action is None and cl.pps:
                # "get the phone, it's on the book"
                prev.pps += cl.pps
                prev.tokens += cl.tokens
                continue
            if t.kind == "pronoun" and cl.action is not None:
                prev.statement = False
                prev.verb = cl.verb if prev.action is None else prev.verb
                prev.for_me = prev.for_me or cl.for_me
                prev.tokens += cl.tokens
                if cl.action == "place":
                    prev.dest_pps = prev.dest_pps + cl.pps + cl.dest_pps
                    prev.action = "place"
                else:
                    prev.pps += cl.pps
                    prev.action = cl.action if cl.action == "give" else prev.action
                continue
        out.append(cl)
    return out


def choose(g: Grounder, clauses: list[list[str]], parsed: list[Clause]) -> tuple[Clause, tuple[str, ...]]:
    """Rambling text: pick the clause to act on, ranked by TextRank keywords."""
    content = [g.normalise_en([w])[0] for c in clauses for w in c if w.isalpha() and w not in L.STOPWORDS_EN]
    ranked = textrank(content)
    rank = {w: s for w, s in ranked}
    keywords = tuple(w for w, _ in ranked[:8])

    def known(cl: Clause) -> bool:
        return cl.target is not None and cl.target.kind in ("noun", "wildcard", "pronoun") and (
            cl.target.kind != "noun" or cl.target.shape_noun or g.ground_en(cl.target.noun).status != "unknown")

    def score(cl: Clause) -> float:
        if cl.target is None or not cl.target.head:
            return 0.0
        return rank.get(g.normalise_en(cl.target.head[-1:])[0], 0.0)

    with_target = [cl for cl in parsed if cl.target is not None and cl.target.kind != "location"]
    tiers = (
        [cl for cl in with_target if cl.action and known(cl)],
        [cl for cl in with_target if known(cl)],
        [cl for cl in with_target if cl.action],
        with_target,
    )
    for tier in tiers:
        if tier:
            best = max(tier, key=score)
            return best, keywords
    return parsed[-1] if parsed else Clause(), keywords
