"""Polarity check: was a negation said that the reading lost, or heard that was not said?

A negation is the one kind of word whose loss inverts a command: espeak's "pick up the apple, not
the red one" read by Whisper base as "Pick up the apple, red one." asks for the red apple, the one
the user excluded. Whisper drops short unstressed words ("not the") when the words around them
make a sentence without them, and the parser reads the fragment left behind as an appositive that
narrows the target. So wherever the grammar lets an exclusion in (a clause boundary: a comma or
period before a fragment, "but", in Mandarin also a trailing 的-phrase), the readings that differ
from the heard one only by an exclusion marker are generated from a small table of markers
(``NEGATION_MARKERS_EN`` / ``_ZH``: inserted at the boundary, and removed where the reading has one),
parsed, and those that ask for a different target or exclusion set are scored by Whisper on this
audio (teacher forcing, mean token log-probability on the whole window after the scoring examples,
as the vocabulary-only decode's check scores). When one scores within ``NEGATION_MARGIN`` of the
heard reading the recogniser cannot tell the two commands apart: the transcript is "unclear"
(doubt "negation") and the user is asked which was meant, never acted on.

A reading without a boundary or marker ("pick up the red apple") costs nothing here.
"""

from __future__ import annotations

import logging
import re
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

from saygrasp.core import lexicon as L
from saygrasp.core.command import Command, NounPhrase
from saygrasp.speech.candidates import SWAP_DISTANCE
from saygrasp.speech.doubt import ReadingDoubt
from saygrasp.speech.sounds import sound_distance_en
from saygrasp.speech.vocabulary import EXAMPLES_EN, EXAMPLES_ZH

if TYPE_CHECKING:  # run time would close a circle: readings -> correction -> polarity (polarity_words)
    from saygrasp.speech.readings import Reading, ReadText
    from saygrasp.speech.whisper import Encoding

log = logging.getLogger(__name__)

# Exclusion markers the language stage reads (language/exclusions_en.py), as said before an
# excluded noun phrase. Every one is removed where a reading has it; the first INSERTED_EN of them
# are inserted at a boundary (each insertion is one more text to score).
NEGATION_MARKERS_EN: tuple[str, ...] = ("not", "but not", "except", "and not", "except for", "other than",
                                        "rather than", "instead of", "never")
INSERTED_EN = 3  # "not", "but not", "except"
# Said after a marker when the fragment has no determiner of its own ("not [the] red one").
DETERMINER_EN = "the"
# Mandarin (language/mandarin.py's _EXCLUDE): inserted before a 的-phrase, removed where heard.
NEGATION_MARKERS_ZH: tuple[str, ...] = ("不要", "不是", "别拿", "不拿", "别")
INSERTED_ZH = 2  # 不要, 不是
# The words whose presence decides a command's polarity (any marker above, "anything but", "don't"):
# a correction of the transcript may never add or remove one (``polarity_words``).
POLARITY_WORDS_EN = frozenset({"not", "never", "no", "except", "excluding", "but", "other", "rather", "instead"})
POLARITY_CHARS_ZH = frozenset("不别除没")


def polarity_words(text: str, language: str) -> tuple[str, ...]:
    """The polarity-deciding words of ``text``, in order ("n't" counts as "not")."""
    if language == "zh":
        return tuple(ch for ch in text if ch in POLARITY_CHARS_ZH)
    words = re.findall(r"[a-z]+(?:'[a-z]+)?", text.lower())
    return tuple("not" if w.endswith("n't") else w for w in words
                 if w in POLARITY_WORDS_EN or w.endswith("n't"))


# Languages the recogniser checks. Mandarin's alternatives are generated (and unit-tested) but its
# margin is not fitted on zh-baker yet, so it is off rather than guessed.
POLARITY_LANGUAGES = ("en",)

# Mean token log-probability (nats) by which an alternative may fall short of the heard reading and
# still doubt it. Fitted with
#   .venv/bin/python benchmarks/negation_margin_fit.py --split dev|heldout --out out/negation_<split>.jsonl
# en-joe (no negation said): dev 215 readings, 6 got a rival at all, the closest 0.57 below the heard
# one (held-out 211: 4, closest 0.60), so no false alarm below ~0.55 (insertions/removals; the
# sound-alike replacements came later and were only generated on those readings, not rescored).
# espeak negated commands whose reading lost the negation (en-us/en-gb, 140/175/200 wpm): the
# reported "..., red one" 0.26; "accept the green one" for "except" 0.13-0.22; "the toy figure"
# -0.10; "heart, yellow one" 0.08; most others ("out of the mug", "telephone") 0.4-2.0 (not caught).
# Readings that kept their negation scored its removal 0.06-2.1 below (3 of ~100 under 0.3: asked
# again, safe). 0.3 sits between the caught cluster and the closest clean rival.
NEGATION_MARGIN = 0.3

