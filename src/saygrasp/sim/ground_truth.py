"""The simulator's ground truth, for evaluation and tests ONLY.

Nothing in speech, language, perception, grasp or robot/motion may import this
module: a pipeline that reads the true poses or masks would score itself. The
evaluation code (``saygrasp.eval``) and tests use it to score the pipeline.

Segmentation ids: 0 = no object (background, floor, table, robot); 1..N =
the world's object instances in ``world.instance_names`` order.
"""

from __future__ import annotations

import mujoco
import numpy as np
from numpy.typing import NDArray

from saygrasp.core.errors import SceneError
from saygrasp.sim.compiled import CompiledWorld, Instance

# A geom group no scene uses: "render alone" moves one object's geoms here.
_SOLO_GROUP = 5


def _instance(world: CompiledWorld, instance: str) -> Instance:
    if instance not in world.instances:
        raise SceneError(f"no object instance {instance!r} in the world", f"use one of {', '.join(world.instance_names)}")
    return world.instances[instance]


def object_poses(world: CompiledWorld) -> dict[str, NDArray[np.float64]]:
    """``T_world_obj`` (4x4, model frame -> world) of every object instance, now."""
    out = {}
    for name, inst in world.instances.items():
        T = np.eye(4)
        T[:3, :3] = world.data.xmat[inst.body_id].reshape(3, 3)
        T[:3, 3] = world.data.xpos[inst.body_id]
        out[name] = T
    return out


def object_pose(world: CompiledWorld, instance: str) -> NDArray[np.float64]:
    return object_poses(world)[_instance(world, instance).name]


def library_name(world: CompiledWorld, instance: str) -> str:
    """The library object an instance is (``"apple_0"`` -> ``"apple"``)."""
    return _instance(world, instance).entry.name


def _geom_to_label(world: CompiledWorld) -> NDArray[np.int32]:
    """Label (0 or 1..N) of every geom, by the body it belongs to."""
    m = world.model
    body_label = np.zeros(m.nbody, dtype=np.int32)
    for k, inst in enumerate(world.instances.values(), start=1):
        body_label[inst.body_id] = k
    # Child bodies (if an object ever has them) inherit their root's label.
    body_label = np.maximum(body_label, body_label[m.body_rootid])
    return body_label[m.geom_bodyid]


def _render_labels(world: CompiledWorld, camera: str | None, option: mujoco.MjvOption | None = None) -> NDArray[np.int32]:
    cam = world.scene.camera(camera)
    r = world.renderer(cam.width, cam.height)
    r.update_scene(world.data, camera=cam.name, scene_option=option)
    r.enable_segmentation_rendering()
    try:
        seg = r.render()
    finally:
        r.disable_segmentation_rendering()
    objid, objtype = seg[..., 0], seg[..., 1]
    labels = np.zeros(objid.shape, dtype=np.int32)
    is_geom = (objtype == int(mujoco.mjtObj.mjOBJ_GEOM)) & (objid >= 0)
    labels[is_geom] = _geom_to_label(world)[objid[is_geom]]
    return labels


def segmentation(world: CompiledWorld, camera: str | None = None) -> tuple[NDArray[np.int32], dict[int, str]]:
    """Instance ids (H, W) as seen by ``camera`` and the id -> instance name map."""
    labels = _render_labels(world, camera)
    return labels, {k: name for k, name in enumerate(world.instances, start=1)}


def instance_mask(world: CompiledWorld, camera: str | None, instance: str) -> NDArray[np.bool_]:
    labels, ids = segmentation(world, camera)
    k = {v: k for k, v in ids.items()}[_instance(world, instance).name]
    return labels == k


def solo_mask(world: CompiledWorld, camera: str | None, instance: str) -> NDArray[np.bool_]:
    """Pixels the object would cover with nothing else in the scene."""
    inst = _instance(world, instance)
    m = world.model
    geoms = np.flatnonzero(m.geom_bodyid == inst.body_id)
    saved = m.geom_group[geoms].copy()
    option = mujoco.MjvOption()
    option.geomgroup[:] = 0
    option.geomgroup[_SOLO_GROUP] = 1
    try:
        # Only its visual geoms: collision parts (group 3) are hidden in normal renders too.
        m.geom_group[geoms[saved == 2]] = _SOLO_GROUP
        labels = _render_labels(world, camera, option)
    finally:
        m.geom_group[geoms] = saved
    k = list(world.instances).index(inst.name) + 1
    return labels == k


def visible_fraction(world: CompiledWorld, camera: str | None, instance: str) -> float:
    """Visible pixels of the object / pixels it covers when rendered alone (0 when out of view)."""
    alone = int(solo_mask(world, camera, instance).sum())
    if alone == 0:
        return 0.0
    return float(instance_mask(world, camera, instance).sum()) / alone
