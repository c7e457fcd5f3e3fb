"""A second decode that may only write command-vocabulary words (English).

Whisper base, free to write anything, often turns a clear command into other
English ("bring the banana" -> "bring the other", "lift the pop can" ->
"lift the popcorn") or into a list continuing the prompt ("grab the orange,
orange, orange"). Beam search restricted to the tokens of the words a command
may use (the parser's lexicon and the library's names, ``correction.Vocabulary``)
cannot write those; it reads the same audio with the same prompt, so where the
speech was a command it usually finds it.

It never decides alone: a hypothesis counts only if every word is a
vocabulary word (token pieces can join into non-words: "tea putt"), and the
recogniser keeps it only when it parses as a command and Whisper scores it
about as likely as the free transcript (``recognizer._closed_vocabulary``).
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Any

_WORD = re.compile(r"[A-Za-z]+(?:'[a-z]+)?|[0-9]+")
# No comma: in a vocabulary-only decode commas mostly start lists that continue the prompt's
# ("grab, orange, orange") and split phrases the parser reads whole ("red mug, for me").
_PUNCTUATION = (".", "?", "!", "'")


@dataclass(frozen=True)
class ClosedVocabulary:
    """The vocabulary's words and the token ids the decoder must not write (all others)."""

    words: frozenset[str]
    suppressed: tuple[int, ...]

    @classmethod
    def build(cls, hf_tokenizer: Any, eot: int, library: Any) -> "ClosedVocabulary":
        from saygrasp.speech.correction import Vocabulary

        words = frozenset(w for w in Vocabulary.from_library(library).known_en if w.isalpha())
        allowed: set[int] = {eot}
        for w in words:
            for form in (w, w.capitalize()):
                for text in (" " + form, form):  # mid-sentence and first word
                    allowed.update(hf_tokenizer.encode(text, add_special_tokens=False).ids)
        for p in _PUNCTUATION:
            allowed.update(hf_tokenizer.encode(p, add_special_tokens=False).ids)
        # Text tokens are the ids below end-of-text; special tokens are handled by the decoder.
        return cls(words, tuple(i for i in range(eot) if i not in allowed))

    def only_known(self, text: str) -> bool:
        """Every word of ``text`` is a vocabulary word (and there is at least one)."""
        found = _WORD.findall(text)
        return bool(found) and all(w.lower() in self.words for w in found)
