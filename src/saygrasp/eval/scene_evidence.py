"""What the scene check (``app/interpret.py``) would weigh for one spoken run, with the verdict of acting
on each reading, so that its weights can be fitted offline (``scripts/fit_interpret.py``).

The run itself acts on the command as heard (``PipelineConfig(scene_check=False)``), so its verdict is
what "kept" gives. Each sound-alike reading that names other objects at least ``FLOOR`` likely in view
(below any ``in_view`` worth trying) is scored on the audio (as the check scores, and without the
decode's prompt: ``logprob_unprompted``, to weigh the cheaper score) and run typed at the same table:
its verdict is what "adopted" would give. "Ask" is asked back. Only ``eval/`` reads the ground truth.
"""

from __future__ import annotations

from collections.abc import Callable

from saygrasp.app.interpret import gather_evidence
from saygrasp.app.pipeline import Pipeline
from saygrasp.app.results import PipelineResult
from saygrasp.eval.spoken_runs import PerceptionCache, TableView, judge, run_command
from saygrasp.perception.seen import SeenObjects, seen_objects

FLOOR = 0.05


def table_seen(pipeline: Pipeline, view: TableView) -> Callable[[], SeenObjects]:
    """What is on this table, looked at once on first use (the look does not depend on the command)."""
    held: list[SeenObjects] = []

    def seen() -> SeenObjects:
        if not held:
            held.append(seen_objects(pipeline.look(view.frame, view.q, view.opening, "none")))
        return held[0]
    return seen


def scene_evidence(pipeline: Pipeline, view: TableView, result: PipelineResult, target: str,
                   cache: PerceptionCache, seen: Callable[[], SeenObjects]) -> dict | None:
    """The evidence of one spoken run (``interpret.Evidence.to_dict``), each other reading with the
    ``verdict`` of acting on it; None when the check has nothing to weigh."""
    transcript, command = result.transcript, result.command
    if transcript is None or command is None or not transcript.ok:
        return None
    evidence = gather_evidence(transcript, command, seen(), pipeline.understand, floor=FLOOR)
    if evidence is None:
        return None
    out = evidence.to_dict()
    plain = transcript.hearing.score([out["heard"]["text"], *[o["text"] for o in out["others"]]], prompted=False)
    out["heard"]["logprob_unprompted"] = round(plain[0].logprob, 3)
    for other, score in zip(out["others"], plain[1:]):
        acted, typed = run_command(pipeline, view, text=other["text"], cache=cache)
        other["verdict"] = judge(acted, typed, view, target).verdict
        other["logprob_unprompted"] = round(score.logprob, 3)
    return out
