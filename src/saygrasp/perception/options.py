"""Settings of ``perceive``: what counts as an object on the table, the bars the chosen proposal
must clear, and the settings of each step (matching, splitting and joining, registration)."""

from __future__ import annotations

from dataclasses import dataclass, field

from saygrasp.perception.matching import MatchOptions
from saygrasp.perception.pose_options import PoseOptions
from saygrasp.perception.proposals import Segmenter
from saygrasp.perception.split import TARGET_SPLIT, JoinOptions, SplitOptions
from saygrasp.perception.surfaces import ColourJoinOptions


@dataclass(frozen=True)
class PerceptionOptions:
    seed: int = 0
    segmenter: Segmenter | None = None  # default: GeometricSegmenter()
    max_object_height_m: float = 0.40
    min_object_height_m: float = 0.003  # above the plane: thinner is sensor noise / the table itself
    ambiguity_margin: float = 0.04  # best and runner-up closer than this in s_m: ask back
    min_semantic: float = 0.25  # the chosen proposal must look like the named object this much
    verify_top_k: int = 3  # proposals registered against the target model when the call is close
    # The robot's own base stands on the table at its mounting point (the world origin by the
    # project's convention, from calibration, not from the simulator): nothing there is a target.
    robot_base_xy: tuple[float, float] | None = (0.0, 0.0)
    robot_base_radius_m: float = 0.15
    verify_max: int = 6  # ... and at most this many when the command counts or ranks candidates
    min_colour: float = 0.35  # and have the said colour this much
    estimate_pose: bool = True
    split_merged: bool = True  # cut proposals no library object explains along concave creases (split.py)
    join_pieces: bool = True  # join small unexplained pieces (a cut-off handle) to their same-coloured neighbour (split.py)
    join_colours: bool = True  # join the pieces of a multi-coloured object its colour boundaries cut (join_colours.py)
    match: MatchOptions = field(default_factory=MatchOptions)
    split: SplitOptions = field(default_factory=SplitOptions)
    target_split: SplitOptions = TARGET_SPLIT  # the second look when the named object is not found
    join: JoinOptions = field(default_factory=JoinOptions)
    colour_join: ColourJoinOptions = field(default_factory=ColourJoinOptions)
    pose: PoseOptions = field(default_factory=PoseOptions)
