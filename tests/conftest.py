"""Shared fixtures, loaded once per test session: the built-in object library (read-only), the
default Whisper recogniser (tests that need other settings build their own), and a renderer of
scene files into a camera frame with each instance's true mask."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from saygrasp.objects.library import ObjectLibrary
from saygrasp.language import parse
from saygrasp.speech import Recognizer


@pytest.fixture(scope="session")
def library() -> ObjectLibrary:
    return ObjectLibrary.builtin()


@pytest.fixture(scope="session")
def recognizer() -> Recognizer:
    rec = Recognizer(read_command=parse)
    _ = rec.model  # load once, here, so each test's timing is recognition only
    return rec


@pytest.fixture(scope="session")
def scene_view(library):
    """``scene_view(yaml_text)`` -> (RGB-D frame of the default camera, {instance: true mask})."""
    from saygrasp.sim import ground_truth
    from saygrasp.sim.scene_file import parse_scene
    from saygrasp.sim.world import World

    def render(scene_yaml: str, settle_s: float = 0.3):
        with World.from_scene(parse_scene(scene_yaml), library, settle_s=settle_s) as world:
            frame = world.render_rgbd()
            ids, id2 = ground_truth.segmentation(world)
        return frame, {name: ids == label for label, name in id2.items()}

    return render


def _reference_numerics() -> bool:
    """Whether CTranslate2 computes here as where the recordings' readings were measured: on a
    genuine Intel CPU, with MKL (its default there; ``CT2_USE_MKL=0`` turns it off)."""
    if os.environ.get("CT2_USE_MKL", "").strip().lower() in ("0", "false", "off", "no"):
        return False
    try:
        return "GenuineIntel" in Path("/proc/cpuinfo").read_text(errors="replace")
    except OSError:
        return False


def pytest_collection_modifyitems(config, items):
    # Where Whisper base chooses between two sound-alikes, the margin can be smaller than the
    # difference between MKL's and oneDNN's int8 rounding: on an AMD EPYC (oneDNN) the en-joe
    # recording of "pick up the sponge behind the bowl" is read "ball", on Intel (MKL) "bowl"
    # (docs/benchmarks.md, speech, session 9). MKL forced on that AMD CPU reads other commands
    # otherwise again (AVX2, not Intel's AVX-512), so no setting reproduces the measurements
    # elsewhere. Tests pinned to such a reading run on Intel CPUs only; everything else runs everywhere.
    if _reference_numerics():
        return
    skip = pytest.mark.skip(reason="expects a reading measured with CTranslate2 on an Intel CPU (MKL); "
                                   "this CPU's int8 rounding reads the recording otherwise")
    for item in items:
        if item.get_closest_marker("intel_numerics") is not None:
            item.add_marker(skip)
