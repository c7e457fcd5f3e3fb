"""Per-process benchmark state: one object library and one pipeline per robot, so models load once
per worker process (``eval.bench`` runs episodes in processes; the first call in each builds it)."""

from __future__ import annotations

from saygrasp.app.pipeline import Pipeline
from saygrasp.objects.library import ObjectLibrary
from saygrasp.sim.objects import pipeline_library
from saygrasp.sim.world import World


class Worker:
    """The library and a pipeline per robot (models load once). The world keeps the whole library;
    the pipeline gets the world's scene's (``sim.objects.pipeline_library``: less its ``library: false``
    objects), and builds templates once per such library."""

    def __init__(self) -> None:
        self.library = ObjectLibrary.builtin()
        self.pipelines: dict[str, Pipeline] = {}

    def pipeline(self, world: World) -> Pipeline:
        name = world.robot.name
        if name not in self.pipelines:
            self.pipelines[name] = Pipeline(self.library, world.robot, T_world_base=world.scene.robot.T_world_base)
        pipe = self.pipelines[name]
        pipe.library = pipeline_library(world.scene, self.library)
        pipe.robot = world.robot
        pipe.T_world_base = world.scene.robot.T_world_base
        return pipe


_WORKER: Worker | None = None


def worker() -> Worker:
    """This process's ``Worker``."""
    global _WORKER  # one per process, by design: models load once per worker
    if _WORKER is None:
        _WORKER = Worker()
    return _WORKER
