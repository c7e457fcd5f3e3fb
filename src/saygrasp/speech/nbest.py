"""n-best rescoring: when the transcript is no command, the likeliest of the beam's n best that is one.

Only hypotheses nearly as likely as the beam's best (``N_BEST_MARGIN`` in mean token
log-probability) are considered, so an unlikely reading is never preferred just because it parses.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Callable

from saygrasp.speech.readings import Reading, no_command, plausible_command
from saygrasp.speech.transcript import Segment, copied_sentence, mandarin_text
from saygrasp.speech.whisper import Encoding

log = logging.getLogger(__name__)

# The beam's N_BEST hypotheses within N_BEST_MARGIN (mean token log-probability) of the best are
# parsed and the likeliest that reads as a command is taken.
N_BEST = 5
N_BEST_MARGIN = 0.35


def alternatives(encoding: Encoding, language: str, initial_prompt: str | None) -> list[tuple[Reading, float]]:
    """The beam's n best transcripts with their mean token log-probability, best first."""
    from faster_whisper.transcribe import get_suppressed_tokens  # deferred with faster-whisper (whisper.py)

    tokenizer = encoding.tokenizer(language)
    result = encoding.beam(tokenizer, initial_prompt, N_BEST, N_BEST, get_suppressed_tokens(tokenizer, [-1]))
    out = []
    for ids, score in zip(result.sequences_ids, result.scores):
        text = tokenizer.decode(ids).strip()
        if language == "zh":
            text = mandarin_text(text)
        avg_logprob = score * len(ids) / (len(ids) + 1)
        segment = Segment(0.0, encoding.seconds, text, float(avg_logprob), 0.0, len(ids))
        out.append((Reading(language, text, text, (segment,), math.exp(avg_logprob)), float(avg_logprob)))
    return out


def rescore_nbest(reading: Reading, encoding: Encoding, prompt_text: str | None,
                  finish: Callable[[Reading], Reading]) -> Reading:
    """``reading``, or the likeliest of the beam's n best that reads as a command where it does not
    (``finish``: correction and parse)."""
    if not no_command(reading) or not reading.text:
        return reading
    found = alternatives(encoding, reading.language, prompt_text)
    if not found:
        return reading
    top = found[0][1]
    for alt, logprob in found:
        if logprob < top - N_BEST_MARGIN:
            break
        if copied_sentence([s.text for s in alt.segments], prompt_text or "") is not None:
            continue  # a prompt echo is no reading of the audio
        finished = finish(alt)
        if plausible_command(finished):
            log.info("n-best: %r reads as a command where %r did not", finished.text, reading.text)
            return finished
    return reading
