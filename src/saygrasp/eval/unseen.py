"""Generated objects in clutter rounds (the ``unseen_mesh`` and ``no_mesh_unseen`` suites).

A suite with ``unseen_seeds: [start, end]`` and ``unseen_per_round`` puts that many objects of
``objects.unseen`` on the table each round, their seeds drawn from the range. With ``unseen_listed``
they are in the pipeline's library and asked for by colour and noun ("pick up the red gizmo"); without,
they are ``library: false`` and asked for by colour and place (``eval/unlisted.py``). Within a round no
two generated objects share both noun and colour, so a request by noun names one of them.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from saygrasp.core.errors import SaygraspError
from saygrasp.eval.unlisted import request_metrics
from saygrasp.eval.suites import Suite
from saygrasp.objects.unseen import TEST_SEEDS, look_of, object_name


def held_out_suite(suite: Suite) -> Suite:
    """``suite`` with its generated objects drawn from ``TEST_SEEDS``, the range kept for the final
    check (same layouts and requests, other objects; the report's title says which seeds)."""
    if suite.unseen_seeds is None:
        raise SaygraspError(f"suite {suite.name!r} has no generated objects to draw from the held-out seeds",
                            "use --held-out with a generated-object suite (unseen_mesh_*, no_mesh_unseen_*)")
    return suite.model_copy(update={"unseen_seeds": (TEST_SEEDS.start, TEST_SEEDS.stop)})


def unseen_count(suite: Suite, rng: np.random.Generator) -> int:
    """How many generated objects this round has; draws from ``rng`` only when the suite has a range
    to draw (suites without generated objects get exactly the rounds they always had)."""
    per = suite.unseen_per_round
    if suite.unseen_seeds is None or per in (0, (0, 0)):
        return 0
    if isinstance(per, int):
        return per
    return int(rng.integers(per[0], per[1] + 1))


def draw_unseen(suite: Suite, rng: np.random.Generator, count: int) -> list[int]:
    """``count`` seeds from the suite's range, in a random order, skipping any whose noun and colour
    repeat one already drawn."""
    if count <= 0 or suite.unseen_seeds is None:
        return []
    start, end = suite.unseen_seeds
    seeds: list[int] = []
    said: set[tuple[str, str]] = set()
    for offset in rng.permutation(end - start):
        look = look_of(start + int(offset))
        if (look.noun, look.colour) not in said:
            said.add((look.noun, look.colour))
            seeds.append(start + int(offset))
            if len(seeds) == count:
                break
    return seeds


def unseen_entries(seeds: list[int], first: int, listed: bool) -> list[dict[str, Any]]:
    """The scene entries of the seeds' objects, instances ``obj<first>`` on (each in its own colour)."""
    return [{"name": object_name(s), "instance": f"obj{first + i}", "colour": look_of(s).colour,
             **({} if listed else {"library": False})} for i, s in enumerate(seeds)]


def unseen_metrics(turns: list[dict[str, Any]]) -> list[tuple[str, float]]:
    """``eval.unlisted.request_metrics`` over the requests for generated objects."""
    return request_metrics([t for t in turns if t.get("unseen")], "generated objects", "generated")
