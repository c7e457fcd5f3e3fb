"""A stand-in for sounddevice (``Microphone(_sd=...)``): an input stream that plays a capture chunk by
chunk, as fast as it is read, and notes where each read ended."""

from __future__ import annotations

import numpy as np


def played_device(capture: np.ndarray, read_at: list[int]):
    """A sounddevice-like module whose ``InputStream`` plays ``capture`` (zeros after its end) and appends
    the sample index each read ended at to ``read_at``."""

    class Stream:
        def __init__(self, **_):
            self.at = 0

        def __enter__(self):
            return self

        def __exit__(self, *_):
            return False

        def read(self, n):
            chunk = capture[self.at:self.at + n]
            self.at += n
            read_at.append(self.at)
            return (np.pad(chunk, (0, n - len(chunk))).reshape(-1, 1), False)

    class Device:
        InputStream = Stream

    return Device()
