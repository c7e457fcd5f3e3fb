"""A folder of recorded commands: ``manifest.yaml`` maps each command's text to an audio file.

Benchmarks use it to play the same command in a voice other than espeak-ng: the neural-voice
recordings under tests/data/recordings/ (made by benchmarks/record_voices.py), or a person's own
recordings of the commands. The manifest::

    recordings:
      - {text: "pick up the red apple", file: 3f2a....opus}
      - ...

Texts are matched case-, space- and end-punctuation-insensitively ("Pick up the red apple." is
"pick up the red apple").
"""

from __future__ import annotations

import os
import re
from dataclasses import dataclass
from pathlib import Path

import yaml

from saygrasp.core.errors import AudioError

MANIFEST = "manifest.yaml"
_END_PUNCTUATION = re.compile(r"[\s.!?。！？]+$")


def text_key(text: str) -> str:
    return _END_PUNCTUATION.sub("", " ".join(text.split()).lower())


def is_recordings_folder(voice: str | os.PathLike) -> bool:
    """Whether ``voice`` names a recordings folder rather than an espeak-ng voice."""
    return (Path(voice) / MANIFEST).is_file()


@dataclass(frozen=True)
class Recordings:
    folder: Path
    files: dict[str, Path]  # text_key(text) -> audio file

    @classmethod
    def load(cls, folder: str | os.PathLike) -> Recordings:
        folder = Path(folder)
        manifest = folder / MANIFEST
        if not manifest.is_file():
            raise AudioError(f"{folder} has no {MANIFEST}",
                             "give a folder whose manifest.yaml lists the recordings (text: ..., file: ...)")
        try:
            data = yaml.safe_load(manifest.read_text(encoding="utf-8")) or {}
            files = {text_key(str(r["text"])): folder / str(r["file"]) for r in data["recordings"]}
        except (yaml.YAMLError, KeyError, TypeError) as err:
            raise AudioError(f"{manifest} is malformed ({type(err).__name__}: {err})",
                             "it needs 'recordings:', a list of {text: ..., file: ...}") from None
        return cls(folder, files)

    def audio_for(self, text: str) -> Path:
        """The recording of ``text``; AudioError if this folder has none."""
        path = self.files.get(text_key(text))
        if path is None:
            raise AudioError(f"{self.folder} has no recording of {text!r}",
                             "record it (benchmarks/record_voices.py remakes the bundled voices) or use an "
                             "espeak-ng voice")
        if not path.is_file():
            raise AudioError(f"the recording {path} listed in {self.folder / MANIFEST} is missing",
                             "restore the file or record the command again")
        return path
