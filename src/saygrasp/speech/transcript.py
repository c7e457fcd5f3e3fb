"""What the recogniser hands on: the ``Transcript`` of one command and its Whisper ``Segment``s, and the
text tests its readings go through (Simplified script, normalised form, Whisper's repetition test,
an echo of the prompt)."""

from __future__ import annotations

import re
import zlib
from dataclasses import dataclass, field
from difflib import SequenceMatcher
from typing import TYPE_CHECKING, Literal

from saygrasp.core.command import Command

if TYPE_CHECKING:
    from saygrasp.speech.hearing import Hearing

TranscriptStatus = Literal["ok", "no_speech", "unclear", "unsupported_language"]

MAX_COMPRESSION_RATIO = 2.4  # as faster-whisper's compression_ratio_threshold
# A transcript this similar (difflib ratio) to a prompt sentence counts as an echo of it.
ECHO_SIMILARITY = 0.8

# Spaces Whisper puts between Chinese words (segments joined with " "); kept between Latin words.
_CJK_GAP = re.compile(r"(?<=[\u3000-\u9fff\uff00-\uffef])\s+(?=[\u3000-\u9fff\uff00-\uffef])")
_SENTENCE_END = re.compile(r"[.!?;。！？；]")
_NON_WORD = re.compile(r"[\W_]+", re.UNICODE)


@dataclass(frozen=True)
class Segment:
    start: float
    end: float
    text: str
    avg_logprob: float
    no_speech_prob: float
    tokens: int


@dataclass(frozen=True)
class Transcript:
    """What was said. ``confidence`` is the mean token probability (exp of the
    token-weighted mean log-probability), in [0, 1]. ``timings`` in seconds."""

    text: str
    language: str
    language_probability: float
    confidence: float
    timings: dict[str, float] = field(default_factory=dict)
    segments: tuple[Segment, ...] = ()
    status: TranscriptStatus = "ok"
    message: str = ""
    # Whisper's own words before the vocabulary correction, and what changed ((heard, replaced by), ...).
    raw_text: str = ""
    corrections: tuple[tuple[str, str], ...] = ()
    # Why the reading is doubted (status "unclear"): a rule name of doubt.py, else "".
    doubt: str = ""
    # What language detection heard, even when the language was forced: its top language and p.
    detected_language: str = ""
    detected_probability: float = 0.0
    # The Command ``text`` parses to, when the recogniser was given a library and a parser to judge its
    # readings by (``Recognizer(read_command=...)``); None otherwise. Not part of ``to_dict``: a run
    # record writes the command it acted on in its own field.
    command: Command | None = None
    # The recording's encoding, to weigh other readings against it (speech/hearing.py); with a library
    # only. Not part of ``to_dict`` or equality.
    hearing: Hearing | None = field(default=None, compare=False, repr=False)

    @property
    def ok(self) -> bool:
        return self.status == "ok"

    def to_dict(self) -> dict[str, object]:
        return {
            "text": self.text, "language": self.language,
            "language_probability": round(self.language_probability, 4),
            "confidence": round(self.confidence, 4), "status": self.status, "message": self.message,
            "raw_text": self.raw_text, "corrections": [list(c) for c in self.corrections],
            "doubt": self.doubt, "detected_language": self.detected_language,
            "detected_probability": round(self.detected_probability, 4),
            "timings": {k: round(v, 4) for k, v in self.timings.items()},
        }


def to_simplified(text: str) -> str:
    """Whisper writes Mandarin mostly in Traditional characters; downstream expects Simplified."""
    import opencc  # deferred: only Mandarin readings need it, and `saygrasp parse` never does

    return opencc.OpenCC("t2s").convert(text)


def mandarin_text(text: str) -> str:
    """Whisper's Mandarin as the parser reads it: Simplified, no spaces between Chinese words."""
    return _CJK_GAP.sub("", to_simplified(text))


def normalise(text: str) -> str:
    return _NON_WORD.sub("", to_simplified(text).lower())


def compression_ratio(text: str) -> float:
    """Whisper's own hallucination test: repetitive text compresses very well."""
    data = text.encode("utf-8")
    return len(data) / max(1, len(zlib.compress(data)))


def copied_sentence(texts: list[str], prompt: str) -> str | None:
    """The decoded text (``texts`` joined, normalised) when it repeats a prompt sentence, exactly or
    nearly ("把桌子放在它的左边" for the example "把桌子上的那个放在它的左边"), else None."""
    text = normalise("".join(texts))
    if not text:
        return None
    for sentence in {normalise(p) for p in _SENTENCE_END.split(prompt) if p.strip()}:
        if text == sentence or SequenceMatcher(None, text, sentence).ratio() >= ECHO_SIMILARITY:
            return text
    return None


def words_of(text: str) -> list[str]:
    return re.findall(r"[a-z]+", text.lower())


def without_commas(text: str) -> str:
    return re.sub(r"\s*,\s*", " ", text).strip()
