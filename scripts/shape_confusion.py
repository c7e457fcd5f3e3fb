"""How often perception.shape names a seen object's shape as a person would, on the built-in objects.

    python scripts/shape_confusion.py [--layout packed|pile] [--seeds 0:60] [--json OUT]

Renders seeded 5-object scenes, segments them as the pipeline does (perception.look, no command),
takes each proposal that covers one object (>= 80 % of its pixels, >= 150 pixels) and compares its
``best_shape`` with ``PERSON_SAYS`` below: what a person calls the object's shape (bowl and remote
are left out: people disagree). The thresholds in perception/shape.py were set by hand on packed
seeds 0-59; packed seeds 1000-1059 and pile layouts are the check they never saw.
"""

from __future__ import annotations

import argparse
import collections
import json

import numpy as np

from saygrasp.eval.suites import _scene
from saygrasp.objects.library import ObjectLibrary
from saygrasp.perception.look import look
from saygrasp.perception.shape import best_shape
from saygrasp.sim import ground_truth as gt
from saygrasp.sim.scene import Scene
from saygrasp.sim.world import World

PERSON_SAYS = dict(apple="sphere", ball="sphere", orange="sphere", lemon="sphere", banana="irregular",
                   toy_figure="irregular", spoon="irregular", mug="cylinder", bottle="cylinder", can="cylinder",
                   cup="cylinder", soda_bottle="cylinder", marker="cylinder", cereal_box="box", toy_block="box",
                   wide_box="box", sponge="box", book="flat", phone="flat", plate="flat")
POOL = [*PERSON_SAYS, "bowl", "remote"]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--layout", default="packed", choices=["packed", "pile"])
    ap.add_argument("--seeds", default="0:60", help="first:end (end excluded)")
    ap.add_argument("--json", default=None, help="write the per-object counts here")
    args = ap.parse_args()
    lo, hi = (int(x) for x in args.seeds.split(":"))
    library = ObjectLibrary.builtin()
    said: dict[str, collections.Counter] = collections.defaultdict(collections.Counter)
    for seed in range(lo, hi):
        rng = np.random.default_rng(seed)
        names = [POOL[i] for i in rng.choice(len(POOL), 5, replace=False)]
        objects = [{"name": n, "instance": f"obj{i}"} for i, n in enumerate(names)]
        world = World.from_scene(Scene.model_validate(_scene("panda", objects, {"layout": args.layout, "seed": seed})),
                                 library, seed=seed)
        try:
            ids, id_name = gt.segmentation(world)
            seg = look(world.render_rgbd(), library).segmentation(())
            for p, obs in zip(seg.proposals, seg.observed):
                hit = ids[p.mask]
                hit = hit[hit > 0]
                if len(hit) < 150 or obs.shape is None:
                    continue
                k = int(np.bincount(hit).argmax())
                if (hit == k).mean() < 0.8 or not id_name[k].startswith("obj"):
                    continue
                said[names[int(id_name[k][3:])]][best_shape(obs.shape)] += 1
        finally:
            world.close()
    right = total = 0
    for name in sorted(said):
        counts = said[name]
        truth = PERSON_SAYS.get(name)
        n = sum(counts.values())
        if truth is not None:
            right, total = right + counts[truth], total + n
        print(f"{name:12s} says {truth or '-':9s} seen {n:3d}: " + ", ".join(f"{k} {v}" for k, v in counts.most_common()))
    print(f"{args.layout} seeds {args.seeds}: named as a person would {right}/{total} = {100 * right / max(total, 1):.1f} %")
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"layout": args.layout, "seeds": args.seeds, "right": right, "total": total,
                       "counts": {k: dict(v) for k, v in said.items()}}, f, indent=1)


if __name__ == "__main__":
    main()
