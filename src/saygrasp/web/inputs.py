"""What the browser sends, checked before the engine sees it: a typed line, or an uploaded recording.

A typed command is one sentence of text (the limits ``saygrasp session`` puts on a stdin line). An
upload is read in pieces into a folder saygrasp made for this server (never a user's file), refused
past ``MAX_UPLOAD_BYTES`` without reading the rest, and then checked the way every recording is
(``speech.audio.load_audio``: format, header, sample rate, channels, length), plus the upload's own
length limit. A refused input raises ``InputRefused`` with the HTTP status and a message for the page.
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import AsyncIterator
from pathlib import Path

from saygrasp.app.utterance import text_refusal
from saygrasp.core.errors import SaygraspError
from saygrasp.speech.audio import load_audio

MAX_UPLOAD_BYTES = 10 * 1024 * 1024
MAX_UPLOAD_SECONDS = 60.0
SUFFIXES = {"audio/wav": ".wav", "audio/x-wav": ".wav", "audio/wave": ".wav", "audio/flac": ".flac",
            "audio/ogg": ".ogg", "application/octet-stream": ".wav"}


class InputRefused(Exception):
    def __init__(self, status: int, message: str) -> None:
        super().__init__(message)
        self.status = status
        self.message = message


def check_text(text: object) -> str:
    """The command text, stripped; ``InputRefused`` (400) if it is not one short line of text."""
    if not isinstance(text, str) or not text.strip():
        raise InputRefused(400, "type a command, e.g. 'pick up the red apple'")
    why = text_refusal(text)
    if why:
        raise InputRefused(400, why)
    return text.strip()


async def save_upload(chunks: AsyncIterator[bytes], content_type: str, folder: Path,
                      declared_length: int | None = None) -> Path:
    """Write the body to a new file in ``folder``; refused (413) past the size limit, (415) for a
    type that is not audio. The caller checks it with ``check_audio`` and deletes it."""
    kind = (content_type or "").split(";")[0].strip().lower()
    if kind not in SUFFIXES:
        raise InputRefused(415, f"the upload is {kind or 'untyped'}, not audio; send a WAV, FLAC or OGG recording")
    if declared_length is not None and declared_length > MAX_UPLOAD_BYTES:
        raise InputRefused(413, _too_big(declared_length))
    fd, name = tempfile.mkstemp(prefix="upload-", suffix=SUFFIXES[kind], dir=folder)
    path = Path(name)
    size = 0
    try:
        with os.fdopen(fd, "wb") as f:
            async for chunk in chunks:
                size += len(chunk)
                if size > MAX_UPLOAD_BYTES:
                    raise InputRefused(413, _too_big(size, more=True))
                f.write(chunk)
    except BaseException:
        path.unlink(missing_ok=True)
        raise
    if size == 0:
        path.unlink(missing_ok=True)
        raise InputRefused(400, "the recording is empty; hold the button while you speak")
    return path


def check_audio(path: Path) -> float:
    """The recording's length (s) if it is one saygrasp can hear; else the file is deleted and
    ``InputRefused`` (400 corrupt / 413 too long) says why."""
    try:
        audio = load_audio(path)
    except SaygraspError as err:
        path.unlink(missing_ok=True)
        fix = f" {err.fix}" if err.fix else ""
        # the message names our temp file; the page only needs what was wrong with the recording
        raise InputRefused(400, f"the recording was refused: {err.problem.replace(str(path), 'it')}.{fix}") from None
    if audio.duration > MAX_UPLOAD_SECONDS:
        path.unlink(missing_ok=True)
        raise InputRefused(413, f"the recording is {audio.duration:.0f} s long; at most {MAX_UPLOAD_SECONDS:.0f} s")
    return float(audio.duration)


def _too_big(size: int, more: bool = False) -> str:
    return (f"the upload is {'over ' if more else ''}{size / 2**20:.1f} MB; a recording may be at most "
            f"{MAX_UPLOAD_BYTES // 2**20} MB")
