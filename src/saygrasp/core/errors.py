"""The project's error type: every user-facing failure names the problem and the fix."""

from __future__ import annotations


class SaygraspError(Exception):
    """A failure the user can act on.

    ``problem`` says what is wrong, ``fix`` what to do about it. The CLI prints
    both on one line and exits non-zero instead of showing a traceback.
    """

    def __init__(self, problem: str, fix: str = "") -> None:
        self.problem = problem
        self.fix = fix
        super().__init__(f"{problem} (fix: {fix})" if fix else problem)


class SceneError(SaygraspError):
    """A scene file or scene description is invalid."""


class ObjectLibraryError(SaygraspError):
    """An object folder, mesh or object.yaml is missing or broken."""


class AudioError(SaygraspError):
    """Audio is unreadable, empty, silent, too short or too long."""


class ModelError(SaygraspError):
    """A model (weights) cannot be found, or fails its checksum."""


class PerceptionError(SaygraspError):
    """Camera data is invalid (NaN depth, mismatched sizes, bad intrinsics)."""


class GraspError(SaygraspError):
    """No grasp the gripper can close on exists."""


class MotionError(SaygraspError):
    """Inverse kinematics or planning failed; the arm did not move."""
