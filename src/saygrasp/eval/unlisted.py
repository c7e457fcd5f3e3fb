"""Requests for objects the pipeline's library lacks (the ``no_mesh`` suites).

Such an object cannot be named ("the banana" means nothing to a robot with no banana), so the
request says what a person would: its colour, and when another object in view has that
colour too, where it is among them ("the leftmost yellow thing"). Only what the speaker can see
counts (they stand on the camera's side): a thing hidden behind a cereal box is not asked for by
its colour, and does not make "the rightmost white thing" of the one in view. The description is made from
the simulator's ground truth, here in eval/ only; the pipeline sees the words and one frame.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from saygrasp.core.spatial import SpeakerFrame
from saygrasp.sim import ground_truth as gt
from saygrasp.sim.world import World

# A superlative is said only when the target leads the others of its colour by this much (m):
# closer calls are no fair request (a person would point).
SUPERLATIVE_MARGIN = 0.05
SEEN_SHARE = 0.3  # of an object's pixels in view: enough for a person to say what colour it is


def seen_by_speaker(world: World, instances: list[str]) -> list[str]:
    """Those of ``instances`` at least ``SEEN_SHARE`` in view of the world's first camera."""
    camera = world.camera_names[0]
    return [n for n in instances if gt.visible_fraction(world, camera, n) >= SEEN_SHARE]


def describe(target: str, colour_of: dict[str, tuple[str, str]], positions: dict[str, NDArray[np.float64]],
             on_table: list[str], speaker: SpeakerFrame | None = None) -> str | None:
    """"pick up the yellow thing" / "pick up the leftmost yellow thing", or None when its colour and
    place among ``on_table`` (the objects in view) do not single it out, or it is not in view."""
    speaker = speaker or SpeakerFrame()
    colour = colour_of[target][0]
    if target not in on_table:
        return None
    same = [n for n in on_table if colour_of[n][0] == colour]
    if same == [target]:
        return f"pick up the {colour} thing"
    pts = np.array([positions[n][:3, 3] for n in same])
    k = same.index(target)
    keys = {"leftmost": speaker.leftness(pts), "rightmost": -speaker.leftness(pts),
            "frontmost": speaker.frontness(pts), "backmost": -speaker.frontness(pts)}
    for word, key in keys.items():
        others = np.delete(key, k)
        if key[k] >= others.max() + SUPERLATIVE_MARGIN:
            return f"pick up the {word} {colour} thing"
    return None


def went_for_another(turn: dict[str, Any]) -> bool:
    """The arm went for another object than the one asked for: another rose; or none did, and the
    proposal chosen covers another one most (``chosen`` is judged in the look it was chosen in, after
    any set-aside). One that covers two in a pile, the target lifted, is no wrong move."""
    target = turn.get("target")
    if target is None:  # a record from before "target" was kept: its mask test
        return not turn.get("right_instance")
    if turn.get("lifted") is not None:
        return turn["lifted"] != target
    return turn.get("chosen") not in (None, target)


def request_metrics(asked: list[dict[str, Any]], what: str, prefix: str) -> list[tuple[str, float]]:
    """Right object when the arm moved, wrong object moved, grasp and request success over the
    requests ``asked`` (rows named "requests for <what>" and "<prefix>: ..."; none when empty)."""
    if not asked:
        return []
    grasps = sum(int(t.get("grasps", int(bool(t.get("executed"))))) for t in asked)
    lifted = sum(bool(t.get("success")) for t in asked)
    moved = [t for t in asked if t.get("executed")]
    wrong = sum(went_for_another(t) for t in moved)
    return [
        (f"requests for {what}", float(len(asked))),
        (f"{prefix}: right object when the arm moved (%)", 100.0 * (1.0 - wrong / len(moved)) if moved else float("nan")),
        (f"{prefix}: wrong object moved (%)", 100.0 * wrong / len(asked)),
        (f"{prefix}: grasp success rate (%)", 100.0 * lifted / grasps if grasps else float("nan")),
        (f"{prefix}: request success rate (%)", 100.0 * lifted / len(asked)),
    ]


def unlisted_metrics(turns: list[dict[str, Any]]) -> list[tuple[str, float]]:
    """``request_metrics`` over the requests for objects the pipeline's library lacks."""
    return request_metrics([t for t in turns if t.get("unlisted")], "objects with no model", "no model")
