"""Every script in examples/ runs as a user would run it (a subprocess, the installed package), and
what it prints means something: the parsed target, a transcript that parses, the chosen object,
grasps, a dry-run plan."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def run_example(name: str, *args: str, timeout: float = 600) -> subprocess.CompletedProcess[str]:
    env = dict(os.environ, OMP_NUM_THREADS="1", HF_HUB_OFFLINE="1", TRANSFORMERS_OFFLINE="1")
    return subprocess.run([sys.executable, str(EXAMPLES / name), *args], capture_output=True, text=True,
                          timeout=timeout, env=env, check=False)


def test_every_example_is_tested_and_documented():
    scripts = sorted(p.name for p in EXAMPLES.glob("*.py"))
    assert scripts == ["parse_command.py", "perceive_frame.py", "plan_grasp.py", "run_on_frame.py",
                       "transcribe_file.py"]
    for name in scripts:
        text = (EXAMPLES / name).read_text()
        assert text.startswith('"""') and f"python examples/{name}" in text, name
        assert len(text.splitlines()) < 60, name


def test_parse_command_prints_the_command_as_json():
    done = run_example("parse_command.py", "put the green apple on the plate")
    assert done.returncode == 0, done.stderr
    command = json.loads(done.stdout)
    assert command["action"] == "place" and command["target"]["head"] == "apple"
    assert command["target"]["colours"] == ["green"]
    assert command["destination"]["kind"] == "on" and command["destination"]["reference"]["head"] == "plate"


@pytest.mark.slow  # the refusal's closest-name search loads MiniLM in the subprocess (~8 s)
def test_parse_command_says_why_it_will_not_guess():
    done = run_example("parse_command.py", "pick up the teapot")
    assert done.returncode == 1 and "rejected" in done.stderr and "teapot" in done.stderr


@pytest.mark.slow  # a subprocess that renders and perceives (~8 s)
def test_perceive_frame_chooses_the_apple_left_of_the_mug():
    done = run_example("perceive_frame.py", "pick up the red apple left of the mug")
    assert done.returncode == 0, done.stderr
    assert "chosen object: apple" in done.stdout
    # The demo scene's left apple stands at y = -0.15 (the speaker's left); the right one at +0.16.
    y = float(re.search(r"pose: apple at \([-\d.]+, ([-\d.]+),", done.stdout).group(1))
    assert abs(y - -0.15) < 0.02, done.stdout


@pytest.mark.slow  # a subprocess that renders, perceives and plans (~8 s)
def test_plan_grasp_finds_grasps_for_the_can():
    done = run_example("plan_grasp.py", "grab the blue can")
    assert done.returncode == 0, done.stderr
    count = int(re.search(r"^(\d+) grasps for the can", done.stdout, re.M).group(1))
    assert count > 0 and len(re.findall(r"^  \w+: score ", done.stdout, re.M)) == min(count, 3)


@pytest.mark.slow
def test_transcribe_file_hears_the_demo_command():
    done = run_example("transcribe_file.py")
    assert done.returncode == 0, done.stderr
    assert "status ok" in done.stdout
    command = json.loads(done.stdout[done.stdout.index("{"):])
    assert command["status"] == "ok" and command["target"]["head"] == "apple"
    assert command["relation"]["kind"] == "left_of" and command["relation"]["reference"]["head"] == "mug"


@pytest.mark.slow
def test_run_on_frame_plans_without_moving(tmp_path):
    done = run_example("run_on_frame.py", str(tmp_path), "grab the blue can")
    assert done.returncode == 0, done.stderr
    assert done.stdout.startswith("planned at execution")
    assert {"rgb.png", "depth.npy", "camera.json"} <= {p.name for p in (tmp_path / "frame").iterdir()}
    commands = json.loads((tmp_path / "run" / "commands.json").read_text())
    names = [c["command"] for c in commands]
    # The fingers open before the transit, or during it (where the plan checked every finger gap on the
    # way) and are waited for before the approach.
    assert names[:2] == ["open_gripper", "move_joints"] or names[:3] == ["start_opening", "move_joints",
                                                                         "open_gripper"]
    assert any(c["command"] == "close_gripper" for c in commands)
    record = json.loads((tmp_path / "run" / "result.json").read_text())
    assert record["status"] == "planned" and not record["motion"]["moved"]
