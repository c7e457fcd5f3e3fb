"""What a well-typed scene can still get wrong: unknown library names, unreadable meshes,
objects inside each other, off the table or sunk into it, objects of one name that disagree on
``library``, cameras that do not see the table, placement regions off the table. Each problem is
a ``SceneIssue`` with its YAML line.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from saygrasp.core.errors import SaygraspError
from saygrasp.objects.library import ObjectLibrary
from saygrasp.sim.camera import project_points
from saygrasp.sim.footprint import Footprint, footprint_overlap, object_footprint
from saygrasp.sim.objects import resolve_object
from saygrasp.sim.scene import LIBRARY_CONFLICT_FIX, ObjectSpec, Scene, SceneIssue


def semantic_issues(scene: Scene, library: ObjectLibrary | None) -> list[SceneIssue]:
    """Problems a well-typed scene can still have: names, meshes, overlaps, off-table, camera aim."""
    file = str(scene.path) if scene.path else "<scene>"
    issues: list[SceneIssue] = []
    footprints: list[tuple[int, Footprint]] = []
    names: list[str | None] = [None] * len(scene.objects)  # the library name each object resolved to
    table = scene.table
    for i, obj in enumerate(scene.objects):
        field_name = "name" if obj.name is not None else "mesh"
        loc = ("objects", i, field_name)
        try:
            resolved = resolve_object(scene, obj, library)
        except SaygraspError as err:
            issues.append(SceneIssue(file, scene.line_of(loc), f"objects.{i}.{field_name}", err.problem, err.fix))
            continue
        names[i] = resolved.entry.name if resolved is not None else None
        if resolved is None or not obj.posed:
            continue
        R = obj.rotation()
        t = obj.world_position(R, resolved.vertices, table.height)
        fp = object_footprint(resolved.vertices, R, t)
        ploc = ("objects", i, "position")
        if not np.all(table.contains_xy(fp.hull_xy, margin=-0.005)):
            inside = bool(table.contains_xy(t[:2]))
            what = "hangs over the table edge" if inside else "is off the table"
            lo = np.array(table.center) - np.array(table.size) / 2
            hi = np.array(table.center) + np.array(table.size) / 2
            issues.append(
                SceneIssue(
                    file, scene.line_of(ploc), f"objects.{i}.position",
                    f"{_label(obj, i)} at ({t[0]:.3f}, {t[1]:.3f}) {what}",
                    f"move it inside the table top x in [{lo[0]:.2f}, {hi[0]:.2f}], y in [{lo[1]:.2f}, {hi[1]:.2f}] (minus the object's size)",
                )
            )
        if fp.z_min < table.height - 0.005 and table.contains_xy(t[:2]):
            issues.append(
                SceneIssue(
                    file, scene.line_of(ploc), f"objects.{i}.position",
                    f"{_label(obj, i)} reaches {1000 * (table.height - fp.z_min):.0f} mm into the table top",
                    f"raise z to at least the table height {table.height} (or give only [x, y] to rest it on the table)",
                )
            )
        for j, other in footprints:
            depth = footprint_overlap(fp, other)
            if depth > 0.002:
                issues.append(
                    SceneIssue(
                        file, scene.line_of(ploc), f"objects.{i}.position",
                        f"{_label(obj, i)} is inside {_label(scene.objects[j], j)} (overlap {1000 * depth:.0f} mm)",
                        "move one of them apart, or drop both positions and use a placement rule",
                    )
                )
        footprints.append((i, fp))
    seen: dict[str, int] = {}
    for i, obj in enumerate(scene.objects):
        if obj.instance is None:
            continue
        if obj.instance in seen:
            issues.append(
                SceneIssue(
                    file, scene.line_of(("objects", i, "instance")), f"objects.{i}.instance",
                    f"instance name {obj.instance!r} is already used by object {seen[obj.instance]}",
                    "give every instance a unique name, or leave instance out for automatic names",
                )
            )
        seen.setdefault(obj.instance, i)
    issues += _library_issues(scene, file, names if library is not None else None)
    issues += _camera_issues(scene, file)
    issues += _placement_issues(scene, file)
    return issues


def _label(obj: ObjectSpec, i: int) -> str:
    return f"object {i} ({obj.instance or obj.name or Path(obj.mesh or '').name})"


def _library_issues(scene: Scene, file: str, names: list[str | None] | None) -> list[SceneIssue]:
    """Objects of one library name (``names``: as resolved) that disagree on ``library``."""
    issues = []
    for i, j in scene.library_conflicts(names):
        obj, first = scene.objects[i], scene.objects[j]
        issues.append(
            SceneIssue(
                file, scene.line_of(("objects", i, "library")), f"objects.{i}.library",
                f"{_label(obj, i)} is {_listing(obj)} but {_label(first, j)} of the same name is {_listing(first)}",
                LIBRARY_CONFLICT_FIX,
            )
        )
    return issues


def _listing(obj: ObjectSpec) -> str:
    said = "library" in obj.model_fields_set
    return f"library: {'true' if obj.library else 'false'}{'' if said else ' (the default)'}"


def _camera_issues(scene: Scene, file: str) -> list[SceneIssue]:
    issues = []
    centre = np.array([*scene.table.center, scene.table.height])
    for i, cam in enumerate(scene.cameras):
        uv, z = project_points(cam.T_world_cam, cam.fovy_deg, cam.width, cam.height, centre[None])
        inside = z[0] > 0 and 0 <= uv[0, 0] < cam.width and 0 <= uv[0, 1] < cam.height
        if not inside:
            key = "look_at" if cam.look_at is not None else ("quat_wxyz" if cam.quat_wxyz is not None else "position")
            issues.append(
                SceneIssue(
                    file, scene.line_of(("cameras", i, key)), f"cameras.{i}.{key}",
                    f"camera {cam.name!r} does not see the table (its centre {tuple(np.round(centre, 3))} is outside the view)",
                    f"point it at the table, e.g. look_at: [{centre[0]:.2f}, {centre[1]:.2f}, {centre[2]:.2f}]",
                )
            )
    return issues


def _placement_issues(scene: Scene, file: str) -> list[SceneIssue]:
    issues = []
    p = scene.placement
    unposed = [o for o in scene.objects if not o.posed]
    if p is None:
        if unposed:
            i = scene.objects.index(unposed[0])
            issues.append(
                SceneIssue(
                    file, scene.line_of(("objects", i)), f"objects.{i}",
                    f"{_label(unposed[0], i)} has no position and the scene has no placement rule",
                    "give it a position, or add `placement: {layout: packed, seed: 0}`",
                )
            )
        return issues
    lo = np.array(scene.table.center) - np.array(scene.table.size) / 2
    hi = np.array(scene.table.center) + np.array(scene.table.size) / 2
    r = np.array(p.region)
    if np.any(r[:2] < lo - 1e-9) or np.any(r[2:] > hi + 1e-9):
        issues.append(
            SceneIssue(
                file, scene.line_of(("placement", "region")), "placement.region",
                f"region {list(p.region)} is not inside the table top [{lo[0]:.2f}, {lo[1]:.2f}, {hi[0]:.2f}, {hi[1]:.2f}]",
                "shrink the region to lie on the table",
            )
        )
    if p.layout == "occluded":
        names = {o.instance for o in scene.objects} | {o.name for o in scene.objects}
        if p.target is not None and p.target not in names and not unposed:
            issues.append(
                SceneIssue(
                    file, scene.line_of(("placement", "target")), "placement.target",
                    f"occlusion target {p.target!r} is not one of the scene's objects",
                    "name one of the listed objects (instance or library name)",
                )
            )
        if p.camera is not None and p.camera not in [c.name for c in scene.cameras]:
            issues.append(
                SceneIssue(
                    file, scene.line_of(("placement", "camera")), "placement.camera",
                    f"no camera named {p.camera!r}", f"use one of {', '.join(c.name for c in scene.cameras)}",
                )
            )
    return issues
