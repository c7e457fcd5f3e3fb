"""What the recogniser keeps of one recording, so that other readings can be weighed against it later.

The recogniser decides on its words without seeing the table; the interpreter (``app/interpret.py``)
sees it. When the reading names something that is not there, the interpreter asks ``Hearing`` for
the readings that sound alike (``candidates.py``: slot words of the command vocabulary swapped for
sound-alike ones, one phonetic model for English, pinyin for Mandarin) and how well the audio fits
each (``acoustic.score_texts``: teacher-forced log p(text | audio), on the recording's one encoding).
Only this package talks to Whisper; the interpreter gets texts and numbers.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

from saygrasp.speech.candidates import CandidateGenerator, MandarinCandidateGenerator
from saygrasp.speech.whisper import Encoding

if TYPE_CHECKING:
    from saygrasp.speech.acoustic import TextScore


@dataclass(frozen=True)
class Hypothesis:
    """A reading of the recording and log p(text | audio) in nats (higher: the audio fits it better)."""

    text: str
    logprob: float


class Hearing:
    """One recording's encoding, its language and the library's sound-alike generator."""

    def __init__(self, encoding: Encoding, language: str,
                 generator: CandidateGenerator | MandarinCandidateGenerator) -> None:
        self._encoding = encoding
        self.language = language
        self._generator = generator

    def sound_alikes(self, text: str) -> list[str]:
        """Readings of ``text`` with one or two slot words swapped for sound-alike ones (not ``text``)."""
        return self._generator.candidates(text)

    def score(self, texts: list[str]) -> list[Hypothesis]:
        """Each text and how well the audio fits it, in one batch (the encoding cut to the speech and a
        margin: ``acoustic.MARGIN_FRAMES``; comparable between texts of one recording only)."""
        if not texts:
            return []
        scores: list[TextScore] = self._encoding.score(self._encoding.tokenizer(self.language), texts)
        return [Hypothesis(s.text, s.logprob) for s in scores]
