"""A second decode that may only write command-vocabulary words (English).

Whisper base, free to write anything, often turns a clear command into other
English ("bring the banana" -> "bring the other", "lift the pop can" ->
"lift the popcorn") or into a list continuing the prompt ("grab the orange,
orange, orange"). Beam search restricted to the tokens of the words a command
may use (the parser's lexicon and the library's names, ``command_words.Vocabulary``)
cannot write those; it reads the same audio with the same prompt, so where the
speech was a command it usually finds it.

It never decides alone: a hypothesis counts only if every word is a
vocabulary word (token pieces can join into non-words: "tea putt"), and the
recogniser keeps it only when it parses as a command and Whisper scores it
about as likely as the free transcript (``closed_vocabulary``).
"""

from __future__ import annotations

import logging
import math
import re
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

from saygrasp.speech.command_words import Vocabulary
from saygrasp.speech.readings import (
    Reading, generic_words, no_command, plausible_command, sounds_alike_en, unknown_real_object,
)
from saygrasp.speech.rescoring import slot_key, wins_after_prompt
from saygrasp.speech.transcript import MAX_COMPRESSION_RATIO, compression_ratio, normalise, without_commas
from saygrasp.speech.vocabulary import EXAMPLES_EN
from saygrasp.speech.whisper import Encoding

if TYPE_CHECKING:
    from tokenizers import Tokenizer as HFTokenizer

    from saygrasp.objects.library import ObjectLibrary

log = logging.getLogger(__name__)

# Beam width and hypotheses tried (best first). Scores are mean token log-probabilities on the whole
# window after the prompt's example sentences. A transcript that is no command is replaced by a
# hypothesis at most CLOSED_MARGIN less likely (on dev the right "Bring the banana to the plate."
# had -0.83 against "Bring them on at the plate." -0.58). A valid or ambiguous one is decoded again
# only when Whisper was unsure of it (mean below CLOSED_SURE; right transcripts had -0.08 to -0.56,
# misread ones -0.77 to -2.2) and replaced only by a hypothesis CLOSED_GAIN likelier: on 40 + 40 dev
# and held-out commands (clean, white 10 dB) with no gain required, the right switches gained
# 0.15-1.06 ("Big cup, no telephone." -> "Pick up the telephone.") but also three wrong ones
# 0.05-0.12 ("left of the plate" -> "left on the plate", "Grab the mug, the blue one." -> "Grab the
# mug. Then do one.").
CLOSED_BEAM = 5
CLOSED_HYPOTHESES = 3
CLOSED_MARGIN = 0.3
CLOSED_SURE = -0.45
CLOSED_GAIN = 0.13
# Skipped outright (no scoring, no decode) when the free decode itself was this sure of its words
# (mean token log-probability, ``Transcript.confidence``), command or not. Measured with the free
# decode memoised, en --limit 40, clean + white 10 dB, dev and held-out (160 transcripts): of 67
# second decodes, the 13 that changed a transcript all had free -0.29 or less, the 12 above -0.2
# (right commands such as "Pick up the red apple." at -0.06, sure no-commands such as "Pick up
# the table." at -0.08) changed nothing; gated at -0.2, 69 of the 160 cost nothing.
CLOSED_FREE_SURE = -0.2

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
    def build(cls, hf_tokenizer: HFTokenizer, eot: int, library: ObjectLibrary | None) -> ClosedVocabulary:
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


def closed_hypotheses(encoding: Encoding, prompt_text: str | None, closed: ClosedVocabulary) -> list[str]:
    """The vocabulary-only beam decode's texts, best first, same prompt as the free decode."""
    tokenizer = encoding.tokenizer("en")
    result = encoding.beam(tokenizer, prompt_text, CLOSED_BEAM, CLOSED_HYPOTHESES, list(closed.suppressed))
    return [tokenizer.decode(ids).strip() for ids in result.sequences_ids]


