"""Hear ahead: recognition begun at the speaker's first pause, while end-pointing still waits.

The microphone ends a command only after ``END_SILENCE_S`` (0.8 s) of quiet, so that a pause inside
it is not taken for its end. Most commands are over at the first pause: the capture so far is
recognised then, on a worker thread (``speech.microphone.record(on_pause=...)``). When the capture
ends, the guess stands only if the capture is that guess plus quiet (no speech after it, by the same
voice-activity detector): then the words are the same words, and the turn takes the transcript
made ahead. Otherwise (the speaker went on) the guess is dropped and the turn recognises the whole
capture. One recognition at a time: the worker is the only thread that uses the recogniser until
the turn has taken or dropped its guess.
"""

from __future__ import annotations

import logging
from concurrent.futures import Future, ThreadPoolExecutor
from typing import Callable

import numpy as np
from numpy.typing import NDArray

from saygrasp.speech.audio import Audio
from saygrasp.speech.transcript import Transcript
from saygrasp.speech.vad import detect_speech

log = logging.getLogger(__name__)


class HearAhead:
    """``start(audio, recognise)`` begins ``recognise(audio)`` (the capture up to a pause); ``take(audio)``
    gives its transcript to a turn whose capture is that audio and quiet, else None."""

    def __init__(self) -> None:
        self._pool = ThreadPoolExecutor(max_workers=1, thread_name_prefix="saygrasp-hear")
        self._samples: NDArray[np.float32] | None = None
        self._transcript: Future[Transcript] | None = None

    def start(self, audio: Audio, recognise: Callable[[Audio], Transcript]) -> None:
        self.forget()
        self._samples = np.asarray(audio.samples, dtype=np.float32)
        self._transcript = self._pool.submit(recognise, audio)

    def take(self, audio: Audio) -> Transcript | None:
        """The transcript made ahead when ``audio`` (the whole capture) adds only quiet to its samples;
        None (and the guess dropped, its recognition waited for) otherwise."""
        samples, future = self._samples, self._transcript
        self._samples = self._transcript = None
        if samples is None or future is None:
            return None
        captured = np.asarray(audio.samples, dtype=np.float32)
        n = len(samples)
        same_start = len(captured) >= n and np.array_equal(captured[:n], samples)
        if not (same_start and not detect_speech(captured[n:], audio.sample_rate).found):
            _settle(future)  # the speaker went on: nothing of the guess is used, and it no longer runs
            log.info("the speaker went on after the pause: the whole capture is recognised")
            return None
        try:
            return future.result()
        except Exception as err:  # a guess that failed is no answer: the turn recognises as usual
            log.info("recognising ahead failed: %s", err)
            return None

    def forget(self) -> None:
        """A new capture (or none): a guess in progress no longer holds; it is waited for, so that the
        recogniser is never used by two threads."""
        future, self._samples, self._transcript = self._transcript, None, None
        if future is not None:
            _settle(future)

    def close(self) -> None:
        self.forget()
        self._pool.shutdown(wait=True)


def _settle(future: Future) -> None:
    if not future.cancel():
        try:
            future.result()
        except Exception as err:
            log.info("a recognition made ahead failed: %s", err)
