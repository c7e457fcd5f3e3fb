"""Re-grasping (app.clear_way with grasp.tried): a grasp that closed on nothing or slipped is not tried
again the same way, on the object's next pose; the request looks again and grasps another way, a bounded
number of times, and reports each grasp it made."""

from __future__ import annotations

from dataclasses import dataclass, field
from types import SimpleNamespace

import numpy as np
import pytest

from saygrasp.app.clear_way import run_clearing
from saygrasp.app.config import PipelineConfig
from saygrasp.app.results import PipelineResult
from saygrasp.core.command import Command, NounPhrase
from saygrasp.core.errors import GraspError
from saygrasp.core.grasp import Grasp
from saygrasp.core.transforms import make_transform, rot_z
from saygrasp.eval.clutter import grasps_executed
from saygrasp.grasp.plan import GraspPlan
from saygrasp.grasp.tried import FailedGrasp, in_object_frame, same_grasp, without_failed
from saygrasp.robot.outcome import Outcome


def _top_down(x: float, y: float, yaw: float = 0.0) -> np.ndarray:
    T = make_transform(rot_z(yaw) @ np.diag([1.0, -1.0, -1.0]), [x, y, 0.05])
    return T


def _plan(*poses: np.ndarray) -> GraspPlan:
    return GraspPlan("mug", "full", [Grasp(T, 0.06, 0.05, "box", 1.0) for T in poses])


def test_a_failed_grasp_is_known_again_on_the_objects_new_pose_and_its_half_turn_twin_too():
    T_obj = make_transform(rot_z(0.3), [0.5, 0.1, 0.0])
    failed = FailedGrasp.of(T_obj, _top_down(0.5, 0.1, 0.3))
    moved = make_transform(rot_z(1.2), [0.42, -0.05, 0.0])  # the object slid and turned
    same_on_moved = moved @ failed.T_obj_tcp
    twin = same_on_moved @ make_transform(rot_z(np.pi), [0.0, 0.0, 0.0])
    across = same_on_moved @ make_transform(rot_z(np.pi / 2), [0.0, 0.0, 0.0])
    beside = same_on_moved.copy()
    beside[:3, 3] += [0.03, 0.0, 0.0]
    kept = without_failed(_plan(same_on_moved, twin, across, beside), moved, [failed]).candidates
    assert [k.T_world_tcp.tolist() for k in kept] == [across.tolist(), beside.tolist()]
    assert same_grasp(failed.T_obj_tcp, in_object_frame(moved, twin))


def _from_side(y: float, approach_y: float) -> np.ndarray:
    """A horizontal grasp at (0.5, y, 0.04) coming in along +y (approach_y = 1) or -y (-1)."""
    z = np.array([0.0, approach_y, 0.0])
    x = np.array([0.0, 0.0, 1.0])
    return make_transform(np.column_stack([x, np.cross(z, x), z]), [0.5, y, 0.04])


def test_an_object_the_hand_pushed_away_is_not_approached_from_that_side_again():
    T_obj = make_transform(np.eye(3), [0.5, 0.0, 0.04])
    failed = FailedGrasp.of(T_obj, _from_side(-0.03, 1.0))  # came in along +y ...
    rolled = make_transform(np.eye(3), [0.5, 0.025, 0.04])  # ... and the mug rolled 2.5 cm along +y
    elsewhere = [_from_side(0.025 - 0.03, 1.0) @ make_transform(rot_z(0.0), [0.0, 0.0, -0.05]),  # same side, lower
                 _from_side(0.055, -1.0)]  # from the other side
    kept = without_failed(_plan(*elsewhere), rolled, [failed]).candidates
    assert [k.T_world_tcp.tolist() for k in kept] == [elsewhere[1].tolist()]
    still = make_transform(np.eye(3), [0.5, 0.002, 0.04])  # it did not move: only the same grasp is out
    assert len(without_failed(_plan(*elsewhere), still, [failed]).candidates) == 2