def closed_vocabulary(reading: Reading, encoding: Encoding, prompt_text: str | None,
                      closed_words: Callable[[], ClosedVocabulary], finish: Callable[[Reading], Reading]) -> Reading:
    """The vocabulary-only decode's likeliest hypothesis that parses as a command about a named
    object replaces the transcript when Whisper, scoring both texts on the whole window after the
    prompt's example sentences, finds it about as likely per token (``CLOSED_MARGIN``) where the
    transcript is no command, or clearly likelier (``CLOSED_GAIN``) where it is one that Whisper
    itself was unsure of (mean below ``CLOSED_SURE``); a sure command is kept without the decode, and
    a transcript the free decode was sure of (``CLOSED_FREE_SURE``) costs nothing here at all.
    ``finish``: correction and parse of a hypothesis."""
    if reading.language != "en" or not reading.text or unknown_real_object(reading):
        return reading
    if reading.confidence >= math.exp(CLOSED_FREE_SURE):
        return reading  # Whisper was sure of its words: nothing to decode again (CLOSED_FREE_SURE)
    tokenizer = encoding.tokenizer("en")
    prefix = tokenizer.encode(" " + EXAMPLES_EN)

    def exact(texts: list[str]) -> list[float]:  # mean token log p on the whole window, as Whisper decodes
        return [s.mean for s in encoding.score(tokenizer, texts, prefix, None)]

    # The transcript's evidence is Whisper's own words, before the vocabulary correction
    # (a corrected text, "hand me" for "Handle", scores badly and would lose to anything).
    heard = [reading.text] if reading.raw_text in ("", reading.text) else [reading.text, reading.raw_text]
    # The restricted decode cannot write commas, and a comma costs Whisper's own words
    # probability: "Pick up the red apple, left of the mug." scored -0.67 and lost to
    # "... left on the mug." (-0.30). Compare like with like.
    heard += [t for t in dict.fromkeys(without_commas(h) for h in heard) if t not in heard]
    is_command = not no_command(reading)
    own = None
    if is_command:
        # One text at a time: the first that Whisper is sure of ends it (a batch costs the same
        # per text), and the rest would not change the answer.
        scores = []
        for h in heard:
            scores += exact([h])
            if scores[-1] >= CLOSED_SURE:
                return reading
        own = max(scores)
    closed = closed_words()  # built once per library (Recognizer.closed_words)
    base_key = slot_key(reading.command)
    for text in closed_hypotheses(encoding, prompt_text, closed):
        if (not closed.only_known(text) or normalise(text) == normalise(reading.text)
                or compression_ratio(text) > MAX_COMPRESSION_RATIO):
            continue
        candidate = finish(Reading("en", text, text, reading.segments, reading.confidence))
        key = slot_key(candidate.command)
        if (not plausible_command(candidate) or key == base_key
                or generic_words(text) > generic_words(reading.raw_text)):
            continue  # the restricted decode fills spans it cannot read with "one", "it": no reading
        if is_command and key[2:] == base_key[2:]:
            # Only the verb differs ("Trump, the long spoon." corrected to "grab", decoded as
            # "Drop"): twice measured, both wrong; the verb is the correction's call.
            continue
        if is_command and not sounds_alike_en(reading.raw_text or reading.text, text):
            # A command Whisper wrote is only re-read where the new words sound like the old
            # ("ball" / "bowl"): espeak's "Give me the banana." decoded as "Give me the man."
            # (the toy figure's "toy man") scored likelier per token on an AMD CPU (oneDNN;
            # docs/decisions/0003-vocabulary-only-second-decode.md): a different object, not a mishearing.
            continue
        if own is None:
            *scores, alt = exact([*heard, text])
            own = max(scores)
        else:
            alt = exact([text])[0]
        log.info("closed vocabulary: %r %.3f vs %r %.3f", text, alt, reading.text, own)
        if alt >= own + (CLOSED_GAIN if is_command else -CLOSED_MARGIN):
            if not wins_after_prompt(encoding, tokenizer, reading.text, text, prompt_text)[0]:
                log.info("closed vocabulary: %r loses to %r after the prompt", text, reading.text)
                break
            changes = reading.corrections + ((reading.text, text),)
            return Reading("en", text, reading.raw_text, reading.segments, reading.confidence, changes,
                            candidate.status, candidate.command)
        break  # the likeliest command among the hypotheses was not likely enough; the rest are less so
    return reading
