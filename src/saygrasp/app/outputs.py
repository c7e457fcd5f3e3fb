"""Where a command writes its files, without ever losing one the user owns.

Every ``--out`` goes through ``OutputFolder.open``. A folder saygrasp writes into
carries a manifest (``.saygrasp-outputs.json``) listing the files saygrasp made
there, by kind ("run", "frame", "perceive", "bench"). The rules:

- a path that does not exist is created, and is ours;
- an existing empty folder is adopted;
- an existing folder with our manifest is reused: only files the manifest lists
  are replaced or removed, and only those of the same kind (a run report never
  touches a frame that ``scene render`` wrote into the same folder);
- an existing folder holding anything else (files saygrasp did not write, or a
  file of the name we need that the manifest does not list) is left alone: the
  output goes into a fresh ``run-YYYYmmdd-HHMMSS`` folder inside it, and the
  caller tells the user where;
- an existing file, or anything else that is not a folder, is refused.

Files are written through ``core.io`` (temporary file in the same folder, then
rename), so nothing is ever half-written, and no temporary folder is made
beside the output (``--out .`` and ``--out ..`` leave nothing hidden behind).
Opening checks that the folder is writable, so a read-only ``--out`` fails
before the arm moves, not after.
"""

from __future__ import annotations

import json
import os
import time
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Iterator

from saygrasp.core.errors import SaygraspError
from saygrasp.core.io import atomic_write_text

MANIFEST = ".saygrasp-outputs.json"
FORMAT = 1

# What each kind of output may write: a name outside its kind's list is a bug, caught at write time.
RUN_FILES = frozenset({"result.json", "report.md", "report.html", "camera.png", "annotated.png", "motion.gif",
                       "question.wav", "commands.json", "mic.wav"})
FRAME_FILES = frozenset({"rgb.png", "depth.npy", "depth_preview.png", "camera.json"})
PERCEIVE_FILES = frozenset({"annotated.png", "perception.json"})
BENCH_FILES = frozenset({"report.md", "report.json", "episodes.jsonl"})
KINDS = {"run": RUN_FILES, "frame": FRAME_FILES, "perceive": PERCEIVE_FILES, "bench": BENCH_FILES}


class OutputError(SaygraspError):
    """An output path saygrasp may not or cannot write to."""


@dataclass
class OutputFolder:
    """A folder this command may write its ``kind`` of files into (see the module's rules).

    ``requested`` is what the user asked for; ``path`` is where the files go (the same
    folder, or a fresh run folder inside it: ``redirected``).
    """

    path: Path
    kind: str
    requested: Path
    redirected: bool = False
    _owned: dict[str, str] = field(default_factory=dict)  # file name -> kind, from the manifest

    @staticmethod
    def check(requested: str | Path) -> None:
        """The cheap part of ``open``, creating nothing: fail at once on a path that is (or runs
        through) a file, or whose nearest existing folder cannot be written, before anything loads."""
        with _path_errors(requested):
            OutputFolder._check(requested)

    @staticmethod
    def _check(requested: str | Path) -> None:
        path = _resolve(Path(requested))
        if path.exists() and not path.is_dir():
            _make_dirs(path, Path(requested))  # raises with the message open() would give
        ancestor = path
        while not ancestor.exists():
            ancestor = ancestor.parent
        if not ancestor.is_dir():
            raise OutputError(f"--out {requested}: a part of the path is a file", "give a folder path with --out")
        if not os.access(ancestor, os.W_OK | os.X_OK):
            raise OutputError(f"cannot write into {ancestor}", "choose a folder you can write to with --out")

    @classmethod
    def open(cls, requested: str | Path, kind: str) -> "OutputFolder":
        if kind not in KINDS:
            raise ValueError(f"unknown output kind {kind!r}")
        with _path_errors(requested):
            return cls._open(Path(requested), kind)

    @classmethod
    def _open(cls, requested: Path, kind: str) -> "OutputFolder":
        path = _resolve(requested)
        names = KINDS[kind]
        if not path.exists():
            _make_dirs(path, requested)
            folder = cls(path, kind, requested)
        else:
            owned = _read_manifest(path)
            foreign = _foreign_entries(path, owned)
            clash = any((path / n).exists() or (path / n).is_symlink() for n in names if n not in (owned or {}))
            if owned is None and not foreign:
                folder = cls(path, kind, requested, _owned={})
            elif owned is not None and not clash:
                folder = cls(path, kind, requested, _owned=owned)
            else:  # someone else's files are here: never touch them, write beside them in a new folder
                fresh = _fresh_run_folder(path)
                _make_dirs(fresh, requested)
                folder = cls(fresh, kind, requested, redirected=True)
        folder._write_manifest()  # also proves the folder is writable, before anything moves
        return folder

    def owns(self, name: str) -> bool:
        return name in self._owned

    def file(self, name: str) -> Path:
        """The path to write ``name`` at (recorded as ours first, so a crash cannot orphan it)."""
        if name not in KINDS[self.kind]:
            raise ValueError(f"{name!r} is not a {self.kind} output")
        if name not in self._owned:
            self._owned[name] = self.kind
            self._write_manifest()
        return self.path / name

    def claim_all(self) -> Path:
        """Record every file of this kind as ours, for a writer that takes a folder (``write_frame``)."""
        for name in sorted(KINDS[self.kind]):
            self.file(name)
        return self.path

    def clear_previous(self) -> list[str]:
        """Remove what an earlier output of this kind left here (ours by the manifest), so nothing
        stale describes another run. Returns the names removed."""
        removed = []
        for name, kind in list(self._owned.items()):
            if kind != self.kind:
                continue
            target = self.path / name
            if target.is_file() and not target.is_symlink():
                target.unlink()
                removed.append(name)
            del self._owned[name]
        self._write_manifest()
        return removed

    def note(self) -> str:
        """One line for the user when the output did not go where they asked."""
        if not self.redirected:
            return ""
        return (f"{self.requested} holds files saygrasp did not write; they were left alone, and this "
                f"output is in {self.path}")

    def _write_manifest(self) -> None:
        data = {"format": FORMAT, "written_by": "saygrasp",
                "files": dict(sorted(self._owned.items()))}
        try:
            atomic_write_text(self.path / MANIFEST, json.dumps(data, indent=1) + "\n")
        except OSError as err:
            raise OutputError(f"cannot write into {self.requested} ({err.strerror or err})",
                              "choose a folder you can write to with --out") from None


