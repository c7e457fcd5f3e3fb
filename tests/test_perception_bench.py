"""A small fixed-seed run of benchmarks/bench_perception.py with asserted thresholds.

Six seeded scenes (packed, pile, occluded; commands with colours, relations,
ordinals and superlatives generated from the ground truth), plus the generic
Open3D baseline on the same instances.
"""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import pytest

BENCH = Path(__file__).resolve().parents[1] / "benchmarks" / "bench_perception.py"


@pytest.fixture(scope="module")
def summary():
    spec = importlib.util.spec_from_file_location("bench_perception", BENCH)
    mod = importlib.util.module_from_spec(spec)
    sys.modules["bench_perception"] = mod  # dataclasses look their module up here
    spec.loader.exec_module(mod)
    return mod.run(n_scenes=6, seed=7, baseline=True, progress=False)


@pytest.mark.slow  # the summary fixture runs six benchmark scenes
def test_small_benchmark_instances(summary):
    assert summary["n"] == 6
    # At most one of six targets missed (the full run's numbers are in docs/benchmarks.md).
    assert summary["right_instance_pct"] >= 80.0, summary["failures"]
    assert summary["s_aoi_pct"] >= 80.0, summary["failures"]


@pytest.mark.slow
def test_small_benchmark_pose_accuracy(summary):
    assert summary["median_ecpe_cm"] <= 0.4
    assert summary["median_re_deg"] <= 3.0
    # The comparison with the generic Open3D pipeline needs more than six scenes (on easy
    # scenes with its oracle cluster both are within a fraction of a millimetre); it is
    # made by the full benchmark. Here: the baseline ran on the same instances.
    assert summary["baseline_median_time_s"] > 0


@pytest.fixture(scope="module")
def bench():
    spec = importlib.util.spec_from_file_location("bench_perception", BENCH)
    mod = importlib.util.module_from_spec(spec)
    sys.modules["bench_perception"] = mod
    spec.loader.exec_module(mod)
    return mod


@pytest.mark.parametrize("seed,layout,prefer", [
    # "the can behind the blue toy figure": the right can is 20 cm behind it (eq. 6's Gaussian
    # gave 0.27) and lost to a can not behind it at all until the context became relative.
    pytest.param(909003241, "occluded", "relation", marks=pytest.mark.slow),  # ~8 s; the pile case stays fast
    # "the second remote from the left": a white and a grey remote side by side were one proposal.
    (873242270, "pile", "ordinal"),
])
def test_former_misses(bench, seed, layout, prefer):
    from saygrasp.core.spatial import SpeakerFrame
    from saygrasp.objects.library import ObjectLibrary
    from saygrasp.perception import templates_for

    library = ObjectLibrary.builtin()
    case = bench.run_case(library, templates_for(library), SpeakerFrame(), seed, layout, prefer, baseline=False)
    assert case is not None and case.kind == prefer
    assert case.right, case.notes
    assert case.iou > 0.8
