"""One language's reading of a recording, and how the recogniser judges a reading by its parse.

A ``Reading`` is a decode in one language (``read``), then corrected against the command vocabulary
and parsed (``finish_reading``). Second guesses (the other language, the beam's n best, the
vocabulary-only decode, sound-alike alternatives) replace a reading only on these judgements: the
first was no command (``no_command``) and the guess is one about a named object
(``plausible_command``); an unknown real object said plainly is never turned into a known one.
"""

from __future__ import annotations

import logging
import math
import re
from collections.abc import Callable
from dataclasses import dataclass
from difflib import SequenceMatcher

from saygrasp.core.command import Command
from saygrasp.core.lexicon import WILDCARD_HEADS_EN, WILDCARD_HEADS_ZH
from saygrasp.speech.candidates import SWAP_DISTANCE
from saygrasp.speech.correction import TranscriptCorrector
from saygrasp.speech.dictionaries import english_words, mandarin_words
from saygrasp.speech.sounds import sound_distance_en
from saygrasp.speech.transcript import (
    MAX_COMPRESSION_RATIO, Segment, compression_ratio, copied_sentence, mandarin_text, normalise, words_of,
)
from saygrasp.speech.whisper import Encoding

log = logging.getLogger(__name__)

# Character similarity (difflib ratio) between an echoed prompt sentence and the
# unprompted transcript above which the echo is believed.
COPY_SIMILARITY = 0.6

# ``read(text, language)`` -> the Command the text says (the injected parser, bound to the library).
ReadText = Callable[[str, str], Command]


@dataclass(frozen=True)
class Reading:
    """One language's decode: corrected text, Whisper's text, and the parse status of the corrected text."""

    language: str
    text: str
    raw_text: str
    segments: tuple[Segment, ...]
    confidence: float
    corrections: tuple[tuple[str, str], ...] = ()
    status: str = "unparsed"
    command: Command | None = None


def read(encoding: Encoding, language: str, initial_prompt: str | None, beam_size: int | None) -> Reading:
    """Decode in one language (prompt echo checked), text joined and normalised."""
    raw = encoding.decode(language, initial_prompt, beam_size)
    copied = copied_sentence([s.text for s in raw], initial_prompt) if initial_prompt else None
    if copied is not None:
        # An unsure decoder can echo an example sentence of the prompt, which
        # would be a confident wrong command. Decode without the prompt: if that
        # hears roughly the same sentence the user really said it; if not,
        # the unprompted (honest, if imperfect) transcript is kept.
        plain = encoding.decode(language, None, beam_size)
        similarity = SequenceMatcher(None, copied, normalise("".join(s.text for s in plain))).ratio()
        if similarity < COPY_SIMILARITY:
            log.info("transcript echoed the prompt (similarity %.2f without it); using the unprompted one", similarity)
            raw = plain
    segments = tuple(
        Segment(s.start, s.end, s.text.strip(), float(s.avg_logprob), float(s.no_speech_prob), len(s.tokens))
        for s in raw
    )
    text = " ".join(s.text for s in segments if s.text).strip()
    if language == "zh":
        text = mandarin_text(text)
    n_tokens = sum(s.tokens for s in segments)
    confidence = math.exp(sum(s.avg_logprob * s.tokens for s in segments) / n_tokens) if n_tokens else 0.0
    return Reading(language, text, text, segments, confidence)


def finish_reading(reading: Reading, corrector: TranscriptCorrector, read_text: ReadText) -> Reading:
    """Sound-alike correction against the library's command vocabulary, and the parse it gives."""
    if not reading.text or compression_ratio(reading.text) > MAX_COMPRESSION_RATIO:
        return reading
    correction = corrector.correct(reading.text, reading.language)
    command = read_text(correction.text, reading.language)
    return Reading(reading.language, correction.text, reading.text, reading.segments, reading.confidence,
                   correction.changes, command.status, command)


def unknown_real_object(reading: Reading) -> bool:
    """Rejected because the object is a real word the library lacks ("teapot", 锤子):
    the user said an unknown object; no other reading should turn it into a known one."""
    command = reading.command
    if command is None or command.status != "rejected" or command.target.object_names:
        return False
    head = command.target.head.strip()
    if not head:
        return False
    if reading.language == "zh":
        return head in mandarin_words()
    words = english_words()
    return all(w in words for w in head.lower().split())


def no_command(reading: Reading) -> bool:
    """The parser rejected the transcript (an ambiguous one is a fair question, kept),
    and not because of an unknown object said plainly."""
    return reading.status in ("rejected", "unparsed") and not unknown_real_object(reading)


def plausible_command(reading: Reading) -> bool:
    """A second guess (the other language, the n-best) is taken only if it parses as a
    command about a named object ("the one on the left" is no second guess) with at
    most one word corrected: noise corrected into objects is no command. Nor is a guess that places
    the object by one described just as itself ("get the phone, it's on the phone" for "... on the
    book"): a decoder unsure of the reference copies the target's words into it, and a person who
    means two alike says which (the other one, the red one)."""
    command = reading.command
    return (reading.status == "ok" and len(reading.corrections) <= 1 and command is not None
            and command.target.head not in WILDCARD_HEADS_EN | WILDCARD_HEADS_ZH and not _self_placed(command))


def _self_placed(command: Command) -> bool:
    """The command's relation refers to a phrase that names the target's object, colours and sizes again."""
    r, t = command.relation, command.target
    if r is None or r.reference2 is not None or not t.object_names:
        return False
    ref = r.reference
    return (ref.object_names[:1], ref.colours, ref.sizes) == (t.object_names[:1], t.colours, t.sizes)


def sounds_alike_en(heard: str, text: str) -> bool:
    """Whether each run of words ``text`` puts in place of ``heard``'s sounds like it
    (``candidates.SWAP_DISTANCE``); words only added or dropped are not compared."""
    a, b = words_of(heard), words_of(text)
    return all(sound_distance_en(" ".join(a[i1:i2]), " ".join(b[j1:j2])) <= SWAP_DISTANCE
               for op, i1, i2, j1, j2 in SequenceMatcher(None, a, b, autojunk=False).get_opcodes() if op == "replace")


def generic_words(text: str) -> int:
    """How many words of ``text`` name no object ("one", "thing", "it"): the parser's wildcard heads and
    the object pronouns ("that" / "this" are mostly determiners: "take that red ball")."""
    generic = WILDCARD_HEADS_EN | {"it", "them"}
    return sum(w in generic for w in re.findall(r"[a-z]+", text.lower()))