def test_when_every_grasp_left_is_the_one_that_failed_the_grasp_stage_says_so():
    T_obj = np.eye(4)
    failed = FailedGrasp.of(T_obj, _top_down(0.0, 0.0))
    with pytest.raises(GraspError, match="takes it the way that just failed"):
        without_failed(_plan(_top_down(0.0, 0.0)), T_obj, [failed])
    assert without_failed(_plan(_top_down(0.0, 0.0)), T_obj, []).candidates  # nothing failed: all stay


@dataclass
class _ScriptedPipeline:
    """Stands in for Pipeline.run: answers from a script, and records what each run was told."""

    script: list[str]
    config: PipelineConfig = field(default_factory=PipelineConfig)
    calls: list[tuple] = field(default_factory=list)
    library: object = None

    def run(self, frame, driver, text="", command=None, failed_grasps=(), **_):
        self.calls.append(tuple(failed_grasps))
        how = self.script[len(self.calls) - 1]
        shift = 0.02 * len(self.calls)  # the object is seen a little elsewhere each time
        T_world_obj = make_transform(np.eye(3), [0.5 + shift, 0.0, 0.0])
        pose = SimpleNamespace(T_world_obj=T_world_obj, box=SimpleNamespace(center=T_world_obj[:3, 3] + [0, 0, 0.05]))
        perception = SimpleNamespace(pose=pose, target_object="mug", target=None, table=None)
        command = Command(action="pick", target=NounPhrase(head="mug", object_names=("mug",), words="mug"),
                          text="pick up the mug")
        plan = SimpleNamespace(grasp=Grasp(_top_down(0.5 + shift, 0.0), 0.06, 0.05, "box", 1.0))
        if how == "lifted":
            return PipelineResult("success", "done", "holding it", command=command, perception=perception,
                                  plan=plan, outcome=Outcome(True, "done", "holding it"))
        if how in ("nothing", "slipped", "stopped"):
            outcome = Outcome(False, "close" if how != "slipped" else "lift", how, stopped=how == "stopped")
            return PipelineResult("failed", "execution", how, command=command, perception=perception, plan=plan,
                                  outcome=outcome)
        return PipelineResult("failed", "grasp", "cannot grasp", command=command, perception=perception)


def _request(script: list[str], **config) -> tuple[PipelineResult, _ScriptedPipeline]:
    pipeline = _ScriptedPipeline(script, PipelineConfig(**config))
    return run_clearing(pipeline, None, None, look=lambda: None, text="pick up the mug"), pipeline


def test_a_grasp_that_closed_on_nothing_is_followed_by_another_look_and_another_way():
    result, pipeline = _request(["nothing", "lifted"])
    assert result.ok
    assert [(a.kind, a.status) for a in result.actions] == [("grasp", "failed"), ("look", "done"), ("grasp", "done")]
    assert result.actions[1].reason == "the grasp failed"
    assert pipeline.calls[0] == () and len(pipeline.calls[1]) == 1
    # the failed grasp is handed on in the object's frame: the TCP straight above the object's origin
    assert np.allclose(pipeline.calls[1][0].T_obj_tcp[:3, 3], [0.0, 0.0, 0.05])
    assert grasps_executed(result) == 2  # both are grasp attempts in the benchmarks


def test_regrasps_are_bounded_and_each_failure_is_remembered():
    result, pipeline = _request(["slipped", "nothing", "nothing", "lifted"], max_regrasps=2)
    assert not result.ok and len(pipeline.calls) == 3
    assert [len(c) for c in pipeline.calls] == [0, 1, 2]
    assert [a.status for a in result.actions if a.kind == "grasp"] == ["failed", "failed", "failed"]
    assert grasps_executed(result) == 3


