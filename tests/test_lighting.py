"""Lighting drawn per episode (sim/lighting.py) and the suites that use it."""

from __future__ import annotations

import numpy as np

from saygrasp.eval.suites import _scene, load_suite
from saygrasp.sim.lighting import varied_lights
from saygrasp.sim.scene import Scene


def test_varied_lights_stay_a_lit_room_and_follow_the_seed():
    for seed in range(50):
        lights = varied_lights(np.random.default_rng(seed))
        scene = Scene.model_validate({"robot": {"name": "panda"}, "lights": lights})  # valid scene lights
        assert sum(light.diffuse + light.ambient for light in scene.lights) <= 0.95  # never over-exposed
        for light in scene.lights:
            assert light.direction[2] < -0.4  # shines down onto the table, from 25 degrees up or more
    assert varied_lights(np.random.default_rng(3)) == varied_lights(np.random.default_rng(3))
    assert varied_lights(np.random.default_rng(3)) != varied_lights(np.random.default_rng(4))


def test_a_varied_suite_draws_each_episodes_lights_and_a_fixed_one_keeps_the_defaults():
    fixed = _scene("panda", [], None, None, "fixed", 7)
    assert "lights" not in fixed
    a, b = _scene("panda", [], None, "d435", "varied", 7), _scene("panda", [], None, "d435", "varied", 8)
    assert a["lights"] == _scene("panda", [], None, "d435", "varied", 7)["lights"] and a["lights"] != b["lights"]
    assert load_suite("unseen_mesh_packed")[0].lighting == "varied"
    assert load_suite("clutter_packed")[0].lighting == "varied" and load_suite("wsgs_table")[0].lighting == "fixed"
