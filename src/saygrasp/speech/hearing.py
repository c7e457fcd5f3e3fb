"""What the recogniser keeps of one recording, so that other readings can be weighed against it later.

The recogniser decides on its words without seeing the table; the interpreter (``app/interpret.py``)
sees it. When the reading names something that is not there, the interpreter asks ``Hearing`` for
the readings that sound alike (``candidates.py``: slot words of the command vocabulary swapped for
sound-alike ones, one phonetic model for English, pinyin for Mandarin) and how well the audio fits
each (``acoustic.score_texts``: teacher-forced log p(text | audio), on the recording's one encoding).
Only this package talks to Whisper; the interpreter gets texts and numbers.

Texts are scored as the decode read the audio: the whole encoder window and after the decode's prompt
(its last ``max_length / 2 - 1`` tokens, as faster-whisper keeps them), so that the heard reading is
the one this model preferred and a sound-alike is weighed by the same model. The cheaper window cut
to the speech (``acoustic.MARGIN_FRAMES``) is not: on en-joe's "pick up the teapot" it scored the
heard "teabot" at -31.9 nats and "remote" at -16.4, where the whole window gives -3.2 and -12.5.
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
                 generator: CandidateGenerator | MandarinCandidateGenerator, prompt_text: str | None = None) -> None:
        self._encoding = encoding
        self.language = language
        self._generator = generator
        self._prompt_text = prompt_text

    def sound_alikes(self, text: str) -> list[str]:
        """Readings of ``text`` with one or two slot words swapped for sound-alike ones (not ``text``)."""
        return self._generator.candidates(text)

    def score(self, texts: list[str], prompted: bool = True) -> list[Hypothesis]:
        """Each text and how well the audio fits it, in one batch, as the decode read it (see the module
        doc; comparable between texts of one recording only). ``prompted=False``: without the prompt
        (3-4x cheaper; the benchmark records both)."""
        if not texts:
            return []
        tokenizer = self._encoding.tokenizer(self.language)
        prompt = self._prompt_text.strip() if self._prompt_text and prompted else ""
        prefix = tokenizer.encode(" " + prompt)[-(self._encoding.model.max_length // 2 - 1):] if prompt else []
        scores: list[TextScore] = self._encoding.score(tokenizer, texts, prefix, None)
        return [Hypothesis(s.text, s.logprob) for s in scores]
