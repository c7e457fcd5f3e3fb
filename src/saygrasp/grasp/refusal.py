"""Why no grasp works, in one sentence and one fix: the most specific reason the tallies of the
refused candidates and the object's box allow (too wide everywhere, too low, lying flat, hemmed
in by neighbours)."""

from __future__ import annotations

import numpy as np

from saygrasp.core.gripper import GripperGeometry
from saygrasp.core.pose import OrientedBox
from saygrasp.grasp.options import GraspOptions

REASON_TEXT = {
    "no_contact": "would close on nothing",
    "one_sided": "would touch it with one pad only",
    "too_wide": "are wider than the opening",
    "slips": "would squeeze outside the friction cone",
    "hits_object": "would hit the object with a finger or the palm",
    "hits_scene": "would hit something next to it",
    "hits_table": "would hit the table",
    "from_below": "would come from below",
}


def failure_message(name: str, box: OrientedBox, table_height: float, gripper: GripperGeometry, opt: GraspOptions,
                    counts: dict[str, int]) -> str:
    """The most specific reason nothing works: the box's narrowest width, the object's height
    above the table, its narrowest horizontal width when it lies flat, else the tally."""
    limit = gripper.max_opening - opt.width_margin
    opens = f"the {gripper.name} opens {1000 * gripper.max_opening:.0f} mm"
    narrowest = 2.0 * float(np.min(box.half_extents))
    if narrowest > limit:
        blocked = counts.get("hits_scene", 0)
        # Grasps that fit (rim, handle) got as far as the neighbour check only when something is next to it.
        extra = (f"; the {blocked} grasps across narrower parts (a rim, a handle) would hit something next to it"
                 if blocked else "")
        return f"cannot grasp: {name} is {1000 * narrowest:.0f} mm at its narrowest, {opens}{extra}"
    horizontal, top = box_footprint(box, table_height)
    if top < opt.table_clearance + 0.002:
        return (f"cannot grasp: {name} stands only {1000 * top:.0f} mm high, the fingertips must stay "
                f"{1000 * opt.table_clearance:.0f} mm above the table")
    if lies_flat(horizontal, top, limit):
        total = sum(counts.values())
        return (f"cannot grasp: {name} lies flat, {1000 * horizontal:.0f} mm across at its narrowest on the table "
                f"and {1000 * top:.0f} mm high, {opens} (none of {total} grasps works)")
    total = sum(counts.values())
    blocked = counts.get("hits_scene", 0)
    # The neighbour check runs last (collision.check_candidates): those grasps fit the object and
    # clear the table, so the neighbours are what stops them, whatever the other tallies are
    # (a flat phone hemmed in by the pile: most of its thousands of candidates hit the table).
    lead = f": the {blocked} that fit it would hit something next to it" if blocked else ""
    parts = ", ".join(f"{n} {REASON_TEXT[r]}" for r, n in sorted(counts.items(), key=lambda kv: -kv[1])
                      if r != "hits_scene")
    return f"cannot grasp: none of {total} grasps of {name} works{lead} ({'; '.join(filter(None, (parts, opens)))})"


def box_footprint(box: OrientedBox, table_height: float) -> tuple[float, float]:
    """(narrowest horizontal width, height of the top above the table) of a posed box."""
    top = float(box.center[2] + np.abs(box.R[2, :]) @ box.half_extents) - table_height
    yaw = np.linspace(0, np.pi, 90, endpoint=False)
    dirs = np.stack([np.cos(yaw), np.sin(yaw), np.zeros_like(yaw)], axis=1)
    return 2.0 * float((np.abs(dirs @ box.R) @ box.half_extents).min()), top


def lies_flat(horizontal: float, top: float, limit: float) -> bool:
    """Wider than the stroke every way across on the table, and lower than it is wide: no way under it."""
    return horizontal > limit and 2.0 * top < horizontal


def failure_fix(counts: dict[str, int], box_narrowest: float, limit: float, flat: bool = False) -> str:
    if flat and box_narrowest <= limit:
        # Narrow only through its thickness, which faces the table: the fingers would have to get under it.
        return ("stand it on its side, or slide it over the table edge so the fingers can close across "
                "its thickness")
    if box_narrowest > limit and counts.get("hits_scene", 0):
        return "clear the objects around it first (a rim or handle pinch would fit), or push it free"
    if box_narrowest > limit:
        return "use a gripper with a wider stroke, or push the object instead"
    if counts.get("hits_scene", 0):  # some grasps fit it; only the neighbours are in the way
        return "clear the objects around it first, or move them apart"
    if counts and max(counts, key=counts.get) == "too_wide":
        return "use a gripper with a wider stroke, or push the object instead"
    return "check the pose estimate and the object's mesh"
