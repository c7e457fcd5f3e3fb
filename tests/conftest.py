"""Shared fixtures: the built-in object library loads once per test session (it is read-only)."""

from __future__ import annotations

import pytest

from saygrasp.objects.library import ObjectLibrary


@pytest.fixture(scope="session")
def library() -> ObjectLibrary:
    return ObjectLibrary.builtin()
