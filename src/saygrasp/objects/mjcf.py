"""Put library objects into a MuJoCo ``MjSpec``.

Each instance is one body (with a free joint unless ``free`` is false):
- ``{body}/visual``: the visual mesh, group 2, no collisions, no mass; a textured object
  (``entry.textured``) draws its ``visual_path`` with its texture, and an instance colour is not applied;
- ``{body}/collision_00`` ...: the convex parts, group 3, friction and contact
  settings from ``saygrasp.objects.physics``, masses in proportion to the parts'
  volumes so that the body weighs ``entry.mass``.
Mesh assets are shared by all instances of an object (``obj/{name}/...``), so
many apples cost one set of meshes. The body frame is the object's model frame:
``pos`` z = table height puts the object on the table.
"""

from __future__ import annotations

import hashlib
from collections.abc import Sequence

import mujoco
import numpy as np

from saygrasp.objects.entry import ObjectEntry
from saygrasp.objects.meshio import closed_mesh_volume
from saygrasp.objects.physics import (
    CONTACT_CONDIM,
    CONTACT_SOLIMP,
    CONTACT_SOLREF,
    ROLLING_FRICTION,
    TORSIONAL_FRICTION,
)

VISUAL_GROUP = 2
COLLISION_GROUP = 3


def _asset_prefix(entry: ObjectEntry) -> str:
    # The mesh path keeps a user "mug" and the built-in "mug" apart in one spec.
    tag = hashlib.sha1(str(entry.mesh_path).encode()).hexdigest()[:8]
    return f"obj/{entry.name}/{tag}"


def _part_volumes(entry: ObjectEntry) -> np.ndarray:
    # The library fills collision_volumes; entries made by hand get them from the files.
    vols = entry.collision_volumes or [closed_mesh_volume(p) for p in entry.collision_paths]
    return np.maximum(np.asarray(vols, dtype=float), 1e-12)


def _ensure_meshes(spec: mujoco.MjSpec, entry: ObjectEntry) -> tuple[str, list[str], np.ndarray]:
    prefix = _asset_prefix(entry)
    visual = f"{prefix}/visual"
    parts = [f"{prefix}/part_{i:02d}" for i in range(len(entry.collision_paths))]
    if spec.mesh(visual) is None:
        if entry.textured:
            spec.add_texture(name=f"{prefix}/texture", type=mujoco.mjtTexture.mjTEXTURE_2D,
                             file=str(entry.texture_path))
            material = spec.add_material(name=f"{prefix}/material")
            material.textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = f"{prefix}/texture"
        mesh = spec.add_mesh(name=visual, file=str(entry.visual_path or entry.mesh_path))
        # Visual meshes need not be closed: shell inertia never fails (the geom has no mass anyway).
        mesh.inertia = mujoco.mjtMeshInertia.mjMESH_INERTIA_SHELL
        for name, path in zip(parts, entry.collision_paths):
            spec.add_mesh(name=name, file=str(path))
    return visual, parts, _part_volumes(entry)


def add_object(
    spec: mujoco.MjSpec,
    entry: ObjectEntry,
    body_name: str,
    pos: Sequence[float] = (0.0, 0.0, 0.0),
    quat_wxyz: Sequence[float] = (1.0, 0.0, 0.0, 0.0),
    rgba: Sequence[float] | None = None,
    free: bool = True,
    parent: mujoco.MjsBody | None = None,
) -> mujoco.MjsBody:
    """Add one instance of ``entry`` as body ``body_name`` (under ``parent`` or the world body)."""
    visual, parts, volumes = _ensure_meshes(spec, entry)
    body = (parent or spec.worldbody).add_body(name=body_name, pos=list(pos), quat=list(quat_wxyz))
    if free:
        body.add_freejoint(name=f"{body_name}/free")
    colour = list(rgba) if rgba is not None else list(entry.rgba)
    # A textured object shows its texture: white leaves the image's colours as they are (MuJoCo multiplies).
    geom = body.add_geom(
        name=f"{body_name}/visual",
        type=mujoco.mjtGeom.mjGEOM_MESH,
        meshname=visual,
        rgba=[1.0, 1.0, 1.0, 1.0] if entry.textured else colour,
        group=VISUAL_GROUP,
        contype=0,
        conaffinity=0,
        density=0.0,
    )
    if entry.textured:
        geom.material = f"{_asset_prefix(entry)}/material"
    masses = entry.mass * volumes / volumes.sum()
    for i, (name, mass) in enumerate(zip(parts, masses)):
        body.add_geom(
            name=f"{body_name}/collision_{i:02d}",
            type=mujoco.mjtGeom.mjGEOM_MESH,
            meshname=name,
            rgba=[colour[0], colour[1], colour[2], 0.5],
            group=COLLISION_GROUP,
            mass=float(mass),
            friction=[entry.friction, TORSIONAL_FRICTION, ROLLING_FRICTION],
            condim=CONTACT_CONDIM,
            solref=list(CONTACT_SOLREF),
            solimp=list(CONTACT_SOLIMP),
        )
    return body
