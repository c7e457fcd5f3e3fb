"""What a user chooses once per session: the ``PipelineConfig`` every command of a ``Pipeline`` runs under."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

from saygrasp.core.spatial import SpeakerFrame

GraspStrategy = Literal["full", "wsgs_box"]  # saygrasp's full grasp search, or the plain WSGS box grasp


@dataclass
class PipelineConfig:
    """Choices a user makes once per session."""

    whisper_model: str | None = None  # folder or model name; None = the packaged base model
    # Whisper's encoder window (s): None = its 30 s. Shorter is faster and less accurate (en-joe dev,
    # AMD: 30 / 15 / 8 s -> clean slot accuracy 93.6 / 92.3 / 91.0 %, recognition ~2.6x faster at 8 s;
    # docs/session_speed.md).
    speech_window_s: float | None = None
    # A spoken command is checked against what is on the table before anything moves (app/interpret.py).
    scene_check: bool = True
    language: str | None = None  # force "en" / "zh"; None = detect
    speaker: SpeakerFrame = field(default_factory=SpeakerFrame)
    grasp_strategy: GraspStrategy = "full"
    speak_questions: bool = True  # ask back in speech when the command came as speech
    planning_time_s: float = 4.0  # over all grasp candidates
    execute: bool = True  # False = a dry run: stop with status "planned" once the plan exists
    # Motion obstacles: also the unseen far side behind seen steep surfaces, along the camera's rays
    # (robot/collision.py). Safer around an object whose back is hidden, but on these benchmarks it
    # refused more grasps than it saved (docs/decisions/0013-shadow-obstacles-off.md), so off by default: columns.
    shadow_obstacles: bool = False
    # Judge a library object's grasp contacts on the outer surface of its convex parts (what the
    # physics collides: grasp/contact_surface.py), not on its visual mesh. Off: on clutter_pile
    # (UR5e, 50 rounds, realistic sensing) it lowered grasp success 97.8 -> 94.5 %; Panda pile and
    # UR5e packed moved within their noise (docs/grasping.md).
    contact_on_parts: bool = False
    # Try this many of the best grasps in physics (the robot's hand floating against the object's convex
    # parts at its estimated pose, app/grasp_trials.py) and take first the first one that lifts it; 0: off.
    # Off: with 4, unseen_mesh_pile (50 rounds) grasp success on generated objects went 96.7 -> 97.5 %
    # (Panda) and 97.5 -> 97.5 % (UR5e) on dev seeds, 92.7 -> 92.7 % (Panda) held out, and speech end ->
    # grasp chosen 0.24 -> 0.31 s, which the 1.0 s spoken budget (0.95 s now) cannot spare.
    physics_trials: int = 0
    # A registered pose that explains less of the seen points than this is no basis for a grasp: the
    # arm would close on air. In 200 pile rounds (both robots) every lifted object's pose explained
    # >= 53 % of its points; the grasps made on poses under 45 % (cereal boxes and a spoon on top of
    # others, 0-38 %) all closed on nothing.
    min_pose_fitness: float = 0.45
    # Clearing the way (app.clear_way): when neighbours block every grasp of the target, or it is not in
    # view, pick objects the person did not name and set them down elsewhere on the table first (saying so),
    # at most max_moves per request. False: refuse as before, nothing else is moved.
    move_others: bool = True
    max_moves: int = 3
    # A grasp of the target that closed on nothing or slipped: look again and grasp it another way (never the
    # way that failed, grasp.tried), at most this many times per request. One: on clutter_pile (Panda, 50
    # rounds) every re-grasp that worked was the first; the second ones all failed again (mugs whose wall
    # pinches missed twice), so they only added failed grasps.
    max_regrasps: int = 1
    # A target lying flat, wider than the stroke every way across: slide it over a seen table edge and take
    # it across its thickness there (app.slide_to_edge). On by default: flat_objects 0 -> 50 % on both
    # arms, clutter_pile request success +1.4 (Panda) and +0.7 (UR5e) points in 50 rounds, grasp success
    # not lower (docs/clear_the_way.md). An object already overhanging a seen edge is taken with it off too.
    slide_flat: bool = True
