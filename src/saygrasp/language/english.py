"""English command parser: a small hand-written grammar over word tokens.

    command   := filler* verb-phrase ("and" ["then"] verb-phrase)*
    verb-phrase := ACTION noun-phrase post-modifier*
    noun-phrase := det* (ordinal | superlative | colour | size)* noun+ | pronoun | "me"
    post-modifier := relation noun-phrase ["and" noun-phrase] | "from the left" | "closest to me" | ...

Several clauses (commas, "but", ...) make a rambling command: every clause is
parsed, and the one to act on is chosen with TextRank keywords, preferring a
clause with an action verb and a known object (the second paper's fallback).
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field, replace

from saygrasp.core import lexicon as L
from saygrasp.language.assemble import Issue, Pieces, finish, inside_nothing, noun_phrase
from saygrasp.core.command import Command, Destination, Relation, Selector
from saygrasp.language.exclusions_en import NEGATION_WORDS, content_words, cut_exclusions
from saygrasp.language.grounding import Grounder, Grounding
from saygrasp.language.textrank import textrank

_CONTRACTIONS = (
    (r"\bi'd\b", "i would"), (r"\bi'm\b", "i am"), (r"\bit's\b", "it is"), (r"\bthat's\b", "that is"),
    (r"\bwhat's\b", "what is"), (r"\bdon't\b", "do not"), (r"\bdoesn't\b", "does not"), (r"\bcan't\b", "can not"),
    (r"\bwon't\b", "will not"), (r"\blet's\b", "let us"), (r"\byou're\b", "you are"), (r"\b(\w+)'ll\b", r"\1 will"),
    (r"\bi've\b", "i have"), (r"\bcannot\b", "can not"), (r"\bthere's\b", "there is"), (r"\bwho's\b", "who is"),
)
_MERGE = {("left", "most"): "leftmost", ("right", "most"): "rightmost", ("front", "most"): "frontmost"}
_CLAUSE_WORDS = frozenset({"but", "because", "although", "though", "since", "however"})


_GERUNDS = {"picking": "pick", "grabbing": "grab", "taking": "take", "lifting": "lift", "putting": "put",
            "placing": "place", "moving": "move", "handing": "hand", "passing": "pass", "bringing": "bring",
            "getting": "get", "fetching": "fetch", "giving": "give", "setting": "set", "dropping": "drop",
            "grasping": "grasp", "holding": "hold", "stacking": "stack"}
# Verbs that move an object somewhere: with "to the plate" they mean place.
_MOVE_VERBS = frozenset({"bring", "take", "move", "carry", "get", "fetch"})
# Verbs after which "for me" means "give it to me".
_FOR_ME_VERBS = frozenset({"get", "grab", "fetch", "bring"})
# Words of the action phrases ("i want", "can i have"): known, never an unknown verb.
_ACTION_PHRASE_WORDS = frozenset(w for phrase in L.ACTIONS_EN for w in phrase)
# One-word prepositions that also start other constructions ("to quench my thirst").
_WEAK_PREPS = frozenset({"to", "at", "by", "in", "on", "into", "onto", "toward", "towards"})
# Prepositions of motion: they say where an object goes, never where the one to pick lies.
_MOTION_PREPS = frozenset({"to", "toward", "towards"})
# After a bare side ("to the left,") these may be a misheard "of": ask back.
_DANGLING_PREPS = frozenset({"on", "of", "in", "onto", "at"})


def tokenize(text: str) -> list[str]:
    t = text.lower().replace("’", "'").replace("‘", "'")
    for pat, rep in _CONTRACTIONS:
        t = re.sub(pat, rep, t)
    # "lemon-yellow", "sky-blue": the colour is the last part.
    t = re.sub(r"\b[a-z]+-(" + "|".join(L.COLOURS_EN) + r")\b", r"\1", t)
    t = re.sub(r"(?<=[a-z])-(?=[a-z])", " ", t)
    tokens = re.findall(r"[a-z]+|[0-9]+(?:st|nd|rd|th)?|[,.;!?]", t)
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
        if tok in ",.;!?" or tok in _CLAUSE_WORDS:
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


@dataclass
class NP:
    """A noun phrase as parsed, before grounding."""

    head: list[str] = field(default_factory=list)
    colours: list[str] = field(default_factory=list)
    sizes: list[str] = field(default_factory=list)
    selector: Selector | None = None
    words: list[str] = field(default_factory=list)
    kind: str = "noun"  # noun | pronoun | speaker | wildcard | location
    quantity: str = ""  # "two", "all", "both"

    @property
    def text(self) -> str:
        return " ".join(self.words)


@dataclass
class PP:
    kind: str
    ref: NP
    ref2: NP | None = None
    words: list[str] = field(default_factory=list)
    source: bool = False  # "from the bowl": where the target is, never a destination


@dataclass
class Clause:
    """One parsed clause."""

    action: str | None = None
    verb: str = ""
    target: NP | None = None
    pps: list[PP] = field(default_factory=list)
    dest_pps: list[PP] = field(default_factory=list)  # from a second verb phrase ("... and put it on the plate")
    extra_targets: list[tuple[str, NP]] = field(default_factory=list)  # ("or"/"and", NP)
    direction: str | None = None  # ordinal direction from a post-modifier
    superlative: tuple[str, str] | None = None  # (property, words) from a post-modifier
    post_colours: list[str] = field(default_factory=list)
    to_speaker: bool = False
    negated: bool = False
    for_me: bool = False
    quantity: str = ""  # "two", "all": several objects were asked for
    statement: bool = False  # a question or remark, not a command
    side_pp: PP | None = None  # "put it on the left": a destination on the speaker's side
    middle: bool = False  # "the one in the middle": of what is not said
    unknown_verb: str = ""  # "close it on the plate": a verb that is no action of ours
    unread_reference: str = ""  # "next to the both": a relation whose object could not be read
    misplaced_relation: str = ""  # "pick up the apple to the mug": a motion preposition on what to pick
    tokens: list[str] = field(default_factory=list)  # the words it was read from (for accounting.py)


def _match(tokens: list[str], i: int, table: dict[tuple[str, ...], str]) -> tuple[str, int] | None:
    """Longest phrase of ``table`` starting at ``i``: (value, length)."""
    for n in (6, 5, 4, 3, 2, 1):
        key = tuple(tokens[i : i + n])
        if len(key) == n and key in table:
            return table[key], n
    return None


class EnglishParser:
    def __init__(self, grounder: Grounder) -> None:
        self.g = grounder
        self.object_words = grounder.vocab

    # ------------------------------------------------------------ noun phrases
    def _is_noun_word(self, tok: str) -> bool:
        if tok in L.WILDCARD_HEADS_EN and tok not in self.object_words:
            return False
        if tok in self.object_words or tok.rstrip("s") in self.object_words:
            return True
        return tok.isalpha() and tok not in L.QUANTITY_EN and tok not in L.STOPWORDS_EN and tok not in L.NP_BOUNDARY_EN and tok not in L.ACTION_VERBS_EN \
            and tok not in L.SUPERLATIVES_EN and tok not in L.ORDINALS_EN

    def parse_np(self, toks: list[str], i: int) -> tuple[NP | None, int]:
        np_ = NP()
        start = i
        n = len(toks)
        while i < n and (toks[i] in L.DETERMINERS_EN or toks[i] in L.QUANTITY_EN or tuple(toks[i : i + 2]) == ("pair", "of")):
            tok = toks[i]
            if tok in L.QUANTITY_EN:
                np_.quantity = tok
                i += 1
                continue
            if tok in ("that", "this") and (i + 1 >= n or toks[i + 1] in L.NP_BOUNDARY_EN or toks[i + 1] in ("up", "one") and i + 2 >= n):
                break
            if tok == "one" and (i + 1 >= n or not (toks[i + 1] == "of")):
                break  # "the one closest to me": "one" is the head
            i += 2 if tok == "pair" else 1
        if i < n and toks[i] in L.SPEAKER_EN:
            np_.kind = "speaker"
            np_.words = toks[start : i + 1]
            return np_, i + 1
        if i < n and toks[i] in ("you", "yourself"):
            np_.kind = "robot"
            np_.words = toks[start : i + 1]
            return np_, i + 1
        if i < n and toks[i] in L.PRONOUNS_EN:
            np_.kind = "pronoun"
            np_.words = toks[start : i + 1]
            return np_, i + 1
        while i < n:
            tok = toks[i]
            nxt = toks[i + 1] if i + 1 < n else ""
            if tok in L.ORDINALS_EN:
                np_.selector = Selector(kind="ordinal", index=L.ORDINALS_EN[tok], words=tok)
            elif tok == "last":
                np_.selector = Selector(kind="ordinal", index=-1, words=tok)
            elif tok == "far" and nxt in ("left", "right"):
                np_.selector = Selector(kind="superlative", superlative=L.SUPERLATIVES_EN[nxt], words=f"far {nxt}")
                i += 1
            elif tok in L.SUPERLATIVES_EN and not (tok in ("closest", "nearest") and nxt == "to") \
                    and not (tok in ("left", "right", "front", "back") and (nxt in ("of", "side") or not nxt)):
                np_.selector = Selector(kind="superlative", superlative=L.SUPERLATIVES_EN[tok], words=tok)  # type: ignore[arg-type]
            elif tok in L.COLOURS_EN and not (tok in self.g.en_index and not self._is_noun_word(nxt) and nxt not in L.WILDCARD_HEADS_EN):
                np_.colours.append(L.COLOURS_EN[tok])
            elif tok in L.SIZES_EN:
                np_.sizes.append(L.SIZES_EN[tok])
            elif tok in ("coloured", "colored", "sized", "looking", "and") and (np_.colours or np_.sizes):
                pass
            elif tok == "of" and np_.selector is not None and not np_.colours:
                # "the largest of the boxes", "the second of the cups"
                while i + 1 < n and (toks[i + 1] in ("the", "these", "those", "all") or toks[i + 1] in L.QUANTITY_EN):
                    i += 1
            else:
                break
            i += 1
        while i < n and self._is_noun_word(toks[i]):
            np_.head.append(toks[i])
            i += 1
        if not np_.head and i < n and toks[i] in L.WILDCARD_HEADS_EN:
            np_.kind = "wildcard"
            np_.head = [toks[i]]
            i += 1
        elif not np_.head:
            if np_.selector or np_.colours or np_.sizes:
                np_.kind = "wildcard"
                np_.head = ["one"]
            else:
                return None, start
        if np_.kind == "noun" and np_.head[-1] in L.LOCATIONS_EN:
            np_.kind = "location"
        np_.words = toks[start:i]
        return np_, i

    # ------------------------------------------------------------ clauses
    def parse_clause(self, toks: list[str]) -> Clause:
        c = Clause()
        c.for_me = any(toks[k : k + 2] == ["for", "me"] for k in range(len(toks)))
        toks = strip_fillers(toks)
        c.tokens = list(toks)
        if toks[:2] == ["do", "not"] or toks[:1] in (["never"], ["not"]) or toks[:2] == ["not", "the"]:
            c.negated = True
            toks = toks[2:] if toks[:2] == ["do", "not"] else toks[1:]
        i = self._parse_verb(toks, 0, c)
        if c.action is None:
            i = self._unknown_verb(toks, i, c)
        c.statement = c.action is None and bool(toks) and (toks[0] in L.STATEMENT_WORDS_EN or any(
            t in L.STATEMENT_WORDS_EN - {"is", "are", "do", "does"} for t in toks))
        target, i = self.parse_np(toks, i)
        if c.action is None:
            # A clause that does not start with a verb may still hold one later ("yo, grab the mug").
            for k in range(1, len(toks)):
                if toks[k] in L.ACTION_VERBS_EN:
                    sub = self.parse_clause(toks[k:])
                    if sub.action:
                        sub.for_me = sub.for_me or c.for_me
                        return sub
        if target is None and c.action is None:
            target, i = self._find_np(toks, i)
        c.target = target
        c.quantity = target.quantity if target is not None else ""
        self._post_modifiers(toks, i, c, c.pps)
        return c

    def _find_np(self, toks: list[str], i: int) -> tuple[NP | None, int]:
        for k in range(i, len(toks)):
            if self._starts_relation(toks, k):
                # "on the plate", "next to the mug": the plate is where, not what; the relation is parsed as one.
                return None, k
            np_, j = self.parse_np(toks, k)
            if np_ is not None and np_.kind in ("noun", "location"):
                return np_, j
        return None, len(toks)

    def _starts_relation(self, toks: list[str], i: int) -> bool:
        """A relation phrase with its reference starts at ``i`` ("on the plate", "next to me")."""
        m = _match(toks, i, L.RELATIONS_EN)
        if m is None:
            return False
        j = i + m[1]
        return m[1] > 1 or toks[i] not in _WEAK_PREPS or self._starts_object(toks, j)

    def _starts_object(self, toks: list[str], j: int) -> bool:
        """A noun phrase can start at ``j``: a weak preposition ("to", "in") before anything else is no relation."""
        return j < len(toks) and (toks[j] in L.DETERMINERS_EN or toks[j] in L.SPEAKER_EN or toks[j] in ("you", "yourself")
                                  or toks[j] in self.object_words or toks[j] in L.COLOURS_EN or toks[j] in L.SIZES_EN)

    def _may_be_verb(self, tok: str) -> bool:
        """Not a function word, nor a word with another role here (colour, object noun, "left", ...)."""
        return tok.isalpha() and not (
            tok in L.FUNCTION_WORDS_EN or tok in L.STATEMENT_WORDS_EN or tok in L.CORRECTION_EN
            or tok in L.COLOURS_EN or tok in L.SIZES_EN or tok in L.SUPERLATIVES_EN or tok in L.ORDINALS_EN
            or tok in L.QUANTITY_EN or tok in L.WILDCARD_HEADS_EN or tok in L.SPEAKER_EN or tok in L.LOCATIONS_EN
            or tok in L.DETERMINERS_EN or tok in L.PRONOUNS_EN or tok in _ACTION_PHRASE_WORDS
            or tok in self.g.head_index or tok in self.g.en_index or tok in ("last", "far", "number"))

    def _unknown_verb(self, toks: list[str], i: int, c: Clause) -> int:
        """"close it on the plate", "wash the mug": a verb we have no action for, then its object.

        Only a verb, a preposition, a conjunction or an adverb stands before a
        determiner or an object pronoun, and the function words are known, so a
        content word there is a verb. Skipped as an unknown noun, it would let a
        later noun phrase ("the plate") become a confident pick. Returns the
        index of the object (``i`` when there is no such verb).
        """
        if i >= len(toks) or not self._may_be_verb(toks[i]):
            return i
        j = i + 1
        while j < len(toks) and toks[j] in L.PARTICLES_EN:
            j += 1
        if j < len(toks) and toks[j] in ("me", "us") and j + 1 < len(toks) and (
                toks[j + 1] in L.DETERMINERS_EN or toks[j + 1] in L.PRONOUNS_EN):
            j += 1  # "throw me the ball"
        if j < len(toks) and toks[j] not in ("one", "of") and (toks[j] in L.DETERMINERS_EN or toks[j] in L.PRONOUNS_EN):
            c.unknown_verb = " ".join(t for t in toks[i:j] if t not in ("me", "us"))
            return j
        return i

    def _parse_verb(self, toks: list[str], i: int, c: Clause) -> int:
        m = _match(toks, i, L.ACTIONS_EN)
        if m is None:
            return i
        c.action, n = m
        c.verb = " ".join(toks[i : i + n])
        i += n
        # "i would like to have the lemon", "i need to get the cup", "i want to hold the cup": the
        # speaker is to have it; "i would like to put the apple on the plate": a place.
        wanted = _match(toks, i + 1, L.ACTIONS_EN) if c.action == "give" and toks[i : i + 1] == ["to"] else None
        if c.action == "give" and toks[i : i + 2] == ["to", "have"]:
            i += 2
        elif wanted is not None:
            c.action = "place" if wanted[0] == "place" else "give"
            i += 1 + wanted[1]
        elif c.verb.startswith("i ") and toks[i : i + 1] == ["to"] and i + 1 < len(toks) and (
                toks[i + 1] in L.COLOURS_EN or toks[i + 1] in L.SIZES_EN or toks[i + 1] in self.object_words):
            # "i want to red apple": no verb follows this "to", so it is a misheard "a" ("i want a red apple").
            i += 1
        while i < len(toks) and toks[i] in ("up", "down", "out", "over", "away"):
            i += 1
        return i

    def _post_modifiers(self, toks: list[str], i: int, c: Clause, pps: list[PP]) -> None:
        n = len(toks)
        while i < n:
            tok = toks[i]
            nxt = toks[i + 1] if i + 1 < n else ""
            rest = tuple(toks[i : i + 4])
            if tok == "out" and nxt == "of":
                ref, j2 = self.parse_np(toks, i + 2)
                if ref is not None:
                    pps.append(PP("on", ref, words=toks[i:j2], source=True))
                    i = j2
                else:
                    i += 2
            elif tok in ("up", "down", "out", "over", "away", "please", "again"):
                i += 1
            elif tok == "and" and (nxt in L.ACTION_VERBS_EN or nxt == "then"):
                j = i + 1 + (nxt == "then")
                sub = Clause()
                j = self._parse_verb(toks, j, sub)
                obj, j = self.parse_np(toks, j)
                if sub.action == "place" or sub.action == "give":
                    c.action = sub.action if c.action != "give" or sub.action == "place" else c.action
                    if sub.action == "give" and (sub.verb.endswith(" me")):
                        c.to_speaker = True
                if obj is not None and obj.kind not in ("pronoun",) and c.target is not None:
                    c.extra_targets.append(("and", obj))
                elif obj is not None and c.target is None:
                    c.target = obj
                self._post_modifiers(toks, j, c, c.dest_pps)
                return
            elif tok in ("or", "and") and c.target is not None:
                obj, j = self.parse_np(toks, i + 1 + (nxt == "either"))
                if obj is not None and obj.kind in ("noun", "wildcard"):
                    c.extra_targets.append((tok, obj))
                    i = j
                else:
                    i += 1
            elif tok == "from" and nxt in ("left", "right", "front", "back", "the") or rest[:2] == ("counting", "from"):
                j = i + (2 if tok == "counting" else 1)
                while j < n and toks[j] in ("the", "your", "my"):
                    j += 1
                if j < n and toks[j] in L.DIRECTIONS_EN and toks[j + 1 : j + 2] == ["of"]:
                    # "from the left of the bowl": where the target is now.
                    before = len(pps)
                    i = self._relation(toks, i + 1, c, pps)
                    for pp in pps[before:]:
                        pp.source = True
                elif j < n and toks[j] in L.DIRECTIONS_EN:
                    c.direction = L.DIRECTIONS_EN[toks[j]]
                    j += 1
                    if j < n and toks[j] in ("side", "end", "edge", "hand"):
                        j += 1
                    i = j
                else:
                    ref, j2 = self.parse_np(toks, i + 1)
                    if ref is not None:
                        pps.append(PP("on", ref, words=toks[i:j2], source=True))
                        i = j2
                    else:
                        i += 1
            elif tok in ("in", "at") and self._middle(toks, i + 1):
                c.middle = True
                i += 3
            elif tok == "number" and nxt in L.CARDINALS_EN and c.target is not None:
                c.target.selector = Selector(kind="ordinal", index=L.CARDINALS_EN[nxt], words=f"number {nxt}")
                i += 2
            elif tok in ("on", "at", "in", "to") and self._side(toks, i + 1) is not None:
                side, j = self._side(toks, i + 1)
                if j < n and toks[j] == "of":
                    i = self._relation(toks, i, c, pps)
                elif c.action == "place" and (c.target is None or c.target.selector is None):
                    c.side_pp = PP({"left": "left_of", "right": "right_of", "front": "in_front_of", "back": "behind"}[side],
                                   NP(kind="speaker", words=["me"]), words=toks[i:j])
                    i = j
                else:
                    c.direction = c.direction or side
                    c.superlative = c.superlative or (L.SIDE_SUPERLATIVES[side], " ".join(toks[i:j]))
                    i = j
            elif tok in ("closest", "nearest") and nxt in ("to", "me") and (nxt == "me" or (i + 2 < n and toks[i + 2] in L.SPEAKER_EN | {"you"})):
                # The robot ("you") is across the table: closest to it is farthest from the speaker.
                to_robot = nxt == "to" and toks[i + 2] == "you"
                c.superlative = ("farthest" if to_robot else "nearest", " ".join(toks[i : i + (2 if nxt == "me" else 3)]))
                i += 2 if nxt == "me" else 3
            elif tok in ("farthest", "furthest") and nxt in ("from", "away", "to", "left", "right", "") or (
                    # "the cup further to the left", with nothing to compare it to: the farthest that way.
                    tok in ("farther", "further") and nxt in ("from", "away", "to", "left", "right")):
                if nxt in ("left", "right") or (nxt == "to" and i + 3 < n and toks[i + 3] in ("left", "right")):
                    side = nxt if nxt in ("left", "right") else toks[i + 3]
                    c.superlative = (f"{side}most", " ".join(toks[i : i + (2 if nxt == side else 4)]))
                    i += 2 if nxt == side else 4
                else:
                    j = i + 1
                    while j < n and toks[j] in ("from", "away", "me", "you"):
                        j += 1
                    c.superlative = ("farthest", " ".join(toks[i:j]))
                    i = j
            elif tok == "most" and nxt in ("to", "left", "right"):
                j = i + 1
                while j < n and toks[j] in ("to", "the", "on"):
                    j += 1
                if j < n and toks[j] in ("left", "right"):
                    c.superlative = (f"{toks[j]}most", " ".join(toks[i : j + 1]))
                    i = j + 1
                else:
                    i += 1
            elif tok in ("closest", "nearest") and not nxt:
                c.superlative = ("nearest", tok)
                i += 1
            elif tok in L.COLOURS_EN and c.target is not None and c.target.kind != "speaker":
                c.post_colours.append(L.COLOURS_EN[tok])
                i += 1
            elif _match(toks, i, L.RELATIONS_EN) is not None:
                i = self._relation(toks, i, c, pps)
            else:
                i += 1

    @staticmethod
    def _middle(toks: list[str], j: int) -> bool:
        """"in the middle" / "at the centre" with no "of": between which objects is not said."""
        return toks[j : j + 1] == ["the"] and toks[j + 1 : j + 2] in (["middle"], ["center"], ["centre"]) \
            and toks[j + 2 : j + 3] != ["of"]

    def _side(self, toks: list[str], j: int) -> tuple[str, int] | None:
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

    def _relation(self, toks: list[str], i: int, c: Clause, pps: list[PP]) -> int:
        m = _match(toks, i, L.RELATIONS_EN)
        if m is None:
            return i + 1
        kind, k = m
        j = i + k
        # "put the apple on it": where to put it is asked about, not dropped (a pick's "in it" may
        # be the target's own: "the bowl that has the apple in it").
        placed_on_pronoun = c.action == "place" and j < len(toks) and toks[j] in L.PRONOUNS_EN
        if k == 1 and toks[i] in _WEAK_PREPS and j < len(toks) and not (self._starts_object(toks, j) or placed_on_pronoun):
            return j
        ref, j2 = self.parse_np(toks, j)
        if ref is None:
            if j < len(toks) and toks[j] in ("the", "a", "an"):
                # A reference begun but not read ("next to the both"): dropping the relation would
                # act on a command nobody gave.
                c.unread_reference = c.unread_reference or " ".join(toks[i:])
            return i + k
        pp = PP(kind, ref, words=toks[i:j2])
        if (k == 1 and toks[i] in _MOTION_PREPS and c.action == "pick" and c.verb not in _MOVE_VERBS and not c.dest_pps
                and ref.kind != "speaker"):  # "grab the apple, to me" is a give
            # "pick up the apple to the yellow one": "to" says where something goes, not where it lies, so it
            # locates nothing to pick (Whisper wrote it for "..., not the yellow one"): ask which is meant.
            c.misplaced_relation = c.misplaced_relation or " ".join(pp.words)
        if kind == "between" and j2 < len(toks) and toks[j2] == "and":
            ref2, j3 = self.parse_np(toks, j2 + 1)
            if ref2 is not None:
                pp.ref2 = ref2
                pp.words = toks[i:j3]
                j2 = j3
        pps.append(pp)
        return j2

    # ------------------------------------------------------------ command
    def parse(self, text: str) -> Command:
        # Exclusions first: left in, "not the red one" is a clause the chooser may act on.
        cut = cut_exclusions(self, tokenize(text))
        tokens = cut.tokens
        clauses = [strip_fillers(c) for c in split_clauses(tokens)]
        clauses = [c for c in clauses if c]
        if not clauses and cut.spans:
            return self._to_command(Clause(), text, (), cut.spans, cut.negated_action)
        if not clauses:
            return finish(Pieces(issues=[Issue("rejected", "the command is empty; say e.g. 'pick up the red apple'")]), "en", text)
        clauses = self._apply_corrections(clauses) or clauses
        clauses = self._rejoin_fragments(clauses)
        parsed = [self.parse_clause(c) for c in clauses]
        parsed = self._merge_clauses(parsed)
        keywords: tuple[str, ...] = ()
        if len(parsed) == 1:
            chosen = parsed[0]
        else:
            chosen, keywords = self._choose(clauses, parsed)
        command = self._to_command(chosen, text, keywords, cut.spans, cut.negated_action)
        fragment = self._describing_fragment(parsed, chosen)
        if fragment is not None and command.status == "ok":
            return replace(command, status="ambiguous",
                           message=f"I could not use '{fragment}' with '{' '.join(chosen.tokens)}': which one do you mean?")
        if cut.dangling and command.status == "ok":
            return replace(command, status="ambiguous", message=f"'{cut.dangling}' what? Say what to leave out, "
                                                                "e.g. 'anything but the block'")
        dangling = self._dangling_side(clauses)
        # A bare relation ("to the left, on the mug") has no object of its own: the same question.
        fragment = chosen.target is None and chosen.action is None and not chosen.unknown_verb and not chosen.statement
        if dangling is not None and (command.status == "ok" or fragment):
            side, piece, ref = dangling
            return replace(command, status="ambiguous",
                           message=f"do you mean {side} of {ref}, or {piece}?")
        return command

    def _describing_fragment(self, parsed: list[Clause], chosen: Clause) -> str | None:
        """A clause set aside that describes an object by ellipsis ("..., out of the red one", "..., heart,
        pink, one", "..., put out the green one"): its colour, size, side or rank would narrow the command, or,
        with a "not" the recogniser lost, invert it. Rambling speech is set aside by TextRank only where it
        describes no such object: statements ("the table is big") and other commands naming their own object
        stay set aside."""
        aside = [cl for cl in parsed if cl is not chosen and not cl.statement
                 and not (cl.action is not None and cl.target is not None and cl.target.kind == "noun")]
        if not {"one", "ones"} & {t for cl in aside for t in cl.tokens}:  # "right, now ...": nothing described
            return None
        for cl in aside:
            words = content_words(cl.tokens, self.object_words)
            if any(w.kind in ("colour", "size", "side", "ordinal", "superlative") for w in words):
                return " ".join(cl.tokens)
        return None

    @staticmethod
    def _dangling_side(clauses: list[list[str]]) -> tuple[str, str, str] | None:
        """"to the left, on the mug": a side without its "of", then a relation piece.

        It may be "left of the mug" with the "of" misheard or mis-punctuated, or
        "on the left" and "on the mug" both: either guess could be wrong, so ask.
        Returns (side, the piece as said, its reference) or None.
        """
        for a, b in zip(clauses, clauses[1:]):
            if len(a) < 2 or a[-1] not in L.DIRECTIONS_EN or a[-2] not in ("the", "in"):
                continue
            if b[0] in _DANGLING_PREPS and _match(b, 0, L.ACTIONS_EN) is None and len(b) > 1:
                m = _match(b, 0, L.RELATIONS_EN)
                ref = b[m[1]:] if m else b[1:]
                if ref:
                    return a[-1], " ".join(b), " ".join(ref)
        return None

    def _rejoin_fragments(self, clauses: list[list[str]]) -> list[list[str]]:
        """Join pieces that a comma cut out of one clause.

        Whisper punctuates pauses: "Pick up, the red apple, left of the mug." A
        bare verb ("pick up,") continues into the next piece, and a piece that
        starts with a relation ("left of the mug") belongs to the noun phrase
        before it. Left split, the relation would be lost and a guess made.
        """
        out: list[list[str]] = []
        for c in clauses:
            if out and (self._starts_with_relation(c) or self._is_bare_verb(out[-1]) or self._continues_np(c)
                        or self._for_speaker(c) or self._relative_clause(c) or self._noun_after_colour(out[-1], c)):
                out[-1] = out[-1] + c
            else:
                out.append(c)
        return out

    @staticmethod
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

    @staticmethod
    def _relative_clause(tokens: list[str]) -> bool:
        """", which is on the plate" / ", that's closest to the bowl": Whisper puts a comma before a
        relative clause; it still says where the object before the comma is."""
        return len(tokens) > 2 and tokens[0] in ("which", "that", "who") and tokens[1] in ("is", "are")

    @staticmethod
    def _for_speaker(tokens: list[str]) -> bool:
        """", for me" / ", to me": who the object is for belongs to the verb before the comma."""
        return len(tokens) == 2 and tokens[0] in ("for", "to") and tokens[1] in L.SPEAKER_EN - {"here"}

    @staticmethod
    def _continues_np(tokens: list[str]) -> bool:
        """", and the banana" / ", or the cup": a second object, not a new command."""
        return (len(tokens) > 1 and tokens[0] in ("and", "or") and tokens[1] != "then"
                and _match(tokens, 1, L.ACTIONS_EN) is None and tokens[1] not in L.PRONOUNS_EN)

    @staticmethod
    def _starts_with_relation(tokens: list[str]) -> bool:
        m = _match(tokens, 0, L.RELATIONS_EN)
        # One weak preposition ("to", "in", "on") starts too many other things.
        return m is not None and (m[1] > 1 or tokens[0] not in _WEAK_PREPS)

    def _is_bare_verb(self, tokens: list[str]) -> bool:
        clause = self.parse_clause(tokens)
        return clause.action is not None and clause.target is None and not clause.pps and not clause.dest_pps

    @staticmethod
    def _apply_corrections(clauses: list[list[str]]) -> list[list[str]]:
        """"pick up the mug, no wait, the cup": the cup replaces the mug."""
        out: list[list[str]] = []
        correcting = False
        for c in clauses:
            if set(c) <= L.CORRECTION_EN:
                correcting = bool(out)
                continue
            if correcting and out:
                before = out.pop()
                starts_with_verb = _match(c, 0, L.ACTIONS_EN) is not None
                if not starts_with_verb:
                    # Keep the verb of the corrected clause, replace what followed it.
                    m = _match(before, 0, L.ACTIONS_EN)
                    verb = before[: m[1]] if m else []
                    c = verb + c
            out.append(c)
            correcting = False
        return out

    @staticmethod
    def _merge_clauses(parsed: list[Clause]) -> list[Clause]:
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

    def _choose(self, clauses: list[list[str]], parsed: list[Clause]) -> tuple[Clause, tuple[str, ...]]:
        """Rambling text: pick the clause to act on, ranked by TextRank keywords."""
        content = [self.g.normalise_en([w])[0] for c in clauses for w in c if w.isalpha() and w not in L.STOPWORDS_EN]
        ranked = textrank(content)
        rank = {w: s for w, s in ranked}
        keywords = tuple(w for w, _ in ranked[:8])

        def known(cl: Clause) -> bool:
            return cl.target is not None and cl.target.kind in ("noun", "wildcard", "pronoun") and (
                cl.target.kind != "noun" or self.g.ground_en(cl.target.head).status != "unknown")

        def score(cl: Clause) -> float:
            if cl.target is None or not cl.target.head:
                return 0.0
            return rank.get(self.g.normalise_en(cl.target.head[-1:])[0], 0.0)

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

    def _np_grounding(self, np_: NP) -> Grounding | None:
        if np_.kind == "wildcard":
            return self.g.wildcard(np_.head[0])
        if np_.kind in ("noun",):
            return self.g.ground_en(np_.head)
        return None

    def _noun_phrase(self, np_: NP, grounding: Grounding | None, extra_colours=()):
        head = " ".join(np_.head) if np_.kind != "speaker" else "me"
        return noun_phrase(head, [*np_.colours, *extra_colours], np_.sizes, grounding, np_.text)

    def _exclusions(self, p: Pieces, spans: list[list[str]]) -> None:
        """The cut-out exclusions as noun phrases ("not the red one", "except the mug and the bowl")."""
        for span in spans:
            j = 0
            while j < len(span):
                np_, j = self.parse_np(span, j)
                if np_ is None:
                    break
                rest = Clause(target=np_)
                k = j
                while k < len(span) and span[k] not in ("and", "or", "nor", ","):
                    k += 1
                self._post_modifiers(span[:k], j, rest, rest.pps)
                if np_.selector is not None or rest.pps or rest.superlative or rest.direction or rest.middle:
                    # Leaving out "the one left of the mug" or "the second one" needs the relation or the
                    # rank grounded for what is left out; perception grounds names, colours and sizes only.
                    p.issues.append(Issue("ambiguous", f"I can leave out an object by its name, colour or size, not by "
                                                       f"where it is or its rank ('{' '.join(span)}'): which object do you mean?"))
                g = self._np_grounding(np_)
                if g is not None and np_.kind == "noun":
                    p.exclusion_groundings.append(g)
                p.exclusions.append(self._noun_phrase(np_, g, rest.post_colours))
                j = k + 1

    def _to_command(self, c: Clause, text: str, keywords: tuple[str, ...], spans: list[list[str]] = (),
                    negated_action: str | None = None) -> Command:
        p = Pieces(action=c.action or negated_action or "pick", keywords=keywords)
        spans = [strip_fillers(s) for s in spans]
        self._exclusions(p, spans)
        p.negated = negated_action is not None
        p.content = content_words(c.tokens + [t for s in spans for t in s], self.object_words)
        negation = next((k for k, t in enumerate(c.tokens) if t in NEGATION_WORDS and k > 0), None)
        if negation is not None:
            # A negation that is no exclusion ("the apple that is not on the plate"): its scope is not
            # understood, and dropping it would act on the opposite of what was said.
            p.issues.append(Issue("ambiguous", f"I could not use '{' '.join(c.tokens[negation:])}': say which object to "
                                               "pick up, e.g. 'the apple, not the red one'"))
        if c.negated:
            p.issues.append(Issue("rejected", "I only act on positive commands; say what to pick up instead"))
        if c.unknown_verb:
            # No action understood, so nothing to act on: the words after the verb are not reported as a
            # target ("Bramp the model" is not about an unknown 'model'; "close the mug" not about the mug).
            p.issues.append(Issue("rejected", f"'{c.unknown_verb}' is not something I can do; I can pick up, place or hand over "
                                              "an object, e.g. 'pick up the red apple'"))
            return finish(p, "en", text)
        target = c.target
        if target is not None and target.kind == "location":
            target = None
            p.issues.append(Issue("rejected", "the table is where objects stand, not an object to pick; name an object, e.g. 'the red apple'"))
        if target is not None and target.kind == "speaker":
            target = None
        if target is not None and target.kind == "pronoun":
            p.issues.append(Issue("ambiguous", f"which object do you mean by '{target.text}'?"))
            target = None
        if c.statement and not p.issues:
            p.issues.append(Issue("rejected", "that sounds like a question or a remark, not a command; say e.g. 'pick up the red apple'"))
        if target is None and not p.issues and not p.exclusions:  # an exclusion alone is asked about in finish()
            p.issues.append(Issue("rejected", "I could not find an object in the command; say e.g. 'pick up the red apple'"))
        if c.middle:
            p.issues.append(Issue("ambiguous", "in the middle of what: between which two objects?"))
        if c.misplaced_relation and not p.issues:
            p.issues.append(Issue("ambiguous", f"I could not use '{c.misplaced_relation}' for what to pick: do you "
                                               f"mean next to it, or not that one?"))
        if c.unread_reference and not p.issues:
            p.issues.append(Issue("ambiguous", f"'{c.unread_reference}': which object is that? Say it again, e.g. "
                                               "'next to the mug'"))
        if c.quantity and target is not None:
            p.issues.append(Issue("ambiguous", f"I can take one object at a time: which {' '.join(target.head)} first?"))
        for conj, other in c.extra_targets:
            if target is None:
                break
            a, b = " ".join(target.head), " ".join(other.head)
            if conj == "or":
                p.issues.append(Issue("ambiguous", f"did you mean the {a} or the {b}?"))
            else:
                p.issues.append(Issue("ambiguous", f"I can take one object at a time: the {a} or the {b} first?"))

        # Prepositional phrases: destinations for place/give, relations for the target.
        pps = [pp for pp in c.pps if pp.ref.kind != "location"]
        dest_pps = [pp for pp in c.dest_pps if pp.ref.kind != "location"]
        if p.action == "place" and not dest_pps and c.side_pp is not None:
            dest_pps = [c.side_pp]
        if p.action == "place" and not dest_pps and [pp for pp in pps if not pp.source]:
            last = [pp for pp in pps if not pp.source][-1]
            pps.remove(last)
            dest_pps = [last]
        # "you" is the robot, across the table from the speaker: turn it into the speaker's frame.
        for group in (pps, dest_pps):
            for k, pp in enumerate(group):
                if pp.ref.kind == "robot":
                    kind = {"in_front_of": "behind", "near": "behind", "left_of": "right_of", "right_of": "left_of", "behind": "behind"}.get(pp.kind, "behind")
                    group[k] = PP(kind, NP(kind="speaker", words=pp.ref.words), words=pp.words)
        speaker_pps = [pp for pp in pps if pp.ref.kind == "speaker"]
        pps = [pp for pp in pps if pp.ref.kind != "speaker"]
        if c.verb in _MOVE_VERBS and p.action in ("pick", "give") and not dest_pps:
            # "bring the banana to the plate" moves it; "take the remote to the left of the phone" names it.
            moved = [pp for pp in pps if pp.words[:1] in (["to"], ["into"], ["onto"])
                     and not set(pp.words[1:3]) & {"left", "right", "front", "back"}]
            if moved:
                p.action = "place"
                dest_pps = [moved[-1]]
                pps.remove(moved[-1])
        if c.for_me and p.action == "pick" and c.verb in _FOR_ME_VERBS:
            p.action = "give"
        if speaker_pps and p.action in ("give", "pick") and any(pp.words[:1] == ["to"] for pp in speaker_pps):
            p.action = "give"
            speaker_pps = [pp for pp in speaker_pps if pp.words[:1] != ["to"]]
        if c.to_speaker or p.action == "give":
            p.action = "give" if p.action != "place" else "place"

        selector = target.selector if target is not None else None
        if c.superlative and selector is None:
            selector = Selector(kind="superlative", superlative=c.superlative[0], words=c.superlative[1])  # type: ignore[arg-type]
        if selector is not None and selector.kind == "ordinal":
            direction = c.direction
            if selector.index == -1:
                selector = Selector(kind="ordinal", index=1, direction={"left": "right", "right": "left", "front": "back", "back": "front"}.get(direction or "", None), words=selector.words)
            else:
                selector = Selector(kind="ordinal", index=selector.index, direction=direction, words=selector.words)  # type: ignore[arg-type]
            if selector.direction is None:
                p.issues.append(Issue("ambiguous", f"'{selector.words}' counting from which side: left, right, front or back?"))
        for pp in speaker_pps:
            if selector is None and p.action != "place":
                sup = {"in_front_of": "nearest", "near": "nearest", "left_of": "leftmost", "right_of": "rightmost", "behind": "farthest"}.get(pp.kind)
                if sup:
                    selector = Selector(kind="superlative", superlative=sup, words=" ".join(pp.words))  # type: ignore[arg-type]
            elif p.action == "place" and not dest_pps:
                dest_pps = [pp]
        p.selector = selector

        if target is not None:
            p.target_grounding = self._np_grounding(target)
            p.target = self._noun_phrase(target, p.target_grounding, c.post_colours)
        # "left of it", "put the mug in front of it": a pronoun as the reference names no object in a lone
        # command (Whisper also inserts one: "the cup left of it, elephant"); ask rather than act without it.
        place_ref = dest_pps[-1].ref if p.action == "place" and dest_pps else None
        for ref in [pp.ref for pp in pps[:1]] + ([place_ref] if place_ref is not None else []):
            if ref.kind == "pronoun" and not any(i.status == "ambiguous" for i in p.issues):
                p.issues.append(Issue("ambiguous", f"which object do you mean by '{ref.text}'?"))
        if pps:
            pp = pps[0]
            g1 = self._np_grounding(pp.ref)
            ref = self._noun_phrase(pp.ref, g1)
            ref2 = None
            if g1:
                p.relation_groundings.append(g1)
            if pp.kind == "between":
                if pp.ref2 is None:
                    p.issues.append(Issue("ambiguous", f"between the {ref.head} and what?"))
                else:
                    g2 = self._np_grounding(pp.ref2)
                    if g2:
                        p.relation_groundings.append(g2)
                    ref2 = self._noun_phrase(pp.ref2, g2)
            p.relation = Relation(kind=pp.kind, reference=ref, reference2=ref2, words=" ".join(pp.words))  # type: ignore[arg-type]
        if p.action == "give":
            p.destination = Destination(kind="near", reference=None, words="me")
        elif p.action == "place" and dest_pps:
            pp = dest_pps[-1]
            if pp.ref.kind == "speaker":
                p.destination = Destination(kind=pp.kind if pp.kind != "on" else "near", reference=None, words=" ".join(pp.words))  # type: ignore[arg-type]
            elif pp.ref.kind in ("noun", "wildcard"):
                g = self._np_grounding(pp.ref)
                p.destination_grounding = g
                ref2 = None
                if pp.kind == "between" and pp.ref2 is not None:
                    g2 = self._np_grounding(pp.ref2)
                    if g2:
                        p.relation_groundings.append(g2)
                    ref2 = self._noun_phrase(pp.ref2, g2)
                kind = "near" if pp.kind == "between" and ref2 is None else pp.kind
                p.destination = Destination(kind=kind, reference=self._noun_phrase(pp.ref, g), words=" ".join(pp.words), reference2=ref2)  # type: ignore[arg-type]
        self._check_inside(p)
        return finish(p, "en", text)

    def _check_inside(self, p: Pieces) -> None:
        """Ask back when the target is found or put *in* an object that holds nothing (``inside_nothing``)."""
        found = inside_nothing(p, self.g.category_of, lambda words: words.split()[:1] in (["in"], ["inside"], ["into"], ["within"]))
        if found is not None:
            part, where = found
            head, target = part.reference.head, p.target.head
            question = f"did you mean the {target} and the {head}?" if where == "find" else f"where should I put the {target}?"
            p.issues.append(Issue("ambiguous", f"'{part.words}': nothing goes in the {head}; {question}"))
