"""Per-process benchmark state: one object library and one pipeline per robot, so models load once
per worker process (``eval.bench`` runs episodes in processes; the first call in each builds it)."""

from __future__ import annotations

from saygrasp.app.pipeline import Pipeline
from saygrasp.objects.library import ObjectLibrary
from saygrasp.sim.world import World


class Worker:
    """The library and a pipeline per robot (models load once)."""

    def __init__(self) -> None:
        self.library = ObjectLibrary.builtin()
        self.pipelines: dict[tuple[str, ...], Pipeline] = {}

    def pipeline(self, world: World, unlisted: tuple[str, ...] = ()) -> Pipeline:
        """The pipeline for this world's robot, with a library that lacks the ``unlisted`` objects."""
        key = (world.robot.name, *sorted(unlisted))
        if key not in self.pipelines:
            library = self.library.without(unlisted) if unlisted else self.library
            self.pipelines[key] = Pipeline(library, world.robot, T_world_base=world.scene.robot.T_world_base)
        pipe = self.pipelines[key]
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
