"""Colour names shared by scene files, the object library, language and perception.

One table, so that "red" in a scene file, "red" in a spoken command and the
colour perception matches against are the same colour. RGBA in [0, 1].
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from saygrasp.core.errors import SceneError

# Saturated but not neon: MuJoCo's lighting darkens them a little.
COLOURS: dict[str, tuple[float, float, float, float]] = {
    "red": (0.85, 0.10, 0.10, 1.0),
    "green": (0.15, 0.65, 0.20, 1.0),
    "blue": (0.12, 0.30, 0.85, 1.0),
    "yellow": (0.95, 0.85, 0.10, 1.0),
    "orange": (1.00, 0.50, 0.05, 1.0),
    "purple": (0.50, 0.20, 0.70, 1.0),
    "pink": (1.00, 0.50, 0.70, 1.0),
    "white": (0.95, 0.95, 0.95, 1.0),
    "black": (0.08, 0.08, 0.08, 1.0),
    "grey": (0.50, 0.50, 0.50, 1.0),
    "brown": (0.50, 0.30, 0.12, 1.0),
}

# Spellings people use for the same colour.
ALIASES: dict[str, str] = {"gray": "grey", "violet": "purple"}


def colour_names() -> list[str]:
    return list(COLOURS)


def colour_rgba(value: str | Sequence[float]) -> tuple[float, float, float, float]:
    """RGBA for a colour name or an RGB/RGBA sequence in [0, 1]; SceneError otherwise."""
    if isinstance(value, str):
        key = ALIASES.get(value.strip().lower(), value.strip().lower())
        if key not in COLOURS:
            raise SceneError(
                f"unknown colour name {value!r}",
                f"use one of {', '.join(COLOURS)} or an rgba list like [0.8, 0.1, 0.1, 1]",
            )
        return COLOURS[key]
    vals = [float(v) for v in value]
    if len(vals) == 3:
        vals.append(1.0)
    if len(vals) != 4 or any(not 0.0 <= v <= 1.0 for v in vals):
        raise SceneError(
            f"colour {list(value)} is not an rgb/rgba list with values in [0, 1]",
            "give 3 or 4 numbers between 0 and 1, e.g. [0.8, 0.1, 0.1, 1], or a colour name",
        )
    return (vals[0], vals[1], vals[2], vals[3])


def nearest_colour_name(rgb: Sequence[float]) -> str:
    """The table's colour closest to an RGB triple in [0, 1] (Euclidean in RGB)."""
    names = list(COLOURS)
    table = np.array([COLOURS[n][:3] for n in names])
    d = np.linalg.norm(table - np.asarray(rgb[:3], dtype=float), axis=1)
    return names[int(np.argmin(d))]
