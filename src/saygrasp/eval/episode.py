"""Scoring one simulated episode against the simulator's ground truth (evaluation only).

``Snapshot`` is the ground truth when the camera frame was taken (before the arm moved
anything); ``score_episode`` compares what the pipeline chose and did with it.
``GroundTruthJudge`` plugs both into ``app.sim_run.run_episode`` (its ``EpisodeJudge``), so
the product's simulated run never imports this package: the caller hands the judge in.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from saygrasp.app.results import PipelineResult
from saygrasp.core.command import Destination
from saygrasp.core.spatial import SpeakerFrame
from saygrasp.eval import perception_metrics as pm
from saygrasp.sim import ground_truth as gt
from saygrasp.sim.world import World

LIFT_SUCCESS_HEIGHT = 0.10  # m the object must rise (both papers' criterion: lifted clear of the table)


@dataclass
class EpisodeScore:
    """Ground-truth comparison of one episode (simulation only)."""

    chosen_instance: str | None = None
    expected_instance: str | None = None
    right_instance: bool | None = None
    mask_iou: float | None = None
    centre_error_cm: float | None = None
    rotation_error_deg: float | None = None
    lifted_instance: str | None = None
    lift_height: float | None = None
    grasp_success: bool = False
    robot_said_success: bool = False
    target_visible_fraction: float | None = None
    extra: dict[str, bool] = field(default_factory=dict)


@dataclass
class Snapshot:
    """Ground truth at the moment the camera frame was taken (before the arm moved anything)."""

    labels: NDArray[np.int32]
    id_to_instance: dict[int, str]
    poses: dict[str, NDArray[np.float64]]

    @classmethod
    def take(cls, world: World, camera: str | None) -> Snapshot:
        labels, ids = gt.segmentation(world, camera)
        return cls(labels, ids, gt.object_poses(world))


def _best_instance(mask: NDArray[np.bool_], seen: Snapshot) -> tuple[str | None, float]:
    """The instance whose true mask overlaps ``mask`` most in ``seen``, and that overlap (IoU)."""
    best, best_iou = None, 0.0
    for label, name in seen.id_to_instance.items():
        iou = pm.mask_iou(mask, seen.labels == label)
        if iou > best_iou:
            best, best_iou = name, iou
    return best, best_iou


def score_episode(world: World, result: PipelineResult, snapshot: Snapshot, expected_instance: str | None,
                  later_looks: Sequence[Snapshot] = ()) -> EpisodeScore:
    """Compare what the pipeline chose (against the scene as it was seen) and did (now) with ground truth.

    ``later_looks``: the ground truth at each later camera frame of the request (after set-asides or
    pushes). The chosen proposal is judged in the look its mask fits best, the one it was chosen in:
    judged against the first, a target chosen after a neighbour was moved away was scored as that
    neighbour, where the neighbour had stood."""
    score = EpisodeScore(expected_instance=expected_instance, robot_said_success=result.ok)
    perception = result.perception
    if perception is not None and perception.target is not None:
        mask = perception.target.mask
        seen = max([snapshot, *later_looks], key=lambda look: _best_instance(mask, look)[1])
        ids, id_to_instance = seen.labels, seen.id_to_instance
        best, _ = _best_instance(mask, seen)
        score.chosen_instance = best
        if expected_instance is not None:
            score.mask_iou = pm.mask_iou(mask, ids == _label_of(id_to_instance, expected_instance))
            score.right_instance = best == expected_instance and score.mask_iou >= 0.5
        if perception.pose is not None and best is not None:
            instance = expected_instance if expected_instance is not None else best
            T_true = seen.poses[instance]
            entry = world.library.get(gt.library_name(world, instance))
            mesh = world.library.mesh(entry.name)
            # E-CPE at the centre of the model's bounding box; box symmetry about the model axes.
            centre = mesh.bounds.mean(axis=0)
            score.centre_error_cm = pm.centre_error_cm(perception.pose.T_world_obj, T_true, centre)
            score.rotation_error_deg = pm.rotation_error_deg(perception.pose.R, T_true[:3, :3], entry.symmetry,
                                                             box_R=np.eye(3), box_half=mesh.extents / 2.0)
    if result.place_outcome is not None and result.command is not None:
        score.extra["placed"] = place_satisfied(world, snapshot, result.command.destination,
                                                expected_instance or score.chosen_instance)
        score.grasp_success = bool(score.extra["placed"] and result.place_outcome.success)
        return score
    # Lift: which object rose, by how much (ground truth, after execution).
    if result.outcome is not None:
        poses = gt.object_poses(world)
        rises = {name: poses[name][2, 3] - T[2, 3] for name, T in snapshot.poses.items() if name in poses}
        if rises:
            lifted = max(rises, key=rises.__getitem__)
            score.lifted_instance, score.lift_height = lifted, float(rises[lifted])
            wanted = expected_instance or score.chosen_instance
            score.grasp_success = bool(rises[lifted] >= LIFT_SUCCESS_HEIGHT and (wanted is None or lifted == wanted))
            if score.grasp_success and expected_instance is not None and lifted == expected_instance:
                # The one asked for was lifted: the right object, though the last view's mask (after a slide or a
                # set-aside moved it) may not overlap where the first view saw it.
                score.chosen_instance, score.right_instance = lifted, True
    return score


def place_satisfied(world: World, snapshot: Snapshot, destination: Destination | None, instance: str | None) -> bool:
    """Ground truth: is ``instance`` now resting where ``destination`` said (speaker's directions)?"""
    if instance is None or destination is None:
        return False
    now, before = gt.object_poses(world)[instance][:3, 3], snapshot.poses[instance][:3, 3]
    speaker = SpeakerFrame()
    resting = abs(now[2] - before[2]) < 0.03 or destination.kind == "on"
    if not resting or np.linalg.norm((now - before)[:2]) < 0.03:
        return False
    if destination.reference is None:  # relative to the speaker: "in front of me"
        if destination.kind == "in_front_of" or destination.kind == "near":
            return bool(speaker.frontness(now[None])[0] > speaker.frontness(before[None])[0] + 0.03)
        return True
    # The reference: the instance of that kind nearest the spot (ground truth positions).
    names = set(destination.reference.object_names)
    refs = [n for n in snapshot.poses if n != instance and gt.library_name(world, n) in names]
    if not refs:
        return False
    ref = min(refs, key=lambda n: np.linalg.norm(snapshot.poses[n][:2, 3] - now[:2]))
    r = snapshot.poses[ref][:3, 3]
    d = now - r
    checks = {
        "on": np.linalg.norm(d[:2]) < 0.08 and d[2] > 0.0,
        "near": np.linalg.norm(d[:2]) < 0.20,
        "left_of": speaker.leftness(d[None])[0] > 0.03,
        "right_of": speaker.leftness(d[None])[0] < -0.03,
        "in_front_of": speaker.frontness(d[None])[0] > 0.03,
        "behind": speaker.frontness(d[None])[0] < -0.03,
    }
    return bool(checks.get(destination.kind, np.linalg.norm(d[:2]) < 0.25))


def _label_of(id_to_instance: dict[int, str], instance: str) -> int:
    for label, name in id_to_instance.items():
        if name == instance:
            return label
    return -1


class GroundTruthJudge:
    """``app.sim_run.EpisodeJudge`` from the simulator's ground truth: ``observe`` keeps a snapshot
    each time a frame is taken, ``judge`` scores the finished run; the score stays in ``score``."""

    def __init__(self, expected_instance: str | None = None) -> None:
        self.expected_instance = expected_instance
        self.snapshot: Snapshot | None = None
        self.later_looks: list[Snapshot] = []
        self.score: EpisodeScore | None = None

    def observe(self, world: World, camera: str) -> None:
        if self.snapshot is None:
            self.snapshot = Snapshot.take(world, camera)
        else:
            self.later_looks.append(Snapshot.take(world, camera))

    def judge(self, world: World, result: PipelineResult) -> dict[str, object]:
        assert self.snapshot is not None, "observe() runs before judge()"
        self.score = score_episode(world, result, self.snapshot, self.expected_instance, self.later_looks)
        return vars(self.score)
