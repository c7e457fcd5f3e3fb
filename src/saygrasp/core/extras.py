"""Lazy imports for the real-robot extras, with a clear message when they are not installed."""

from __future__ import annotations

import importlib
from types import ModuleType

from saygrasp.core.errors import SaygraspError


class DriverError(SaygraspError):
    """A real-robot driver cannot start (its extra is missing or the robot does not answer)."""


def require(module: str, extra: str, package: str, hardware: str = "robot") -> ModuleType:
    try:
        return importlib.import_module(module)
    except ImportError:
        raise DriverError(
            f"the {extra} driver needs the Python package {package!r}, which is not installed",
            f"pip install 'saygrasp[{extra}]' on the computer connected to the {hardware}",
        ) from None
