"""How a stage that hears text asks whether the text is a command: the ``CommandReader`` contract.

The speech stage judges its readings of a recording by how they parse (a transcript that reads as a
command about a library object beats one that does not), but stages never import one another, so
the recogniser is handed a reader instead: the app layer passes ``saygrasp.language.parse``.
"""

from __future__ import annotations

from typing import Protocol

from saygrasp.core.command import Command


class CommandReader(Protocol):
    """``reader(text, library, language)`` -> the ``Command`` that ``text`` says, against the object
    library (``saygrasp.objects.library.ObjectLibrary``, which core cannot name); ``language``:
    "en", "zh" or None (the reader decides)."""

    def __call__(self, text: str, library: object, language: str | None = None) -> Command: ...
