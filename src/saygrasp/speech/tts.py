"""Text to speech with espeak-ng: synthetic commands for tests and benchmarks, and
spoken questions back to the user ("which cup do you mean?").

Mandarin uses the voice ``cmn-latn-pinyin`` fed with pinyin carrying tone digits
(``ping2 guo3``) from ``pypinyin``; the voices ``cmn`` / ``zh`` read tone digits
as English numbers, so they are not used for pinyin.
"""

from __future__ import annotations

import logging
import os
import re
import shutil
import subprocess
import tempfile
from pathlib import Path

import numpy as np
import soundfile as sf

from saygrasp.core.errors import SaygraspError

log = logging.getLogger(__name__)

MANDARIN_VOICE = "cmn-latn-pinyin"
_HAN = re.compile(r"[\u3400-\u9fff]")


def is_mandarin_text(text: str) -> bool:
    return bool(_HAN.search(text))


def to_pinyin(text: str) -> str:
    """Han characters to space-separated pinyin with tone digits (neutral tone = 5)."""
    from pypinyin import Style, lazy_pinyin  # deferred: ~1-2 s to import, English never needs it

    syllables = lazy_pinyin(text, style=Style.TONE3, neutral_tone_with_five=True, errors="ignore")
    return " ".join(s for s in syllables if s.strip())


def _espeak() -> str:
    exe = shutil.which("espeak-ng")
    if exe is None:
        raise SaygraspError("espeak-ng is not installed, so nothing can be spoken", "apt-get install espeak-ng")
    return exe


def speak(
    text: str,
    out_path: str | os.PathLike,
    voice: str = "en-us",
    speed: int = 160,
    pitch: int | None = None,
) -> Path:
    """Write ``text`` spoken by espeak-ng to a WAV file (22.05 kHz mono) and return its path.

    Mandarin text (Han characters) is spoken with ``cmn-latn-pinyin`` whatever
    ``voice`` says, because no other espeak voice reads it correctly. ``voice``
    takes espeak variants too ("en-us+f3"). ``speed`` in words per minute.
    """
    if not text.strip():
        raise SaygraspError("nothing to speak: the text is empty", "give a sentence")
    if is_mandarin_text(text):
        text, voice = to_pinyin(text), MANDARIN_VOICE
    out = Path(out_path)
    out.parent.mkdir(parents=True, exist_ok=True)
    cmd = [_espeak(), "-v", voice, "-s", str(int(speed))]
    if pitch is not None:
        cmd += ["-p", str(int(pitch))]
    # Write to a temporary file and rename: a reader never sees half a WAV.
    fd, tmp = tempfile.mkstemp(prefix=f".{out.name}.", suffix=".wav", dir=out.parent)
    os.close(fd)
    try:
        proc = subprocess.run([*cmd, "-w", tmp, "--", text], capture_output=True, text=True, timeout=60)
        if proc.returncode != 0 or Path(tmp).stat().st_size <= 44:
            raise SaygraspError(
                f"espeak-ng failed for voice {voice!r}: {proc.stderr.strip()[:160] or 'no audio written'}",
                "list the voices with `espeak-ng --voices` and choose one of them",
            )
        os.replace(tmp, out)
    finally:
        Path(tmp).unlink(missing_ok=True)
    return out


def synthesize(text: str, voice: str = "en-us", speed: int = 160, pitch: int | None = None) -> tuple[np.ndarray, int]:
    """Like ``speak`` but returns (float32 samples, sample rate) instead of a file."""
    with tempfile.TemporaryDirectory(prefix="saygrasp-tts-") as tmp:
        path = speak(text, Path(tmp) / "speech.wav", voice=voice, speed=speed, pitch=pitch)
        samples, rate = sf.read(str(path), dtype="float32")
    return samples, int(rate)


class Voice:
    """Says sentences aloud, one at a time, without holding up the caller (a session's ``--speak``).

    Piper is used where it is installed and ``SAYGRASP_PIPER_MODEL`` names a voice model (``.onnx``),
    else espeak-ng playing straight to the default audio device. A sentence that arrives while another
    is spoken cuts it short: the newest question matters. Where nothing can play (no audio device, no
    espeak-ng) the first failure is reported by ``problem`` and the voice falls silent; text still works.
    """

    def __init__(self) -> None:
        self.problem = ""
        self._proc: subprocess.Popen | None = None
        self._piper = shutil.which("piper") if os.environ.get("SAYGRASP_PIPER_MODEL") else None

    def say(self, text: str) -> None:
        if self.problem or not text.strip():
            return
        if self._proc is not None and self._proc.poll() is None:
            self._proc.terminate()
        try:
            if self._piper and not is_mandarin_text(text):
                self._proc = subprocess.Popen(  # piper reads the text on stdin and plays with --output-raw | aplay
                    ["sh", "-c", f'"{self._piper}" --model "$SAYGRASP_PIPER_MODEL" --output-raw | aplay -q -r 22050 -f S16_LE -t raw -'],
                    stdin=subprocess.PIPE, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
                assert self._proc.stdin is not None
                self._proc.stdin.write(text)
                self._proc.stdin.close()
            else:
                voice, words = (MANDARIN_VOICE, to_pinyin(text)) if is_mandarin_text(text) else ("en-us", text)
                self._proc = subprocess.Popen([_espeak(), "-v", voice, "--", words], stdout=subprocess.DEVNULL,
                                              stderr=subprocess.PIPE, text=True)
        except (OSError, SaygraspError) as err:
            self.problem = f"cannot speak: {err}"

    def check(self) -> str:
        """After a sentence: the playback's failure, if it failed (then the voice stays silent)."""
        proc = self._proc
        if proc is None or proc.poll() is None or proc.returncode == -15 or self.problem:
            return self.problem
        err = (proc.stderr.read() if proc.stderr else "").strip()
        # espeak-ng exits 0 with no sound card and only says so on stderr ("ALSA lib ... cannot find card")
        if proc.returncode != 0 or "error" in err.lower():
            last = err.splitlines()[-1] if err else f"exit {proc.returncode}"
            self.problem = f"cannot play speech here (no audio device?): {last[:160]}"
        return self.problem

    def close(self) -> None:
        if self._proc is not None and self._proc.poll() is None:
            self._proc.terminate()
