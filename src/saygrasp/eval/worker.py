"""Per-process benchmark state: one object library and one pipeline per robot, so models load once
per worker process (``eval.bench`` runs episodes in processes; the first call in each builds it)."""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import replace

from saygrasp.app.pipeline import Pipeline
from saygrasp.objects.library import ObjectLibrary
from saygrasp.objects.unseen import unseen_library
from saygrasp.sim.objects import pipeline_library
from saygrasp.sim.world import World


class Worker:
    """The library and a pipeline per robot (models load once). The world keeps its whole library (the
    worker's, plus a round's generated objects); the pipeline gets the world's scene's
    (``sim.objects.pipeline_library``: less its ``library: false`` objects), and builds templates once per
    such library."""

    def __init__(self) -> None:
        self.library = ObjectLibrary.builtin()
        self.pipelines: dict[str, Pipeline] = {}
        self._with: tuple[tuple[int, ...], ObjectLibrary] | None = None

    def library_with(self, seeds: Iterable[int]) -> ObjectLibrary:
        """The worker's library plus the generated objects of ``seeds`` (objects/unseen.py; written to the
        cache once, then read). The last such library is kept: the same seeds give the same library."""
        key = tuple(sorted(set(int(s) for s in seeds)))
        if not key:
            return self.library
        if self._with is None or self._with[0] != key:
            self._with = (key, unseen_library(key, base=self.library))
        return self._with[1]

    def pipeline(self, world: World, slide_flat: bool = True) -> Pipeline:
        """The robot's pipeline, for ``world``'s scene, with ``PipelineConfig.slide_flat`` as given."""
        name = world.robot.name
        if name not in self.pipelines:
            self.pipelines[name] = Pipeline(self.library, world.robot, T_world_base=world.scene.robot.T_world_base)
        pipe = self.pipelines[name]
        pipe.library = pipeline_library(world.scene, world.library or self.library)
        pipe.robot = world.robot
        pipe.T_world_base = world.scene.robot.T_world_base
        pipe.config = replace(pipe.config, slide_flat=slide_flat)
        return pipe


_WORKER: Worker | None = None


def worker() -> Worker:
    """This process's ``Worker``."""
    global _WORKER  # one per process, by design: models load once per worker
    if _WORKER is None:
        _WORKER = Worker()
    return _WORKER