_INTERNAL_PUNCT = re.compile(r"[,;:.!?]\s+(?=[^\W\d_])|\bbut\s+(?=[^\W\d_])", re.IGNORECASE)
_FRAGMENT_END = re.compile(r"[,;:.!?]")
_DETERMINERS_EN = frozenset({"the", "a", "an", "this", "that", "these", "those", "my", "your", "any", "some"})
_ZH_PUNCT = "，,。；;！!？?、"
# "红色的那个": a 的-phrase may end in a demonstrative + classifier, never in a noun ("红色的苹果" is no fragment).
_ZH_DEMONSTRATIVE = "(?:[那这一][个只本把支根瓶块张件颗])"


# Words the parser reads for themselves: never a misheard marker.
_MEANINGFUL_EN = (L.ACTION_VERBS_EN | L.CORRECTION_EN | frozenset(L.COLOURS_EN) | frozenset(L.SIZES_EN)
                  | frozenset(L.DIRECTIONS_EN))


@dataclass(frozen=True)
class Alternative:
    """A reading that differs from ``source`` only by an exclusion marker."""

    text: str
    source: str  # the heard text it was made from
    marker: str
    inserted: bool  # True: the marker was added; False: the reading's marker was removed


def _after_sentence_end(text: str, pos: int) -> bool:
    return bool(re.search(r"[.!?]\s*$", text[:pos]))


def _cased(marker: str, fragment: str, sentence_start: bool) -> tuple[str, str]:
    """A marker opening a new sentence takes its capital from the fragment's first word."""
    if not sentence_start:
        return marker, fragment
    first = fragment.split(" ", 1)[0]
    if first != "I" and first[:1].isupper():
        fragment = fragment[:1].lower() + fragment[1:]
    return marker[:1].upper() + marker[1:], fragment


def _insertions_en(text: str) -> list[Alternative]:
    out: list[Alternative] = []
    for m in _INTERNAL_PUNCT.finditer(text):
        pos = m.end()
        rest = text[pos:]
        end = _FRAGMENT_END.search(rest)
        fragment = rest[: end.start()] if end else rest
        words = fragment.lower().split()
        if not words or words[0] in {w for mk in NEGATION_MARKERS_EN for w in mk.split()}:
            continue  # already an exclusion (the removals cover it)
        determiners = [""] if words[0] in _DETERMINERS_EN else ["", DETERMINER_EN + " "]
        for marker in NEGATION_MARKERS_EN[:INSERTED_EN]:
            if marker.startswith("but ") and m.group(0).lower().startswith("but"):
                marker = marker[len("but "):]  # "but" is there already: "but [not] the red one"
            for det in determiners:
                mk, frag = _cased(marker, rest, _after_sentence_end(text, pos))
                out.append(Alternative(f"{text[:pos]}{mk} {det}{frag}", text, marker, True))
        out += _substitutions_en(text, pos, rest)
    return out


def _substitutions_en(text: str, pos: int, rest: str) -> list[Alternative]:
    """The marker misheard as a sound-alike word opening the fragment ("accept the green one" for
    "except", "hot green one" for "not", "put out the green one" for "but not"): the first one or
    two words replaced by a marker they sound like (``candidates.SWAP_DISTANCE``, the sound-alike
    bar of the candidate readings)."""
    out: list[Alternative] = []
    spans = list(re.finditer(r"[^\W\d_]+", rest))
    for n in (1, 2):
        if len(spans) <= n or _FRAGMENT_END.search(rest[: spans[n - 1].end()]):
            break  # the fragment must go on after the replaced words
        said = rest[: spans[n - 1].end()]
        if any(w.group(0).lower() in _MEANINGFUL_EN for w in spans[:n]):
            break  # a verb, colour or correction the parser reads is a word of its own, no misheard marker
        for marker in NEGATION_MARKERS_EN[:INSERTED_EN]:
            if said.lower() != marker and sound_distance_en(said.lower(), marker) <= SWAP_DISTANCE:
                mk = marker[:1].upper() + marker[1:] if said[:1].isupper() else marker
                out.append(Alternative(text[:pos] + mk + rest[spans[n - 1].end():], text, marker, True))
    return out


