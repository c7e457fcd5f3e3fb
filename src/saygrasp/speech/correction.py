"""Correct a transcript against the command vocabulary (sound-alike words).

Whisper base hears synthetic or accented commands as other real words that sound alike: "pick up"
-> "big cup", "red" -> "read", 柠檬 (ning meng) -> 门 (men). The words a command can use are known
(command_words.py); a span the vocabulary does not know is replaced by the vocabulary phrase it
sounds most like (sounds.py), when it sounds close enough, as the cheapest cover of the transcript
(cover.py). The English rules are in correction_en.py, the Mandarin ones in correction_zh.py.
Nothing here comes from the test corpus.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from saygrasp.speech.command_words import Vocabulary
from saygrasp.speech.correction_en import EnglishCorrector
from saygrasp.speech.correction_zh import MandarinCorrector
from saygrasp.speech.cover import Correction
from saygrasp.speech.polarity import polarity_words

if TYPE_CHECKING:
    from saygrasp.objects.library import ObjectLibrary


class TranscriptCorrector:
    """Sound-alike correction of transcripts against one library's command vocabulary."""

    def __init__(self, library: ObjectLibrary | None = None) -> None:
        self.vocabulary = Vocabulary.from_library(library)
        self.english = EnglishCorrector(self.vocabulary)
        self.mandarin = MandarinCorrector(self.vocabulary)

    def known_en(self, word: str) -> bool:
        """The parsers know the English word, or its singular / stem ("bananas", "drinking")."""
        return self.english.known(word)

    def correct(self, text: str, language: str) -> Correction:
        corrected = self.mandarin.correct(text) if language == "zh" else self.english.correct(text)
        # A correction fixes a misheard word; it never turns "not the red one" into "to the red one" (or
        # back): a change of polarity inverts the command, so such a correction is not made at all.
        if polarity_words(corrected.text, language) != polarity_words(text, language):
            return Correction(text)
        return corrected
