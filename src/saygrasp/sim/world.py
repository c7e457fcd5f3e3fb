"""``World``: a tabletop world built from a ``Scene``: the objects placed (explicit poses or the
scene's placement rule, with a seed), the world compiled (``build.py``, ``compiled.py``) and
settled; for an occluded layout the target's visible fraction is measured again in the
finished world.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np

from saygrasp.objects.library import ObjectLibrary
from saygrasp.sim.build import build_spec
from saygrasp.sim.clutter import place_scene_objects, scene_seed
from saygrasp.sim.compiled import CompiledWorld
from saygrasp.sim.ground_truth import visible_fraction
from saygrasp.sim.scene import Scene
from saygrasp.sim.scene_file import load_scene

DEFAULT_SETTLE_S = 0.5


class World(CompiledWorld):
    """A compiled world built from a scene (see ``CompiledWorld`` for physics, cameras and rendering)."""

    @classmethod
    def from_scene(
        cls, scene: Scene, library: ObjectLibrary | None = None, robot: str | None = None,
        seed: int | None = None, settle_s: float = DEFAULT_SETTLE_S, with_robot: bool = True,
    ) -> World:
        """Build, place (explicit poses or the placement rule with ``seed``) and settle.

        ``robot`` overrides the scene's robot name; ``with_robot=False`` (or
        ``robot: null`` in the scene) builds the world without an arm.
        """
        if library is None:
            library = ObjectLibrary.builtin()
        placements, layout = place_scene_objects(scene, library, seed=seed)
        robot_name = robot or (scene.robot.name if scene.robot is not None else None)
        spec, robot_model = build_spec(scene, placements, robot_name if with_robot else None)
        world = cls(spec, scene, library, placements, robot_model, layout)
        world.noise_rng = np.random.default_rng(scene_seed(scene, seed))
        if settle_s > 0:
            world.settle(settle_s)
        if layout is not None:
            # Re-measure in the finished world (full resolution, robot present, settled): this is the number to score with.
            cam = scene.placement.camera if scene.placement is not None else None
            frac = visible_fraction(world, cam, layout.target)
            world.layout = replace(layout, visible_fraction=frac)
        return world

    @classmethod
    def from_file(
        cls, path: str | Path, library: ObjectLibrary | None = None, robot: str | None = None,
        seed: int | None = None, settle_s: float = DEFAULT_SETTLE_S, with_robot: bool = True,
    ) -> World:
        """``from_scene`` of a scene file (checked against ``library``, default the built-in one)."""
        if library is None:
            library = ObjectLibrary.builtin()
        return cls.from_scene(load_scene(path, library), library, robot=robot, seed=seed, settle_s=settle_s,
                              with_robot=with_robot)
