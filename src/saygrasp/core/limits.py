"""Ranges the project's inputs must fall in, named once (CLI flags and scene files check the same)."""

from __future__ import annotations

MAX_SEED = 2**32 - 1  # numpy.random.default_rng takes any non-negative int; seeds are kept to 32 bits
