"""The best cover of a transcript, shared by the English and the Mandarin correction.

The best cover is found by dynamic programming over spans: keeping a known word costs 0, keeping an
unknown one ``UNKNOWN_COST``, replacing a span costs ``REPLACE_COST`` x its sound distance (0..1),
allowed only up to ``MAX_DISTANCE``. ``best[i]`` is the cheapest (cost, output pieces, changes) for
the first ``i`` tokens; ``relax`` offers it a candidate.
"""

from __future__ import annotations

from dataclasses import dataclass

# A replacement must sound at least this alike (normalised distance 0..1):
# one wrong sound in four ("deep pot" -> "teaspoon", 0.33, is refused).
MAX_DISTANCE = 0.25
UNKNOWN_COST = 1.0
REPLACE_COST = 2.0

# A span a grammar rule rewrites: (start, end, replacement, sound distance).
Span = tuple[int, int, str, float]
# One entry of the table: (cost, output pieces, changes (heard, replaced by)).
Cover = tuple[float, list[str], list[tuple[str, str]]]


@dataclass(frozen=True)
class Correction:
    """A corrected transcript and what changed (``changes``: (heard, replaced by))."""

    text: str
    changes: tuple[tuple[str, str], ...] = ()

    @property
    def changed(self) -> bool:
        return bool(self.changes)


def relax(best: list[Cover | None], j: int, candidate: Cover) -> None:
    """Keep ``candidate`` as the cover of the first ``j`` tokens if it is cheaper."""
    if best[j] is None or candidate[0] < best[j][0] - 1e-9:
        best[j] = candidate