def _np_boundary_substitutions_en(text: str) -> list[Alternative]:
    """A marker misheard between two noun phrases with no comma ("hand me the mug accept the yellow one"
    for "... except the yellow one"): a word right before a determiner, after the sentence's first words,
    that is no function word or meaningful word of its own, replaced by a marker it sounds like."""
    # Words that join two noun phrases by meaning ("beside", "near", "between", "located") are no marker.
    joining = {w for phrase in L.RELATIONS_EN for w in phrase} | {"either", "neither", "located", "lying", "sitting"}
    out: list[Alternative] = []
    # Articles only: "that" / "this" after a noun usually open a relative clause, not a second phrase.
    for m in re.finditer(r"(?<=[^\W\d_] )([^\W\d_]+)(?= (?:the|a|an)\b)", text, re.IGNORECASE):
        word = m.group(1).lower()
        if word in L.STOPWORDS_EN or word in _MEANINGFUL_EN or word in POLARITY_WORDS_EN or word in joining:
            continue
        out += [a for a in _substitutions_en(text, m.start(), text[m.start():]) if a.text != text]
    return out


def _removals_en(text: str) -> list[Alternative]:
    out: list[Alternative] = []
    for marker in NEGATION_MARKERS_EN:
        for m in re.finditer(r"\b" + re.escape(marker) + r"\b\s*", text, re.IGNORECASE):
            before, after = text[: m.start()], text[m.end():]
            variants = [after]
            det = re.match(re.escape(DETERMINER_EN) + r"\b\s*", after, re.IGNORECASE)
            if det:
                variants.append(after[det.end():])  # "not the red one" for a said "red one"
            for rest in variants:
                if not rest.strip() or not re.match(r"[^\W\d_]", rest):
                    continue
                if m.group(0)[:1].isupper():
                    rest = rest[:1].upper() + rest[1:]
                out.append(Alternative(before + rest, text, marker, False))
    return out


def _de_phrase_starts(text: str) -> list[int]:
    """Where a Mandarin 的-phrase that could be an excluded description starts: after a clause
    boundary (punctuation), or the trailing colour/size + 的 run after a noun ("拿苹果红色的")."""
    starts: list[int] = []
    for m in re.finditer(f"[{re.escape(_ZH_PUNCT)}]+", text):
        rest = text[m.end():]
        clause = re.split(f"[{re.escape(_ZH_PUNCT)}]", rest, maxsplit=1)[0]
        if "的" in clause:
            starts.append(m.end())
    words = sorted(set(L.COLOURS_ZH) | set(L.SIZES_ZH), key=len, reverse=True)
    trailing = re.search("(?:" + "|".join(map(re.escape, words)) + ")+的" + _ZH_DEMONSTRATIVE + "?["
                         + re.escape(_ZH_PUNCT) + "]*$", text)
    if trailing and trailing.start() > 0 and text[trailing.start() - 1] not in _ZH_PUNCT:
        starts.append(trailing.start())
    return sorted(set(starts))


def _alternatives_zh(text: str) -> list[Alternative]:
    out: list[Alternative] = []
    for pos in _de_phrase_starts(text):
        if any(text.startswith(mk, pos) or text[:pos].endswith(mk) for mk in NEGATION_MARKERS_ZH):
            continue
        for marker in NEGATION_MARKERS_ZH[:INSERTED_ZH]:
            out.append(Alternative(text[:pos] + marker + text[pos:], text, marker, True))
    for marker in NEGATION_MARKERS_ZH:
        for m in re.finditer(re.escape(marker), text):
            clause = re.split(f"[{re.escape(_ZH_PUNCT)}]", text[m.end():], maxsplit=1)[0]
            if "的" in clause and m.end() < len(text):
                out.append(Alternative(text[: m.start()] + text[m.end():], text, marker, False))
    return out


def alternatives(texts: Sequence[str], language: str) -> list[Alternative]:
    """Readings that differ from one of ``texts`` (the heard readings) only by an exclusion marker at a
    boundary where the language stage reads one; none equal to a heard text, each text once."""
    heard = {_norm(t) for t in texts}
    seen: set[str] = set()
    out: list[Alternative] = []
    for text in dict.fromkeys(t for t in texts if t and t.strip()):
        made = _alternatives_zh(text) if language == "zh" else _insertions_en(text) + _np_boundary_substitutions_en(text) + _removals_en(text)
        for alt in made:
            key = _norm(alt.text)
            if key not in heard and key not in seen:
                seen.add(key)
                out.append(alt)
    return out


def _norm(text: str) -> str:
    return re.sub(r"[\W_]+", " ", text.lower()).strip()


def _phrase_key(np_: NounPhrase) -> tuple:
    return (tuple(np_.object_names), tuple(sorted(np_.colours)), tuple(sorted(np_.sizes)))


def polarity_key(command: Command | None) -> tuple:
    """Which object a command takes and which it must not: the target and the set of exclusions."""
    if command is None:
        return ("none",)
    return (_phrase_key(command.target), frozenset(_phrase_key(e) for e in command.exclusions))


