"""What was heard, before it is read as a command: a recording the recogniser's reading of which must
not be acted on (a telephone line, a reading it doubts) is asked back; one with no words it can read
(silence, another language) is refused. One rule for the pipeline and the session."""

from __future__ import annotations

from dataclasses import dataclass

from saygrasp.speech.audio import Audio
from saygrasp.speech.transcript import Transcript


@dataclass(frozen=True)
class HeardProblem:
    """``ask``: say ``message`` and ask again (in ``language``; ``heard`` is repeated to the person);
    else refuse with it."""

    ask: bool
    message: str
    language: str
    heard: str = ""


def heard_problem(transcript: Transcript, audio: Audio) -> HeardProblem | None:
    """Why the reading of ``audio`` cannot be acted on, or None when it can."""
    if transcript.ok and audio.narrow_band:
        # Outside what the recogniser hears reliably: at 8 kHz Whisper reads "green" as "red" with
        # 0.8 confidence (benchmarks/safety_hunt.py), so no score tells a right reading from a wrong
        # one. Never act on it unconfirmed: say what was heard and ask.
        return HeardProblem(True, f"The recording sounds like a telephone line (no sound above "
                            f"{audio.bandwidth_hz / 1000:.1f} kHz), where words are often misheard; I heard "
                            f"\u201c{transcript.text}\u201d. Please say it again with a full-band microphone "
                            "(16 kHz or more)", transcript.language, transcript.text)
    if transcript.status == "unclear":  # the recogniser doubts its own reading: ask to repeat, say why
        return HeardProblem(True, transcript.message or "I am not sure I heard you; please say it again",
                            transcript.detected_language or transcript.language)
    if not transcript.ok:  # no speech, a language we do not read: say so, don't parse ""
        return HeardProblem(False, transcript.message or f"speech not understood ({transcript.status})",
                            transcript.language)
    return None
