"""Training data for the learned grasp-quality model (``saygrasp.grasp.learned``).

For each of ``--objects`` procedural objects (``eval.grasp_cases``: a random shape, sometimes a
neighbour, seen by the camera, posed and shaped from the view by perception on a generic command,
grasps planned on that pose): the plan's candidates, a sample of the checked-and-rejected ones
and perturbed copies of the candidates (shifted up to 2 cm, turned up to 30 degrees about the
approach and tilted up to 15) are each tried with the floating hand (``sim.grasp_trial``); saved
per grasp: the features (``grasp.features``), the label (lifted or not), the object, where it
came from and its analytic score. Seeded: ``--seed S`` and object ``i`` draw from
``default_rng([S, i])``.

    python scripts/grasp_data.py --seed 1 --objects 150 --out data/grasp_quality/seed1.npz
"""

from __future__ import annotations

import argparse
import shlex
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from saygrasp.core.transforms import rotvec_to_matrix
from saygrasp.eval.grasp_cases import make_case
from saygrasp.grasp.features import grasp_features
from saygrasp.grasp.options import GraspOptions
from saygrasp.objects.library import ObjectLibrary

OPTIONS = GraspOptions(enough=40, max_returned=40, quality="analytic")  # as the shipped data was made
N_REJECTED = 15
N_PERTURBED = 25
SOURCES = ("candidate", "rejected", "perturbed")


def perturb(T: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """``T`` shifted up to 2 cm, turned about its approach up to 30 degrees and tilted up to 15."""
    R = T[:3, :3] @ rotvec_to_matrix([0.0, 0.0, rng.uniform(-1, 1) * np.radians(30)])
    tilt = rng.normal(size=2)
    tilt *= rng.uniform(0, np.radians(15)) / max(np.linalg.norm(tilt), 1e-9)
    R = R @ rotvec_to_matrix([tilt[0], tilt[1], 0.0])
    out = np.eye(4)
    out[:3, :3] = R
    out[:3, 3] = T[:3, 3] + rng.uniform(-0.02, 0.02, 3)
    return out


def object_rows(i: int, seed: int, folder: Path, library: ObjectLibrary) -> dict[str, np.ndarray] | str:
    rng = np.random.default_rng([seed, i])
    case = make_case(rng, folder, library, OPTIONS)
    if case.plan is None:
        return case.error
    cands = case.plan.candidates
    T = [g.T_world_tcp for g in cands]
    opening = [g.opening for g in cands]
    source = [0] * len(cands)
    score = [g.score for g in cands]
    rank = list(range(len(cands)))
    rejected = case.plan.rejected
    for k in rng.permutation(len(rejected))[:N_REJECTED]:
        g, _ = rejected[k]
        T.append(g.T_world_tcp), opening.append(g.opening), source.append(1), score.append(0.0), rank.append(-1)
    for _ in range(N_PERTURBED):
        g = cands[int(rng.integers(len(cands)))]
        T.append(perturb(g.T_world_tcp, rng))
        opening.append(float(np.clip(g.opening + rng.uniform(-0.01, 0.01), 0.01, 0.08)))
        source.append(2), score.append(0.0), rank.append(-1)
    label = [case.trial.trial(t, o).success for t, o in zip(T, opening)]
    r = case.perception
    grid, scalars = grasp_features(np.array(T), np.array(opening), r.scene_points_world, r.table.height)
    n = len(T)
    return {"grid": grid.astype(np.float16), "scalars": scalars, "label": np.array(label, dtype=np.uint8),
            "object": np.full(n, i, dtype=np.int32), "source": np.array(source, dtype=np.uint8),
            "score": np.array(score, dtype=np.float32), "rank": np.array(rank, dtype=np.int32),
            "kind": np.array([case.kind] * n), "T": np.array(T, dtype=np.float32),
            "opening": np.array(opening, dtype=np.float32), "table_height": np.full(n, r.table.height, dtype=np.float32),
            # The observed points, once per object, to compute other features without simulating again.
            "points": r.scene_points_world.astype(np.float32), "points_object": np.full(len(r.scene_points_world), i,
                                                                                         dtype=np.int32)}


def save(out: str, seed: int, rows: list[dict[str, np.ndarray]]) -> dict[str, np.ndarray]:
    """All rows so far to ``out`` (written every 10 objects: a long run can be stopped)."""
    data = {k: np.concatenate([r[k] for r in rows]) for k in rows[0]}
    Path(out).parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(out).with_suffix(".part.npz")
    np.savez_compressed(tmp, seed=seed, command="python " + " ".join(shlex.quote(a) for a in sys.argv), **data)
    tmp.replace(out)
    return data


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seed", type=int, required=True)
    ap.add_argument("--objects", type=int, default=100)
    ap.add_argument("--first", type=int, default=0, help="index of the first object (to split a run)")
    ap.add_argument("--out", required=True)
    args = ap.parse_args()
    library = ObjectLibrary.builtin()
    rows: list[dict[str, np.ndarray]] = []
    skipped: dict[str, int] = {}
    t0 = time.perf_counter()
    with tempfile.TemporaryDirectory() as tmp:
        for i in range(args.first, args.first + args.objects):
            got = object_rows(i, args.seed, Path(tmp), library)
            if isinstance(got, str):
                key = got.split(":")[0]
                skipped[key] = skipped.get(key, 0) + 1
                continue
            rows.append(got)
            if len(rows) % 10 == 0:
                save(args.out, args.seed, rows)
                n = sum(len(r["label"]) for r in rows)
                pos = sum(int(r["label"].sum()) for r in rows)
                print(f"{i + 1 - args.first}/{args.objects} objects, {n} grasps, {pos / n:.1%} lifted, "
                      f"{time.perf_counter() - t0:.0f} s", flush=True)
    data = save(args.out, args.seed, rows)
    lab, src = data["label"], data["source"]
    print(f"{len(rows)} objects ({skipped} skipped), {len(lab)} grasps, {lab.mean():.1%} lifted; "
          + ", ".join(f"{s} {lab[src == k].mean():.1%} of {int((src == k).sum())}" for k, s in enumerate(SOURCES))
          + f"; {time.perf_counter() - t0:.0f} s -> {args.out}")


if __name__ == "__main__":
    main()