def test_no_regrasp_after_a_stop_a_refusal_or_without_a_camera_or_in_a_dry_run():
    for script in (["stopped", "lifted"], ["refused", "lifted"]):
        result, pipeline = _request(script, move_others=False)  # (nothing else to move either)
        assert len(pipeline.calls) == 1, script
    result, pipeline = _request(["nothing", "lifted"], max_regrasps=0)
    assert len(pipeline.calls) == 1
    pipeline = _ScriptedPipeline(["nothing", "lifted"])
    run_clearing(pipeline, None, None, look=None, text="pick up the mug")
    assert len(pipeline.calls) == 1
    result, pipeline = _request(["nothing", "lifted"], execute=False)
    assert len(pipeline.calls) == 1


def test_a_hemmed_in_target_nothing_else_can_be_moved_for_is_pushed_itself_once(monkeypatch):
    import saygrasp.app.clear_way as clear_way
    from saygrasp.app.actions import Action
    from saygrasp.grasp.blockers import BlockedGrasps

    pushed = []

    def push(pipeline, driver, perception, view, move, say):
        pushed.append(move)
        say(f"the mug {move.reason.removeprefix('it ')}; I will push it to the left first")
        return Action("push", move.object_name, move.reason, "done", "pushed to the left", where=(0.4, 0.1, 0.05))

    monkeypatch.setattr(clear_way, "push_aside", push)
    monkeypatch.setattr(clear_way, "next_move", lambda *args: None)  # no neighbour can be moved

    class Hemmed(_ScriptedPipeline):
        def run(self, *args, **kwargs):
            result = super().run(*args, **kwargs)
            if result.stage == "grasp":
                result.blocked = BlockedGrasps(np.eye(4)[None], np.array([0.06]), 0.1, 0.003)
                result.perception.target = SimpleNamespace(centroid_world=np.array([0.5, 0.0, 0.05]))
                result.perception.target_index = 0
            return result

    said: list[str] = []
    pipeline = Hemmed(["refused", "refused", "lifted"])
    result = run_clearing(pipeline, None, None, look=lambda: None, announce=said.append, text="pick up the mug")
    assert len(pushed) == 1 and pushed[0].object_name == "mug" and pushed[0].reason == "it is hemmed in"
    assert said == ["the mug is hemmed in; I will push it to the left first"]
    # pushed once, looked again, refused again: no second push of the target
    assert [(a.kind, a.status) for a in result.actions] == [("push", "done"), ("look", "done"), ("grasp", "refused")]
    assert len(pipeline.calls) == 2


def test_after_a_failed_grasp_the_next_plan_is_made_under_the_pose_the_view_could_not_rule_out():
    from saygrasp.core.pose import ObjectPose, OrientedBox
    from saygrasp.grasp.tried import untried_pose

    def pose(yaw: float, *alternatives: ObjectPose) -> ObjectPose:
        T = make_transform(rot_z(yaw), [0.5, 0.0, 0.04])
        return ObjectPose("mug", T, OrientedBox(T[:3, 3], T[:3, :3], np.full(3, 0.04)), 0.9, 0.002, None, alternatives)

    one_end, other_end = pose(0.1), pose(0.1 + np.pi)
    seen = pose(0.1, other_end)
    failed_at_one_end = FailedGrasp.of(one_end.T_world_obj, _top_down(0.5, 0.0), one_end.box.center)
    chosen = untried_pose(seen, [failed_at_one_end])
    assert np.allclose(chosen.T_world_obj, other_end.T_world_obj)
    assert len(chosen.alternatives) == 1 and np.allclose(chosen.alternatives[0].T_world_obj, seen.T_world_obj)
    # A failure under the other end speaks for the seen pose; no failure, or no alternative: the pose as seen.
    failed_at_other_end = FailedGrasp.of(other_end.T_world_obj, _top_down(0.5, 0.0), other_end.box.center)
    assert untried_pose(seen, [failed_at_other_end]) is seen
    assert untried_pose(seen, []) is seen
    assert untried_pose(one_end, [failed_at_one_end]) is one_end
