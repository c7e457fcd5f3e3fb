"""English noun phrases and verbs: the parsed shapes (``NP``, ``PP``, ``Clause``) and the reader.

    noun-phrase := det* (ordinal | superlative | colour | size | shape)* noun+ | pronoun | "me"
    verb        := ACTION particle*   ("pick up", "i would like to have")

``PhraseReader`` knows the library's words (an object noun is never read as a
verb, a colour that names an object is a noun) and reads one phrase at a
position of a token list, returning the phrase and the position after it.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from saygrasp.core import lexicon as L
from saygrasp.core.command import Selector
from saygrasp.language.grounding import Grounder
from saygrasp.language.shapes import SHAPE_NOUNS_EN, is_shape_noun_en, shape_compound_en, shape_en
from saygrasp.language.tokens_en import longest_match

# Words of the action phrases ("i want", "can i have"): known, never an unknown verb.
ACTION_PHRASE_WORDS = frozenset(w for phrase in L.ACTIONS_EN for w in phrase)
# One-word prepositions that also start other constructions ("to quench my thirst").
WEAK_PREPS = frozenset({"to", "at", "by", "in", "on", "into", "onto", "toward", "towards"})
# Verbs that move an object somewhere: with "to the plate" they mean place.
MOVE_VERBS = frozenset({"bring", "take", "move", "carry", "get", "fetch"})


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
    shapes: list[tuple[str, ...]] = field(default_factory=list)  # the classes of each shape word said
    shape_noun: bool = False  # the noun is a shape the library has no word for ("the cylinder"): not grounded
    name: list[str] = field(default_factory=list)  # the library name said, when longer than ``head`` ("red apple")

    @property
    def noun(self) -> list[str]:
        """The words to ground: the library name said whole, else the head."""
        return self.name or self.head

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


def _determiners(toks: list[str], i: int, np_: NP) -> int:
    """Skip "the", "a pair of", "two" (kept as ``np_.quantity``) before a noun phrase."""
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
    return i


def _person(tok: str | None) -> str | None:
    """The kind of a noun phrase that is one word naming no object: the speaker, the robot, a pronoun."""
    if tok in L.SPEAKER_EN:
        return "speaker"
    if tok in ("you", "yourself"):
        return "robot"
    if tok in L.PRONOUNS_EN:
        return "pronoun"
    return None


class PhraseReader:
    """Reads noun phrases and verbs against one library's words (``grounder``)."""

    def __init__(self, grounder: Grounder) -> None:
        self.g = grounder
        self.object_words = grounder.vocab

    # ------------------------------------------------------------ noun phrases
    def is_noun_word(self, tok: str) -> bool:
        if tok in L.WILDCARD_HEADS_EN and tok not in self.object_words:
            return False
        if tok in self.object_words or tok.rstrip("s") in self.object_words:
            return True
        return tok.isalpha() and tok not in L.QUANTITY_EN and tok not in L.STOPWORDS_EN and tok not in L.NP_BOUNDARY_EN and tok not in L.ACTION_VERBS_EN \
            and tok not in L.SUPERLATIVES_EN and tok not in L.ORDINALS_EN

    def parse_np(self, toks: list[str], i: int) -> tuple[NP | None, int]:
        np_ = NP()
        start = i
        i = _determiners(toks, i, np_)
        kind = _person(toks[i]) if i < len(toks) else None
        if kind is not None:
            np_.kind = kind
            np_.words = toks[start : i + 1]
            return np_, i + 1
        first = i
        i = self._modifiers(toks, i, np_)
        head_at = i
        i = self._head(toks, i, np_)
        if not np_.head:
            return None, start
        if np_.kind == "noun" and head_at > first:
            self._name_said_whole(toks, first, head_at, i, np_)
        if np_.kind == "noun" and np_.head[-1] in L.LOCATIONS_EN:
            np_.kind = "location"
        if np_.kind == "noun" and is_shape_noun_en(np_.head, self.object_words):
            np_.shape_noun = True
            np_.shapes += [shape_en(w) for w in np_.head]
        np_.words = toks[start:i]
        return np_, i

    def _modifiers(self, toks: list[str], i: int, np_: NP) -> int:
        """Ordinals, superlatives, colours, sizes and shapes before the noun ("the second big red ...")."""
        n = len(toks)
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
            elif tok in L.COLOURS_EN and not (tok in self.g.en_index and not self.is_noun_word(nxt) and nxt not in L.WILDCARD_HEADS_EN):
                np_.colours.append(L.COLOURS_EN[tok])
            elif tok in L.SIZES_EN:
                np_.sizes.append(L.SIZES_EN[tok])
            elif shape_compound_en(toks, i)[1]:  # "the box shaped thing"
                np_.shapes.append(shape_compound_en(toks, i)[0])
                i += 1
            elif tok in L.SHAPE_WORDS_EN and tok not in self.object_words and (
                    tok not in SHAPE_NOUNS_EN or self._noun_follows(toks, i + 1)):
                # A shape word before the noun; a shape noun where the noun goes is the noun ("the cylinder").
                np_.shapes.append(L.SHAPE_WORDS_EN[tok])
            elif tok in ("coloured", "colored", "sized", "looking", "and") and (np_.colours or np_.sizes or np_.shapes):
                pass
            elif tok == "of" and np_.selector is not None and not np_.colours:
                # "the largest of the boxes", "the second of the cups"
                while i + 1 < n and (toks[i + 1] in ("the", "these", "those", "all") or toks[i + 1] in L.QUANTITY_EN):
                    i += 1
            else:
                break
            i += 1
        return i

    def _name_said_whole(self, toks: list[str], first: int, head_at: int, end: int, np_: NP) -> None:
        """A library name that starts with modifier words ("tall mug", "big box"), said whole, is that name.

        Its size and shape words name the object, not a ranking or a shape to check: read as a size,
        "the tall mug" of a user's object was the built-in mug, the tallest one. Its colour word stays
        a colour where the object is listed with it ("red apple"), so a green apple is still no red one.
        """
        for k in range(first, head_at):
            words = toks[k:head_at]
            if not all(w in L.COLOURS_EN or w in L.SIZES_EN or w in L.SHAPE_WORDS_EN for w in words):
                continue
            named = self.g.en_index.get(" ".join(self.g.normalise_en(toks[k:end])))
            if named:
                break
        else:
            return
        own_colours = {c for name in named for c in self.g.colours[name]}
        kept = 0  # the name's leading colour words that stay colours: not repeated in the head
        while kept < len(words) and words[kept] in L.COLOURS_EN and L.COLOURS_EN[words[kept]] in own_colours:
            kept += 1
        for w in words[kept:]:
            if w in L.SIZES_EN and L.SIZES_EN[w] in np_.sizes:
                np_.sizes.remove(L.SIZES_EN[w])
            elif w in L.COLOURS_EN and L.COLOURS_EN[w] in np_.colours:
                np_.colours.remove(L.COLOURS_EN[w])
            elif w in L.SHAPE_WORDS_EN and L.SHAPE_WORDS_EN[w] in np_.shapes:
                np_.shapes.remove(L.SHAPE_WORDS_EN[w])
        np_.name = toks[k:end]
        np_.head = toks[k + kept:end]

    def _noun_follows(self, toks: list[str], j: int) -> bool:
        """More of the noun phrase follows at ``j``: a noun, a wildcard head or another modifier."""
        if j >= len(toks):
            return False
        nxt = toks[j]
        if nxt == "and":
            return j + 1 < len(toks) and (toks[j + 1] in L.COLOURS_EN or toks[j + 1] in L.SIZES_EN or toks[j + 1] in L.SHAPE_WORDS_EN)
        return (nxt in L.WILDCARD_HEADS_EN or nxt in L.COLOURS_EN or nxt in L.SIZES_EN or nxt in L.SHAPE_WORDS_EN
                or self.is_noun_word(nxt))

    def _head(self, toks: list[str], i: int, np_: NP) -> int:
        """The noun words; with none, a wildcard ("one", "thing"), or "one" when modifiers were said."""
        n = len(toks)
        while i < n and self.is_noun_word(toks[i]):
            np_.head.append(toks[i])
            i += 1
        if not np_.head and i < n and toks[i] in L.WILDCARD_HEADS_EN:
            np_.kind = "wildcard"
            np_.head = [toks[i]]
            i += 1
        elif not np_.head and (np_.selector or np_.colours or np_.sizes or np_.shapes):
            np_.kind = "wildcard"
            np_.head = ["one"]
        return i

    def find_np(self, toks: list[str], i: int) -> tuple[NP | None, int]:
        for k in range(i, len(toks)):
            if self.starts_relation(toks, k):
                # "on the plate", "next to the mug": the plate is where, not what; the relation is parsed as one.
                return None, k
            np_, j = self.parse_np(toks, k)
            if np_ is not None and np_.kind in ("noun", "location"):
                return np_, j
        return None, len(toks)

    def starts_relation(self, toks: list[str], i: int) -> bool:
        """A relation phrase with its reference starts at ``i`` ("on the plate", "next to me")."""
        m = longest_match(toks, i, L.RELATIONS_EN)
        if m is None:
            return False
        j = i + m[1]
        return m[1] > 1 or toks[i] not in WEAK_PREPS or self.starts_object(toks, j)

    def starts_object(self, toks: list[str], j: int) -> bool:
        """A noun phrase can start at ``j``: a weak preposition ("to", "in") before anything else is no relation."""
        return j < len(toks) and (toks[j] in L.DETERMINERS_EN or toks[j] in L.SPEAKER_EN or toks[j] in ("you", "yourself")
                                  or toks[j] in self.object_words or toks[j] in L.COLOURS_EN or toks[j] in L.SIZES_EN)

    # ------------------------------------------------------------ verbs
    def may_be_verb(self, tok: str) -> bool:
        """Not a function word, nor a word with another role here (colour, object noun, "left", ...)."""
        return tok.isalpha() and not (
            tok in L.FUNCTION_WORDS_EN or tok in L.STATEMENT_WORDS_EN or tok in L.CORRECTION_EN
            or tok in L.COLOURS_EN or tok in L.SIZES_EN or tok in L.SUPERLATIVES_EN or tok in L.ORDINALS_EN
            or tok in L.QUANTITY_EN or tok in L.WILDCARD_HEADS_EN or tok in L.SPEAKER_EN or tok in L.LOCATIONS_EN
            or tok in L.DETERMINERS_EN or tok in L.PRONOUNS_EN or tok in ACTION_PHRASE_WORDS
            or tok in self.g.head_index or tok in self.g.en_index or tok in ("last", "far", "number"))

    def unknown_verb(self, toks: list[str], i: int, c: Clause) -> int:
        """"close it on the plate", "wash the mug": a verb we have no action for, then its object.

        Only a verb, a preposition, a conjunction or an adverb stands before a
        determiner or an object pronoun, and the function words are known, so a
        content word there is a verb. Skipped as an unknown noun, it would let a
        later noun phrase ("the plate") become a confident pick. Returns the
        index of the object (``i`` when there is no such verb).
        """
        if i >= len(toks) or not self.may_be_verb(toks[i]):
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

    def parse_verb(self, toks: list[str], i: int, c: Clause) -> int:
        m = longest_match(toks, i, L.ACTIONS_EN)
        if m is None:
            return i
        c.action, n = m
        c.verb = " ".join(toks[i : i + n])
        i += n
        # "i would like to have the lemon", "i need to get the cup", "i want to hold the cup": the
        # speaker is to have it; "i would like to put the apple on the plate": a place.
        wanted = longest_match(toks, i + 1, L.ACTIONS_EN) if c.action == "give" and toks[i : i + 1] == ["to"] else None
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
