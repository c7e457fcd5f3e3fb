"""benchmarks/bench_session.py's arguments and result table (the timing itself is the benchmark's, not a test's)."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import pytest

BENCH = Path(__file__).resolve().parents[1] / "benchmarks" / "bench_session.py"


@pytest.fixture(scope="module")
def bench():
    spec = importlib.util.spec_from_file_location("bench_session", BENCH)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # its dataclass looks its module up by name
    spec.loader.exec_module(module)
    yield module
    sys.modules.pop(spec.name, None)


def test_defaults_and_raised_repetitions(bench):
    args = bench.parse_args([])
    assert (args.warm, args.runs, args.turns, args.skip_cold) == (10, 2, 200, False)
    assert args.scene == bench.DEMO_SCENE and args.scene.is_file()
    args = bench.parse_args(["--turns", "500", "--warm", "30", "--runs", "5", "--skip-cold"])
    assert (args.warm, args.runs, args.turns, args.skip_cold) == (30, 5, 500, True)


@pytest.mark.parametrize("flag", ["--turns", "--warm", "--runs"])
def test_a_count_below_one_is_refused(bench, flag):
    with pytest.raises(SystemExit):
        bench.parse_args([flag, "0"])


def test_table_rows_say_pass_fail_or_info(bench):
    rows = [bench.Row("typed", 0.41234, "s", 0.5, "3/3 planned"), bench.Row("spoken", 1.25, "s", 1.0),
            bench.Row("growth", 12.34, "%", 10.0), bench.Row("set-up", 9.0, "s")]
    lines = bench.format_table(rows).splitlines()
    assert lines[0].startswith("| measure | value | target | verdict |") and len(lines) == 2 + len(rows)
    assert lines[2] == "| typed | 0.412 s | <= 0.5 s | pass | 3/3 planned |"
    assert "| 1.250 s | <= 1 s | FAIL |" in lines[3]
    assert "| 12.3 % | <= 10 % | FAIL |" in lines[4]
    assert "| 9.000 s |  | info |" in lines[5]


def test_a_value_on_its_target_passes(bench):
    assert bench.Row("cold", 20.0, "s", 20.0).verdict == "pass"
    assert bench.Row("cold", 20.001, "s", 20.0).verdict == "FAIL"


def test_commands_name_objects_of_the_demo_scene(bench):
    # The warm turns must each single out one object, or they are asked back and time nothing.
    import yaml

    scene = yaml.safe_load(bench.DEMO_SCENE.read_text())
    colours_names = {(o.get("colour"), o["name"]) for o in scene["objects"]}
    words = {w for c, n in colours_names for w in (c, n.replace("toy_", ""))}
    for command in bench.COMMANDS:
        assert set(command.split()[3:]) - {"left", "of", "the"} <= words, command
