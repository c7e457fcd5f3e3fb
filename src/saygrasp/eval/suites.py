"""Benchmark suites: a documented YAML format, and the built-in suites' episode generators.

A suite is either a list of explicit ``episodes`` (scene file or inline scene,
a command as text or audio, the expected target instance) or a built-in
``protocol`` whose episodes are generated from a seed:

- ``wsgs_table``: WSGS Table I. Targets at 5 positions; at the ``occluded``
  positions the target is hidden behind another object and the command names
  that object ("the mug behind the cereal box").
- ``seed2_table``: the second paper's Fig. 17. Each scene is run once with the
  command as text and once as synthesised speech.
- ``clutter``: the GIGA/VGN clutter-removal protocol (``layout`` packed or pile).
- ``speech_noise``: seed2 episodes as speech with noise at several SNRs.

See docs/suites.md for every field.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Annotated, Any, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

from saygrasp.core.errors import SaygraspError
from saygrasp.core.limits import MAX_SEED
from saygrasp.core.safe_yaml import YamlInputError, load_yaml, read_text_capped
from saygrasp.objects.library import ObjectLibrary
from saygrasp.sim.lighting import varied_lights


class SuiteError(SaygraspError):
    """A suite file is missing or malformed."""


class _Strict(BaseModel):
    # As scene files (sim/scene.py): unknown keys refused, and no NaN / inf in any float field.
    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)


Count = Annotated[int, Field(ge=1, le=100_000, strict=True)]
Seed = Annotated[int, Field(ge=0, le=MAX_SEED, strict=True)]
PerRound = Annotated[int, Field(ge=0, le=40, strict=True)]


class TargetSpec(_Strict):
    name: str
    colour: str


class ExplicitEpisode(_Strict):
    id: str | None = None
    scene: str | dict
    say: str | None = None
    audio: str | None = None
    expected: str | None = None  # the instance the command means
    tags: dict[str, Any] = Field(default_factory=dict)


class SpeechSpec(_Strict):
    voices: list[str] = Field(default_factory=lambda: ["en-us", "en-gb"])
    speeds: list[Annotated[int, Field(ge=80, le=450)]] = Field(default_factory=lambda: [150, 170])  # espeak's -s range
    snr_db: list[Annotated[float, Field(ge=-30, le=100)] | None] = Field(default_factory=lambda: [None])
    noise: Literal["white", "babble"] = "white"


class Suite(_Strict):
    name: str
    description: str = ""
    protocol: Literal["episodes", "wsgs_table", "seed2_table", "clutter", "speech_noise"] = "episodes"
    robot: Literal["panda", "ur5e"] = "panda"
    seed: Annotated[int, Field(ge=0, le=MAX_SEED, strict=True)] = 0
    anchors: dict[str, float] = Field(default_factory=dict)
    episodes: list[ExplicitEpisode] = Field(default_factory=list)
    # wsgs_table
    targets: list[TargetSpec] = Field(default_factory=list)
    positions: list[tuple[float, float]] = Field(default_factory=list)
    occluded: list[int] = Field(default_factory=list)  # indices into positions
    distractors: Annotated[int, Field(ge=0, le=20, strict=True)] = 3
    distractor_pool: list[str] = Field(default_factory=list)
    # seed2_table / speech_noise
    scenes: Count = 20
    objects_per_scene: tuple[Annotated[int, Field(ge=1, le=40)], Annotated[int, Field(ge=1, le=40)]] = (2, 5)
    speech: SpeechSpec = Field(default_factory=SpeechSpec)
    # clutter
    layout: Literal["packed", "pile"] = "packed"
    rounds: Count = 10
    objects_per_round: Annotated[int, Field(ge=1, le=40, strict=True)] = 5
    max_consecutive_failures: Annotated[int, Field(ge=1, le=100, strict=True)] = 2
    object_pool: list[str] = Field(default_factory=list)
    # Objects the pipeline's library lacks (the simulator has them): each round puts this many of them on
    # the table, and requests name them by colour and place ("the leftmost yellow thing"; eval/unlisted.py).
    unlisted_pool: list[str] = Field(default_factory=list)
    unlisted_per_round: Annotated[int, Field(ge=0, le=40, strict=True)] = 0
    # Generated objects (objects/unseen.py, eval/unseen.py): each round puts this many (a number, or
    # [min, max]) on the table, their seeds drawn from [start, end); listed: in the pipeline's library
    # and asked for by colour and noun ("the red gizmo"); else library: false, by colour and place.
    unseen_seeds: tuple[Seed, Seed] | None = None
    unseen_per_round: PerRound | tuple[PerRound, PerRound] = 0
    unseen_listed: Annotated[bool, Field(strict=True)] = True
    # every episode's camera: a real camera's depth errors (sim/depth_noise.py), None = exact depth
    depth_noise: Literal["d435", "azure_kinect"] | None = None
    # the scene lights: the default ones, or drawn per episode around them (sim/lighting.py)
    lighting: Literal["fixed", "varied"] = "fixed"
    # slide a target lying flat over a seen table edge (app.slide_to_edge; PipelineConfig.slide_flat)
    slide_flat: Annotated[bool, Field(strict=True)] = True


    @model_validator(mode="after")
    def _unseen_fits(self) -> Suite:
        per = self.unseen_per_round
        lo, hi = (per, per) if isinstance(per, int) else per
        if lo > hi:
            raise ValueError(f"unseen_per_round [{lo}, {hi}]: the minimum is above the maximum")
        if hi and self.unseen_seeds is None:
            raise ValueError("unseen_per_round needs unseen_seeds: [start, end] to draw the generated objects from")
        if self.unseen_seeds is not None and self.unseen_seeds[1] - self.unseen_seeds[0] < max(hi, 1):
            raise ValueError(f"unseen_seeds {list(self.unseen_seeds)} holds fewer than {max(hi, 1)} seeds (end is excluded)")
        if hi + min(self.unlisted_per_round, len(self.unlisted_pool)) > self.objects_per_round:
            raise ValueError("unseen_per_round and unlisted_per_round together exceed objects_per_round")
        return self


def builtin_suite_path(name: str) -> Path:
    return Path(str(resources.files("saygrasp.eval").joinpath("suites", f"{name}.yaml")))


def builtin_suites() -> list[str]:
    folder = Path(str(resources.files("saygrasp.eval").joinpath("suites")))
    return sorted(p.stem for p in folder.glob("*.yaml"))


def load_suite(name_or_path: str | Path) -> tuple[Suite, Path]:
    """A suite by built-in name (``wsgs_table``) or path; errors name the field and the fix."""
    path = Path(name_or_path)
    if not path.exists():
        candidate = builtin_suite_path(str(name_or_path))
        if not candidate.exists():
            raise SuiteError(f"no suite file {name_or_path}", f"give a path, or one of the built-in suites: {', '.join(builtin_suites())}")
        path = candidate
    try:  # the capped, bomb-proof reader scene files use (core/safe_yaml.py)
        _, raw = load_yaml(read_text_capped(path, what="suite file"))
    except YamlInputError as err:
        line = f":{err.line}" if err.line else ""
        raise SuiteError(f"{path}{line}: {err.problem}", err.fix) from None
    if not isinstance(raw, dict):
        raise SuiteError(f"{path} must be a mapping of suite fields", "see docs/suites.md")
    try:
        return Suite.model_validate(raw), path
    except ValidationError as err:
        first = err.errors()[0]
        loc = ".".join(str(x) for x in first["loc"])
        raise SuiteError(f"{path}: {loc}: {first['msg']}, got {first.get('input')!r:.60}",
                         "see docs/suites.md for the suite fields") from None


@dataclass
class EpisodeSpec:
    """One episode, picklable so that worker processes can run it.

    ``scene`` is a Scene as a dict (or a scene file path). ``command`` is the
    text; ``speech`` (voice, speed, snr_db, noise) asks for it to be synthesised
    and recognised instead. ``occluder_command`` asks for the command to name the
    object in front of the hidden target, which is known once the world is built.
    """

    id: str
    scene: dict[str, Any] | str  # a scene's fields, or a scene file's path
    command: str | None
    expected: str | None
    tags: dict[str, Any] = field(default_factory=dict)
    speech: dict[str, Any] | None = None
    audio: str | None = None
    occluder_command: str | None = None  # e.g. "pick up the {target} behind the {occluder}"
    slide_flat: bool = True  # the pipeline's PipelineConfig.slide_flat (the suite's)
    robot: str | None = None  # the arm instead of the scene's (``bench --robot`` on explicit episodes)


def _camera() -> dict:
    return {"name": "front", "position": [1.2, 0.0, 0.75], "look_at": [0.5, 0.0, 0.0], "fovy_deg": 45,
            "width": 640, "height": 480}


def _scene(robot: str, objects: list[dict], placement: dict | None, depth_noise: str | None = None,
           lighting: str = "fixed", seed: int = 0) -> dict:
    """A scene dict; ``lighting`` "varied" draws its lights from ``seed`` (its own stream)."""
    scene = {"robot": {"name": robot}, "cameras": [{**_camera(), "depth_noise": depth_noise}], "objects": objects}
    if placement is not None:
        scene["placement"] = placement
    if lighting == "varied":
        scene["lights"] = varied_lights(np.random.default_rng([int(seed), 11]))
    return scene


def wsgs_table_episodes(suite: Suite, robot: str) -> list[EpisodeSpec]:
    """Every target at every position; the ``occluded`` positions hide it behind another object."""
    rng = np.random.default_rng(suite.seed)
    episodes = []
    pool = [n for n in suite.distractor_pool]
    for ti, target in enumerate(suite.targets):
        for pi, (x, y) in enumerate(suite.positions):
            others = [n for n in pool if n != target.name]
            picks = [others[i] for i in rng.choice(len(others), size=suite.distractors, replace=False)]
            seed = int(rng.integers(1 << 30))
            target_obj = {"name": target.name, "instance": "target", "colour": target.colour}
            occluded = pi in suite.occluded
            if occluded:
                objects = [target_obj] + [{"name": n} for n in picks]
                placement = {"layout": "occluded", "seed": seed, "target": "target"}
                command = None
                occluder_command = f"pick up the {target.colour} {_words(target.name)} behind the {{occluder}}"
            else:
                objects = [dict(target_obj, position=[x, y], yaw_deg=float(rng.uniform(0, 180)))] + [{"name": n} for n in picks]
                placement = {"layout": "packed", "seed": seed}
                command = f"pick up the {target.colour} {_words(target.name)}"
                occluder_command = None
            episodes.append(EpisodeSpec(
                id=f"{target.name}@{pi}", scene=_scene(robot, objects, placement, suite.depth_noise, suite.lighting, seed),
                command=command,
                expected="target", tags={"occluded": occluded, "position": pi, "target": target.name},
                occluder_command=occluder_command,
            ))
    return episodes


def _words(name: str) -> str:
    """How a person says a library name: cereal_box -> cereal box."""
    return name.replace("_large", "").replace("_", " ")


def seed2_episodes(suite: Suite, robot: str, snrs: list[float | None] | None = None) -> list[EpisodeSpec]:
    """Scenes of 2-5 distinct objects; each scene with the command as text and as speech."""
    library = ObjectLibrary.builtin()
    rng = np.random.default_rng(suite.seed)
    pool = list(suite.object_pool)
    episodes = []
    for k in range(suite.scenes):
        n = int(rng.integers(suite.objects_per_scene[0], suite.objects_per_scene[1] + 1))
        names = [pool[i] for i in rng.choice(len(pool), size=n, replace=False)]
        colours = library.get(names[0]).colours or ("grey",)  # a colour the object really comes in
        target_colour = str(colours[int(rng.integers(len(colours)))])
        objects = [{"name": names[0], "instance": "target", "colour": target_colour}] + [{"name": m} for m in names[1:]]
        seed = int(rng.integers(1 << 30))
        scene = _scene(robot, objects, {"layout": "packed", "seed": seed}, suite.depth_noise, suite.lighting, seed)
        verb = ["pick up the", "grab the", "give me the", "please pick up the"][k % 4]
        text = f"{verb} {target_colour} {_words(names[0])}"
        voice = suite.speech.voices[k % len(suite.speech.voices)]
        speed = suite.speech.speeds[k % len(suite.speech.speeds)]
        if snrs is None:
            episodes.append(EpisodeSpec(id=f"scene{k}-text", scene=scene, command=text, expected="target",
                                        tags={"input": "text", "target": names[0]}))
            snr_list: list[float | None] = [None]
        else:
            snr_list = snrs
        for snr in snr_list:
            tag = "speech" if snr is None else f"speech@{snr:g}dB"
            episodes.append(EpisodeSpec(
                id=f"scene{k}-{tag}", scene=scene, command=text, expected="target",
                tags={"input": "speech", "snr_db": snr, "target": names[0]},
                speech={"voice": voice, "speed": speed, "snr_db": snr, "noise": suite.speech.noise},
            ))
    return episodes


def explicit_episodes(suite: Suite, base_dir: Path, robot: str | None = None) -> list[EpisodeSpec]:
    """The suite's listed episodes; ``robot``: the arm every one runs with, whatever its scene names."""
    out = []
    for i, ep in enumerate(suite.episodes):
        scene = ep.scene if isinstance(ep.scene, dict) else str((base_dir / ep.scene).resolve())
        audio = str((base_dir / ep.audio).resolve()) if ep.audio else None
        if (ep.say is None) == (audio is None):
            raise SuiteError(f"episode {ep.id or i} needs exactly one of say or audio", "give the command as text (say) or a recording (audio)")
        out.append(EpisodeSpec(id=ep.id or f"episode{i}", scene=scene, command=ep.say, expected=ep.expected,
                               tags=dict(ep.tags, input="speech" if audio else "text"), audio=audio, robot=robot))
    return out
