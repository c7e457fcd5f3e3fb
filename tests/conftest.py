"""Shared fixtures, loaded once per test session: the built-in object library (read-only), the
default Whisper recogniser (tests that need other settings build their own), and a renderer of
scene files into a camera frame with each instance's true mask. Tests that need Whisper are marked
slow here; the speech tests on recordings count readings (tests/speech_accuracy.py), so none depends
on one CPU's rounding and none is skipped for it."""

from __future__ import annotations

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


@pytest.hookimpl(tryfirst=True)  # before -m deselects by marker
def pytest_collection_modifyitems(config, items):
    # Loading Whisper and decoding with it costs seconds per test: every test that needs the model
    # (the session ``recognizer``, directly or through another fixture) is slow, so the fast subset
    # (``pytest -m "not slow"``) never loads it. Its speech tests are the model-free ones.
    for item in items:
        if "recognizer" in getattr(item, "fixturenames", ()):
            item.add_marker(pytest.mark.slow)
