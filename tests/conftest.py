"""Shared fixtures, loaded once per test session: the built-in object library (read-only) and the
default Whisper recogniser (tests that need other settings build their own)."""

from __future__ import annotations

import pytest

from saygrasp.objects.library import ObjectLibrary
from saygrasp.speech import Recognizer


@pytest.fixture(scope="session")
def library() -> ObjectLibrary:
    return ObjectLibrary.builtin()


@pytest.fixture(scope="session")
def recognizer() -> Recognizer:
    rec = Recognizer()
    _ = rec.model  # load once, here, so each test's timing is recognition only
    return rec
