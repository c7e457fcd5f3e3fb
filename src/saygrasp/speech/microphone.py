"""Live microphone capture for a session: push-to-talk, ended by a key or by the speaker falling silent.

``Microphone.open()`` checks that an input device exists (``sounddevice`` over PortAudio, optional:
only people with a microphone need it) and says clearly what is missing when not. ``record(until)``
captures 16 kHz mono until ``until`` is set (the second Enter of push-to-talk), until the speaker has
been silent for ``end_silence_s`` after speaking (voice-activity end-pointing, ``speech.vad``), or
until ``max_seconds``; the result is checked like any recording (``speech.audio``).
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from dataclasses import dataclass
from types import ModuleType

import numpy as np
from numpy.typing import NDArray

from saygrasp.core.errors import AudioError
from saygrasp.speech.audio import SAMPLE_RATE, Audio, load_audio
from saygrasp.speech.vad import detect_speech

CHUNK_S = 0.1
# A pause inside a command is shorter than this (the VAD bridges 0.3 s gaps); a finished command is
# followed by at least this much quiet before the speaker expects an answer.
END_SILENCE_S = 0.8
MIN_SPEECH_S = 0.3  # less than this is a click or a breath, not a command
# Quiet after speech from which the command may be over: longer than the gaps the VAD bridges inside
# speech (vad.MIN_GAP_S). Recognition starts here, on a guess, while end-pointing waits for END_SILENCE_S.
PAUSE_S = 0.3


def utterance_ended(samples: NDArray[np.float32], sample_rate: int = SAMPLE_RATE,
                    end_silence_s: float = END_SILENCE_S) -> bool:
    """Whether ``samples`` (the capture so far) hold speech followed by ``end_silence_s`` of quiet."""
    if len(samples) < sample_rate * (MIN_SPEECH_S + end_silence_s):
        return False
    vad = detect_speech(samples, sample_rate)
    if not vad.found or vad.speech_seconds < MIN_SPEECH_S:
        return False
    last_end = vad.segments[-1][1]
    return len(samples) / sample_rate - last_end >= end_silence_s


def voice_began(samples: NDArray[np.float32], sample_rate: int = SAMPLE_RATE) -> bool:
    """Whether ``samples`` (the capture so far) hold at least ``MIN_SPEECH_S`` of speech."""
    if len(samples) < sample_rate * MIN_SPEECH_S:
        return False
    vad = detect_speech(samples, sample_rate)
    return vad.found and vad.speech_seconds >= MIN_SPEECH_S


@dataclass
class Microphone:
    """One input device; ``device`` as sounddevice names it (None = the system default)."""

    device: int | str | None = None
    sample_rate: int = SAMPLE_RATE
    max_seconds: float = 30.0
    end_silence_s: float = END_SILENCE_S
    _sd: ModuleType | None = None

    def open(self) -> "Microphone":
        """Check that capture can work here; an ``AudioError`` says what is missing."""
        try:
            import sounddevice  # optional: PortAudio and a microphone are needed only here
        except ImportError:
            raise AudioError("the microphone needs the 'sounddevice' package, which is not installed",
                             "pip install sounddevice==0.5.6 and apt-get install libportaudio2; typed "
                             "commands and @file.wav still work") from None
        except OSError as err:  # installed, but PortAudio is missing
            raise AudioError(f"sounddevice cannot start: {err}", "apt-get install libportaudio2") from None
        try:
            sounddevice.check_input_settings(device=self.device, channels=1, samplerate=self.sample_rate,
                                             dtype="float32")
        except Exception as err:  # PortAudioError / ValueError: no input device, or it cannot do 16 kHz mono
            raise AudioError(f"no microphone to record from ({err})",
                             "connect a microphone (or choose one with --mic-device); typed commands and "
                             "@file.wav still work") from None
        self._sd = sounddevice
        return self

    def record(self, until: threading.Event | None = None, on_voice: Callable[[], None] | None = None,
               on_pause: Callable[[NDArray[np.float32]], None] | None = None) -> Audio:
        """Capture one utterance (see the module doc for when it ends). ``on_voice()`` is called once,
        as soon as the capture holds speech: the session begins looking at the table then.
        ``on_pause(samples)`` is called with the capture so far each time the speaker has been quiet for
        ``PAUSE_S`` after speaking: the session may begin recognising then (a guess: the capture goes on
        until end-pointing, and the speaker may go on)."""
        sd = self._sd or self.open()._sd
        assert sd is not None
        chunk = int(CHUNK_S * self.sample_rate)
        pieces: list[NDArray[np.float32]] = []
        paused = False
        try:
            with sd.InputStream(samplerate=self.sample_rate, channels=1, dtype="float32", device=self.device) as stream:
                while len(pieces) * CHUNK_S < self.max_seconds and not (until is not None and until.is_set()):
                    data, _ = stream.read(chunk)
                    pieces.append(np.asarray(data, dtype=np.float32).reshape(-1))
                    if len(pieces) % 3:
                        continue
                    so_far = np.concatenate(pieces)
                    if on_voice is not None and voice_began(so_far, self.sample_rate):
                        on_voice()
                        on_voice = None
                    if utterance_ended(so_far, self.sample_rate, self.end_silence_s):
                        break
                    quiet = utterance_ended(so_far, self.sample_rate, PAUSE_S)
                    if on_pause is not None and quiet and not paused:
                        on_pause(so_far)
                    paused = quiet
        except Exception as err:  # the device went away mid-capture
            raise AudioError(f"microphone recording failed: {err}", "check that the microphone is connected") from None
        samples = np.concatenate(pieces) if pieces else np.zeros(0, dtype=np.float32)
        return load_audio(samples, self.sample_rate)  # checked like a file: too short, silent, clipped...
