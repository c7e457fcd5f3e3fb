"""How well the recognised library model registers to an object, when it is that object and when
the library lacks the object (a look-alike): the evidence for ``perception.decide.NO_MODEL_BELOW``.

    python scripts/no_model_threshold.py [--seeds 0:40] [--hide 2]

Seeded packed scenes of 5 built-in objects; ``--hide`` of them are left out of the pipeline's
library. Each proposal that covers one object (>= 80 % of its pixels) is registered to the library
object recognition names for it (as perception does for "the blue thing"), and the score is kept
under "right model" (the object is that one) or "look-alike" (the library lacks the object).
"""

from __future__ import annotations

import argparse

import numpy as np

from saygrasp.eval.suites import _scene
from saygrasp.objects.library import ObjectLibrary
from saygrasp.perception.look import look
from saygrasp.perception.matching import match
from saygrasp.perception.pose import estimate_pose
from saygrasp.perception.decide import NO_MODEL_BELOW
from saygrasp.language import parse
from saygrasp.core.spatial import SpeakerFrame
from saygrasp.sim import ground_truth as gt
from saygrasp.sim.scene import Scene
from saygrasp.sim.world import World

POOL = ["apple", "banana", "orange", "lemon", "mug", "cup", "bottle", "can", "marker", "cereal_box", "toy_block",
        "sponge", "ball", "phone", "remote", "soda_bottle", "bowl", "spoon", "toy_figure"]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", default="0:40")
    ap.add_argument("--hide", type=int, default=2)
    args = ap.parse_args()
    lo, hi = (int(x) for x in args.seeds.split(":"))
    full = ObjectLibrary.builtin()
    scores: dict[str, list[float]] = {"right model": [], "look-alike": []}
    for seed in range(lo, hi):
        rng = np.random.default_rng(seed)
        names = [POOL[i] for i in rng.choice(len(POOL), 5, replace=False)]
        hidden = set(names[: args.hide])
        lib = full.without(hidden)
        objects = [{"name": n, "instance": f"obj{i}"} for i, n in enumerate(names)]
        world = World.from_scene(Scene.model_validate(_scene("panda", objects, {"layout": "packed", "seed": seed})),
                                 full, seed=seed)
        try:
            ids, id_name = gt.segmentation(world)
            frame = world.render_rgbd()
            scene = look(frame, lib)
            seg = scene.segmentation(())
            m = match(seg.proposals, scene.bank, parse("pick up the thing", lib), SpeakerFrame(), rng,
                      scene.camera_world, scene.table.normal, observed=seg.observed, shape_colour=(seg.geo, seg.colp))
            for i, (p, v) in enumerate(zip(seg.proposals, m.verdicts)):
                hit = ids[p.mask]
                hit = hit[hit > 0]
                if len(hit) < 100 or v.best_object == "unknown":
                    continue
                k = int(np.bincount(hit).argmax())
                if (hit == k).mean() < 0.8 or not id_name[k].startswith("obj"):
                    continue
                truth = names[int(id_name[k][3:])]
                if truth not in hidden and truth != v.best_object:
                    continue  # a library object recognised as another: neither case
                est = estimate_pose(p, scene.bank[v.best_object], scene.table, scene.frame,
                                    scene.cloud.points_cam[..., 2], np.random.default_rng(i))
                scores["look-alike" if truth in hidden else "right model"].append(est.score)
        finally:
            world.close()
    for kind, s in scores.items():
        s = np.array(s)
        below = float((s < NO_MODEL_BELOW).mean()) if len(s) else float("nan")
        print(f"{kind:12s} n={len(s):3d} median {np.median(s):.2f} [10 %: {np.percentile(s, 10):.2f}, "
              f"90 %: {np.percentile(s, 90):.2f}] below {NO_MODEL_BELOW}: {100 * below:.1f} %")


if __name__ == "__main__":
    main()