def claim_file(requested: str | Path, suffix: str, is_ours) -> Path:
    """A single output file (``objects show --out mug.png``): new, or one saygrasp wrote before
    (``is_ours(path)`` says so, e.g. from a PNG text chunk); anything else is refused."""
    with _path_errors(requested):
        return _claim_file(Path(requested), suffix, is_ours)


def _claim_file(path: Path, suffix: str, is_ours) -> Path:
    if path.suffix.lower() != suffix:
        raise OutputError(f"--out {path} is not a {suffix} file", f"give a file name ending in {suffix}")
    if path.is_dir():
        raise OutputError(f"--out {path} is a folder", f"give a file name ending in {suffix}")
    if path.exists() or path.is_symlink():
        if path.is_symlink() or not path.is_file() or not is_ours(path):
            raise OutputError(f"{path} already exists and saygrasp did not write it",
                              "give a new file name with --out, or move that file away yourself")
    _make_dirs(path.parent, path.parent)
    if not os.access(path.parent, os.W_OK):
        raise OutputError(f"cannot write into {path.parent}", "choose a folder you can write to")
    return path


@contextmanager
def _path_errors(requested: str | Path) -> Iterator[None]:
    """Any OS error on the path itself (a name too long, a loop, no permission) is the user's input
    to fix, not a crash."""
    try:
        yield
    except OSError as err:
        raise OutputError(f"cannot use --out {str(requested)[:120]} ({err.strerror or err})",
                          "give a folder path you can write to with --out") from None


def _resolve(requested: Path) -> Path:
    # "." and ".." name real folders; resolve them so the manifest and any run folder go inside.
    try:
        return requested.expanduser().resolve(strict=False)
    except (OSError, RuntimeError) as err:  # a symlink loop
        raise OutputError(f"--out {requested} cannot be resolved ({err})", "give a plain folder path") from None


def _make_dirs(path: Path, requested: Path) -> None:
    if path.exists() and not path.is_dir():
        raise OutputError(f"--out {requested} is a file, not a folder",
                          "give a folder path with --out (saygrasp never replaces a file it did not write)")
    if path.exists() or path.is_symlink():
        if not path.is_dir():
            raise OutputError(f"--out {requested} is not a folder", "give a folder path with --out")
        return
    try:
        path.mkdir(parents=True)
    except FileExistsError:
        # some parent is a file
        raise OutputError(f"--out {requested}: a part of the path is a file", "give a folder path with --out") from None
    except OSError as err:
        raise OutputError(f"cannot create {requested} ({err.strerror or err})",
                          "choose a folder you can write to with --out") from None


def _read_manifest(path: Path) -> dict[str, str] | None:
    """The files saygrasp made in ``path`` (name -> kind), or None where it holds no manifest."""
    if not path.is_dir():
        raise OutputError(f"--out {path} is a file, not a folder",
                          "give a folder path with --out (saygrasp never replaces a file it did not write)")
    manifest = path / MANIFEST
    if not manifest.is_file() or manifest.is_symlink():
        return None
    try:
        data = json.loads(manifest.read_text(encoding="utf-8"))
        files = data["files"]
        if data.get("written_by") != "saygrasp" or not isinstance(files, dict):
            return None
        return {str(k): str(v) for k, v in files.items()
                if isinstance(k, str) and "/" not in k and k not in ("", ".", "..") and v in KINDS}
    except (OSError, ValueError, KeyError, TypeError, AttributeError):
        return None  # unreadable: treat the folder as not ours


def _foreign_entries(path: Path, owned: dict[str, str] | None) -> list[str]:
    """Entries in ``path`` that saygrasp did not write (our manifest and temporary files aside)."""
    try:
        entries = os.listdir(path)
    except OSError as err:
        raise OutputError(f"cannot read {path} ({err.strerror or err})", "choose a folder you can write to") from None
    ours = set(owned or ())
    return [e for e in entries if e != MANIFEST and e not in ours]


def _fresh_run_folder(parent: Path) -> Path:
    stamp = time.strftime("%Y%m%d-%H%M%S")
    candidate = parent / f"run-{stamp}"
    n = 2
    while candidate.exists() or candidate.is_symlink():
        candidate = parent / f"run-{stamp}-{n}"
        n += 1
    return candidate