def _said(text: str) -> str:
    text = text.strip().rstrip(".。!！")
    return text[:1].lower() + text[1:] if text[1:2].islower() or text[1:2] == " " else text


@dataclass(frozen=True)
class PolarityCheck:
    """What the check found: the likeliest rival reading (None: no boundary or marker gave one that
    asks for another object), the heard text it was made from, ``gap`` = heard minus rival in mean
    token log p (positive: the rival fits the audio worse), and how many texts were scored."""

    rival: str | None = None
    source: str = ""
    gap: float = float("inf")
    scored: int = 0

    def doubt(self, margin: float = NEGATION_MARGIN) -> ReadingDoubt | None:
        if self.rival is None or self.gap > margin:
            return None
        return ReadingDoubt("negation", f"I am not sure whether you said '{_said(self.source)}' or "
                                        f"'{_said(self.rival)}'; please say it again")


def check_polarity(heard: Sequence[str], command: Command | None, language: str, parse: Callable[[str], Command],
                   score: Callable[[list[str]], list[float]],
                   propose: Callable[[list[str]], list[float]] | None = None) -> PolarityCheck:
    """The rival reading of ``heard`` that differs only by an exclusion marker, and how it scores.

    ``heard``: the reading's texts (the corrected one first, then Whisper's own words);
    ``command``: the parse of the first; ``parse(text) -> Command``; ``score(texts) -> [mean token
    log p]`` on this audio (the exact scorer: whole window, after the examples); ``propose``: a
    cheaper scorer that only ranks the rivals when there are several, so that the exact one scores
    the heard texts and one rival (None: every rival is scored exactly). Only a command that would
    act (status ok or ambiguous) is checked."""
    if command is None or command.status not in ("ok", "ambiguous"):
        return PolarityCheck()
    key = polarity_key(command)
    rivals = []
    own_texts = [heard[0]]
    for text in dict.fromkeys(t for t in heard[1:] if t and t != heard[0]):
        # Whisper's own words, when they exclude otherwise than the final reading: a correction that
        # made "Pick up the apple, not yellow one." into "... to the yellow one." dropped a heard
        # negation; it is a rival like any other (its score is Whisper's evidence for it).
        other = parse(text)
        if other.status in ("ok", "ambiguous") and polarity_key(other)[1] != key[1]:
            rivals.append(Alternative(text, heard[0], "", False))
        else:
            own_texts.append(text)
    for alt in alternatives(heard, language):
        other = parse(alt.text)
        if other.status in ("ok", "ambiguous") and polarity_key(other) != key:
            rivals.append(alt)
    if not rivals:
        return PolarityCheck()
    scored = 0
    if propose is not None and len(rivals) > 1:
        cheap = propose([a.text for a in rivals])
        scored += len(rivals)
        rivals = [max(zip(rivals, cheap), key=lambda x: x[1])[0]]
    texts = list(dict.fromkeys(own_texts))
    scores = score([*texts, *(a.text for a in rivals)])
    scored += len(scores)
    best_own = max(scores[: len(texts)])
    best_i = max(range(len(rivals)), key=lambda i: scores[len(texts) + i])
    best, best_score = rivals[best_i], scores[len(texts) + best_i]
    log.info("polarity: %r %.3f vs heard %r %.3f", best.text, best_score, texts, best_own)
    return PolarityCheck(best.text, best.source, best_own - best_score, scored)


def polarity_doubt(reading: Reading, encoding: Encoding, read_text: ReadText) -> ReadingDoubt | None:
    """A reading that differs from the final one only by an exclusion marker and asks for another
    object, scored about as likely on this audio: the ReadingDoubt, else None. Scored as the
    vocabulary-only decode's check scores: mean token log p on the whole window, after the example
    sentences."""
    if not reading.text or reading.command is None or reading.language not in POLARITY_LANGUAGES:
        return None
    language = reading.language
    tokenizer = encoding.tokenizer(language)
    prefix = tokenizer.encode(" " + (EXAMPLES_ZH if language == "zh" else EXAMPLES_EN))

    def score(texts: list[str]) -> list[float]:
        return [s.mean for s in encoding.score(tokenizer, texts, prefix, None)]

    def propose(texts: list[str]) -> list[float]:  # the window cut to the speech, no prefix: ranks only
        return [s.mean for s in encoding.score(tokenizer, texts)]

    check = check_polarity([reading.text, reading.raw_text], reading.command, language,
                           lambda text: read_text(text, language), score, propose)
    log.info("polarity check: %d texts scored, gap %.3f", check.scored, check.gap)
    return check.doubt(NEGATION_MARGIN)
