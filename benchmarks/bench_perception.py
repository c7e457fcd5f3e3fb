"""Perception benchmark: seeded cluttered scenes, commands from the ground truth, WSGS metrics.

    python benchmarks/bench_perception.py --scenes 100

Each scene holds 4-8 library objects (packed, pile or occluded layout), with
several instances of the same kind in different colours so that colour words,
relations, ordinals and superlatives are needed to name the target. For each
scene one command is generated from the ground truth that names the target
uniquely; perception gets only the RGB-D view, the command and the library.

In the same run the generic Open3D pipeline (RANSAC plane removal, DBSCAN
clusters, FPFH + RANSAC + point-to-plane ICP, no table prior; given the
cluster that overlaps the true target most, so its instance choice is an
oracle) registers the target model on the same instances as the baseline.
"""

from __future__ import annotations

import argparse
import json
import logging
import os
import sys
import time
from dataclasses import dataclass, field

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("MUJOCO_GL", "egl")

import numpy as np  # noqa: E402
from tqdm import tqdm  # noqa: E402

from saygrasp.core.transforms import apply, invert  # noqa: E402
from saygrasp.eval.perception_metrics import add_s, centre_error_cm, mask_iou, rotation_error_deg, s_aoi  # noqa: E402
from saygrasp.core.command import Command, NounPhrase, Relation, Selector  # noqa: E402

log = logging.getLogger("bench_perception")
LAYOUTS = ("packed", "pile", "occluded")
MARGIN_M = 0.035  # ground-truth ordering gaps below this make a command unfair; skip it


@dataclass
class Case:
    seed: int
    layout: str
    text: str
    kind: str
    target: str
    occluded: bool
    visible_fraction: float
    status: str = ""
    right: bool = False
    iou: float = 0.0
    ecpe_cm: float = float("nan")
    re_deg: float = float("nan")
    adds_mm: float = float("nan")
    time_s: float = float("nan")
    cpu_s: float = float("nan")
    base_cpu_s: float = float("nan")
    base_iou: float = 0.0
    base_ecpe_cm: float = float("nan")
    base_re_deg: float = float("nan")
    base_adds_mm: float = float("nan")
    base_time_s: float = float("nan")
    ours_pose_s: float = float("nan")
    prefer: str = ""  # the command form asked for (with seed and layout it rebuilds the case: --replay)
    notes: dict = field(default_factory=dict)


# ---------------------------------------------------------------- scenes


def make_scene(library, rng: np.random.Generator, layout: str):
    """A scene spec with 4-8 objects: 2-3 kinds repeated in different colours plus fillers."""
    from saygrasp.sim.scene import ObjectSpec, PlacementSpec, Scene

    # Objects up to 25 cm (the cereal box, 27 cm tall, crowds the 30 cm wide region).
    names = [n for n in library.names() if max(library.get(n).extents or (0.0,)) < 0.25]
    n_obj = int(rng.integers(4, 9))
    kinds = list(rng.choice(names, size=min(len(names), int(rng.integers(1, 3))), replace=False))
    objs: list[tuple[str, str | None]] = []
    for k in kinds:
        cols = list(library.get(k).colours) or [None]
        reps = int(rng.integers(2, 4))
        picked = list(rng.choice(cols, size=min(reps, len(cols)), replace=False)) if cols[0] else [None] * reps
        while len(picked) < reps:
            picked.append(cols[int(rng.integers(len(cols)))])
        objs += [(k, c) for c in picked]
    while len(objs) < n_obj:
        k = str(rng.choice(names))
        cols = list(library.get(k).colours)
        objs.append((k, str(rng.choice(cols)) if cols else None))
    objs = objs[:n_obj]
    counts: dict[str, int] = {}
    specs = []
    for k, c in objs:
        i = counts.get(k, 0)
        counts[k] = i + 1
        specs.append(ObjectSpec(name=k, colour=c, instance=f"{k}_{i}"))
    target = specs[int(rng.integers(len(specs)))].instance if layout == "occluded" else None
    region = (0.35, -0.25, 0.65, 0.25) if layout != "pile" else (0.4, -0.15, 0.6, 0.15)
    placement = PlacementSpec(layout=layout, seed=int(rng.integers(1 << 30)), region=region, target=target)
    return Scene(objects=specs, placement=placement)


# ---------------------------------------------------------------- commands from ground truth


def _np(name: str, colour: str | None = None) -> NounPhrase:
    return NounPhrase(head=name.replace("_", " "), colours=(colour,) if colour else (), object_names=(name,), grounding_scores=(1.0,), words=f"{colour + ' ' if colour else ''}{name.replace('_', ' ')}")


def make_command(info: dict, rng: np.random.Generator, speaker, prefer: str | None = None) -> tuple[Command, str, str] | None:
    """A command that names ``info``'s target uniquely from the truth, or None when no fair one exists.

    info: {instance: dict(name, colour, centre(3), visible, volume)}; picks a target and a form.
    """
    visible = {k: v for k, v in info.items() if v["visible"] >= 0.25}
    if not visible:
        return None
    forms = ["colour", "relation", "ordinal", "superlative", "plain"]
    if prefer:
        forms.remove(prefer)
        forms.insert(0, prefer)
    insts = list(visible)
    rng.shuffle(insts)
    for form in forms:
        for t in insts:
            v = info[t]
            same = [k for k, o in info.items() if o["name"] == v["name"]]
            same_col = [k for k in same if info[k]["colour"] == v["colour"]]
            c = v["colour"]
            if form == "plain" and len(same) == 1:
                return Command("pick", _np(v["name"]), text=f"pick up the {v['name']}"), form, t
            if form == "colour" and c and len(same) > 1 and len(same_col) == 1:
                return Command("pick", _np(v["name"], c), text=f"pick up the {c} {v['name']}"), form, t
            if form == "ordinal" and len(same) >= 2:
                for direction in ("left", "right"):
                    key = np.array([speaker.leftness(info[k]["centre"][None])[0] for k in same])
                    if direction == "right":
                        key = -key
                    order = np.argsort(-key)
                    ks = key[order]
                    if np.min(-np.diff(ks)) < MARGIN_M:
                        continue
                    idx = [same[i] for i in order].index(t) + 1
                    word = {1: "first", 2: "second", 3: "third", 4: "fourth"}[idx]
                    sel = Selector("ordinal", index=idx, direction=direction, words=f"{word} from the {direction}")
                    return Command("pick", _np(v["name"]), selector=sel, text=f"pick up the {word} {v['name']} from the {direction}"), form, t
            if form == "superlative" and len(same) >= 2:
                props = ["leftmost", "rightmost", "frontmost", "backmost"]
                rng.shuffle(props)
                for prop in props:
                    key = {
                        "leftmost": lambda p: speaker.leftness(p[None])[0],
                        "rightmost": lambda p: -speaker.leftness(p[None])[0],
                        "frontmost": lambda p: speaker.frontness(p[None])[0],
                        "backmost": lambda p: -speaker.frontness(p[None])[0],
                    }[prop]
                    vals = sorted(((key(info[k]["centre"]), k) for k in same), reverse=True)
                    if vals[0][1] == t and vals[0][0] - vals[1][0] >= MARGIN_M:
                        sel = Selector("superlative", superlative=prop, words=prop)
                        return Command("pick", _np(v["name"]), selector=sel, text=f"pick up the {prop} {v['name']}"), form, t
            if form == "relation" and len(same) >= 2:
                for ref, ro in info.items():
                    if ro["name"] == v["name"] or ro["visible"] < 0.25:
                        continue
                    ref_same = [k for k, o in info.items() if o["name"] == ro["name"]]
                    ref_col = ro["colour"] if len(ref_same) > 1 else None
                    if ref_col and len([k for k in ref_same if info[k]["colour"] == ref_col]) > 1:
                        continue
                    for kind in ("left_of", "right_of", "in_front_of", "behind"):
                        def holds(k: str) -> float:
                            p, q = info[k]["centre"], ro["centre"]
                            if kind in ("left_of", "right_of"):
                                d = speaker.leftness(p[None])[0] - speaker.leftness(q[None])[0]
                                return d if kind == "left_of" else -d
                            d = speaker.frontness(p[None])[0] - speaker.frontness(q[None])[0]
                            return d if kind == "in_front_of" else -d
                        ok = [k for k in same if holds(k) > 0.0]
                        if ok == [t] and holds(t) > MARGIN_M and all(holds(k) < -0.01 for k in same if k != t):
                            rel = Relation(kind, _np(ro["name"], ref_col), words=f"{kind.replace('_', ' ')} the {ref_col + ' ' if ref_col else ''}{ro['name']}")
                            return Command("pick", _np(v["name"]), relation=rel, text=f"pick up the {v['name']} {rel.words}"), form, t
    return None


# ---------------------------------------------------------------- the generic Open3D baseline


def open3d():
    """Open3D, for the baseline only: the optional ``baselines`` extra, so it is imported on first use."""
    try:
        import open3d as o3d  # deferred: an optional extra that only the baseline needs
    except ImportError as err:
        raise SystemExit(f"the Open3D baseline needs the optional 'baselines' extra ({err}): "
                         "pip install -e '.[baselines]' (scripts/setup.sh installs it), "
                         "or run without the baseline: --no-baseline") from None
    return o3d


def baseline_pose(frame, gt_mask, model_mesh, rng):
    """Generic Open3D pipeline: plane removal, DBSCAN, FPFH + RANSAC + ICP (observed -> model, inverted).

    Returns (T_world_obj, chosen cluster mask, seconds) or (None, mask, seconds).
    """
    o3d = open3d()
    t0 = time.perf_counter()
    depth = np.asarray(frame.depth, dtype=float)
    K = frame.intrinsics
    valid = np.isfinite(depth) & (depth > 0.05) & (depth < 5.0)
    v, u = np.nonzero(valid)
    z = depth[valid]
    pc = np.stack([(u - K.cx) / K.fx * z, (v - K.cy) / K.fy * z, z], axis=1)
    pw = apply(frame.T_world_cam, pc)
    pcd = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(pw))
    _, inl = pcd.segment_plane(distance_threshold=0.005, ransac_n=3, num_iterations=200)
    keep = np.ones(len(pw), bool)
    keep[np.asarray(inl)] = False
    rest = pcd.select_by_index(np.flatnonzero(keep))
    labels = np.asarray(rest.cluster_dbscan(eps=0.01, min_points=10))
    idx_rest = np.flatnonzero(keep)
    # Oracle instance choice: the cluster overlapping the true target most.
    tgt = gt_mask[v[idx_rest], u[idx_rest]]
    if labels.max() < 0 or not tgt.any():
        return None, np.zeros_like(gt_mask), time.perf_counter() - t0
    counts = np.bincount(labels[tgt & (labels >= 0)], minlength=labels.max() + 1)
    best = int(np.argmax(counts))
    sel = idx_rest[labels == best]
    mask = np.zeros_like(gt_mask)
    mask[v[sel], u[sel]] = True
    obs = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(pw[sel]))
    voxel = 0.004
    model = model_mesh.sample(3000)
    mdl = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(np.asarray(model)))
    src, dst = obs.voxel_down_sample(voxel), mdl.voxel_down_sample(voxel)
    for p in (src, dst):
        p.estimate_normals(o3d.geometry.KDTreeSearchParamHybrid(radius=2.5 * voxel, max_nn=30))
    fs = o3d.pipelines.registration.compute_fpfh_feature(src, o3d.geometry.KDTreeSearchParamHybrid(radius=5 * voxel, max_nn=100))
    fd = o3d.pipelines.registration.compute_fpfh_feature(dst, o3d.geometry.KDTreeSearchParamHybrid(radius=5 * voxel, max_nn=100))
    res = o3d.pipelines.registration.registration_ransac_based_on_feature_matching(
        src, dst, fs, fd, True, 1.5 * voxel,
        o3d.pipelines.registration.TransformationEstimationPointToPoint(False), 3,
        [o3d.pipelines.registration.CorrespondenceCheckerBasedOnEdgeLength(0.9), o3d.pipelines.registration.CorrespondenceCheckerBasedOnDistance(1.5 * voxel)],
        o3d.pipelines.registration.RANSACConvergenceCriteria(20000, 0.999),
    )
    icp = o3d.pipelines.registration.registration_icp(
        src, dst, 2 * voxel, res.transformation, o3d.pipelines.registration.TransformationEstimationPointToPlane()
    )
    T_obj_world = np.asarray(icp.transformation)  # observed (world) -> model frame
    return invert(T_obj_world), mask, time.perf_counter() - t0


# ---------------------------------------------------------------- the run


def run_case(library, bank, speaker, scene_seed: int, layout: str, prefer: str, baseline: bool = True,
             explain: bool = False, image_path: str | None = None) -> Case | None:
    """Build one seeded scene, command it, run perception (and the baseline) and score it; None if skipped."""
    from saygrasp.core.errors import SaygraspError
    from saygrasp.perception import perceive
    from saygrasp.sim import ground_truth as gt
    from saygrasp.sim.world import World

    srng = np.random.default_rng(scene_seed)
    try:
        scene = make_scene(library, srng, layout)
        world = World.from_scene(scene, library=library)
    except SaygraspError as err:
        log.info("scene %d skipped: %s", scene_seed, err.problem)
        return None
    try:
        frame = world.render_rgbd()
        ids, id2inst = gt.segmentation(world)
        poses = gt.object_poses(world)
        info = {}
        for k in world.instance_names:
            nm = gt.library_name(world, k)
            tpl = bank[nm]
            centre = apply(poses[k], tpl.box.center[None])[0]
            vis = gt.visible_fraction(world, None, k)
            colour_of = next(o.colour for o in scene.objects if o.instance == k)
            info[k] = dict(name=nm, colour=colour_of, centre=centre, visible=vis)
        made = make_command(info, srng, speaker, prefer=prefer)
        if made is None:
            return None
        cmd, form, target = made
        label_of = {v: k for k, v in id2inst.items()}
        gt_mask = ids == label_of[target]
        occl = info[target]["visible"] < 0.9
        case = Case(scene_seed, layout, cmd.text, form, target, occl, info[target]["visible"], prefer=prefer)
        t, tc = time.perf_counter(), time.process_time()
        res = perceive(frame, cmd, library, speaker, templates=bank)
        case.time_s = time.perf_counter() - t
        case.cpu_s = time.process_time() - tc
        case.ours_pose_s = res.timings.get("pose", float("nan"))
        case.status = res.status
        tpl = bank[info[target]["name"]]
        entry = library.get(info[target]["name"])
        dense = np.asarray(library.mesh(info[target]["name"]).sample(20000))
        if res.target is not None:
            m = res.target.mask
            lab = np.bincount(ids[m], minlength=len(id2inst) + 1)
            lab[0] = 0
            chosen = id2inst.get(int(np.argmax(lab)))
            case.right = chosen == target and res.status == "ok"
            case.iou = mask_iou(m, gt_mask) if chosen == target else 0.0
            if res.pose is not None and chosen == target:
                Tt = poses[target]
                Te = res.pose.T_world_obj
                case.ecpe_cm = centre_error_cm(Te, Tt, tpl.box.center)
                case.re_deg = rotation_error_deg(Te[:3, :3], Tt[:3, :3], entry.symmetry, tpl.box.R, tpl.box.half_extents)
                case.adds_mm = 1000 * add_s(Te, Tt, tpl.points, dense)
        case.notes = {"reason": res.reason, "chosen_object": res.target_object}
        if explain:
            case.notes["proposals"] = explain_proposals(res, ids, id2inst, info, target)
        if baseline:
            tc = time.process_time()
            Tb, bmask, tb = baseline_pose(frame, gt_mask, library.mesh(info[target]["name"]), None)
            case.base_time_s = tb
            case.base_cpu_s = time.process_time() - tc
            case.base_iou = mask_iou(bmask, gt_mask)
            if Tb is not None:
                Tt = poses[target]
                case.base_ecpe_cm = centre_error_cm(Tb, Tt, tpl.box.center)
                case.base_re_deg = rotation_error_deg(Tb[:3, :3], Tt[:3, :3], entry.symmetry, tpl.box.R, tpl.box.half_extents)
                case.base_adds_mm = 1000 * add_s(Tb, Tt, tpl.points, dense)
        if image_path:
            from PIL import Image

            from saygrasp.perception.annotate import annotate

            os.makedirs(os.path.dirname(image_path) or ".", exist_ok=True)
            Image.fromarray(annotate(frame, res, cmd.text)).save(image_path)
        return case
    finally:
        world.close()


def explain_proposals(res, ids, id2inst, info, target: str) -> list[str]:
    """One line per proposal: which true instances it covers, its best guess and its scores (for --show-misses)."""
    lines = []
    label_of = {v: k for k, v in id2inst.items()}
    for v in res.verdicts:
        m = res.proposals[v.proposal_index].mask
        cnt = np.bincount(ids[m], minlength=len(id2inst) + 1)
        cover = ", ".join(
            f"{id2inst[j]}({info[id2inst[j]]['colour']}) {100 * cnt[j] / m.sum():.0f}%/{100 * cnt[j] / max(1, (ids == j).sum()):.0f}%"
            for j in np.argsort(-cnt)[:3] if j > 0 and cnt[j] > 0.05 * m.sum())
        tag = ("T" if cnt[label_of[target]] > 0.5 * m.sum() else " ") + ("C" if v.proposal_index == res.target_index else " ")
        lines.append(f"{tag} #{v.proposal_index} {int(m.sum())}px guess {v.best_object} p={v.best_object_probability:.2f} total {v.total:.3f} "
                     f"sem {v.s_sem:.2f} appe {v.s_appe:.2f} geo {v.s_geo:.2f} ctx {v.s_context:.2f} vis {v.r_vis:.2f} | {cover or 'background'}")
    return lines


FORMS = ["colour", "relation", "ordinal", "superlative", "plain"]


def run(n_scenes: int = 100, seed: int = 0, baseline: bool = True, progress: bool = True, out_dir: str | None = None,
        explain: bool = False, replay: list[dict] | None = None) -> dict:
    """The seeded benchmark; with ``replay`` (dicts with seed, layout, prefer) only those cases again."""
    from saygrasp.core.spatial import SpeakerFrame
    from saygrasp.objects.library import ObjectLibrary
    from saygrasp.perception import templates_for

    if baseline:
        o3d = open3d()
        o3d.utility.set_verbosity_level(o3d.utility.VerbosityLevel.Error)
        o3d.utility.random.seed(seed)  # the baseline's RANSAC, repeatable
        try:
            o3d.utility.set_max_threads(1)  # not in every build
        except AttributeError:
            pass
    library = ObjectLibrary.builtin()
    bank = templates_for(library)
    speaker = SpeakerFrame()
    rng = np.random.default_rng(seed)
    cases: list[Case] = []
    total = len(replay) if replay is not None else n_scenes
    bar = tqdm(total=total, desc="perception bench", disable=not progress)
    attempts = 0
    while len(cases) < total and attempts < 4 * total:
        attempts += 1
        if replay is not None:
            r = replay[attempts - 1]
            scene_seed, layout, prefer = int(r["seed"]), r["layout"], r["prefer"]
        else:
            layout = LAYOUTS[len(cases) % 3]
            scene_seed = int(rng.integers(1 << 30))
            prefer = FORMS[len(cases) % len(FORMS)]
        image = os.path.join(out_dir, f"case_{len(cases):03d}_{layout}_{scene_seed}.png") if out_dir and (len(cases) < 12 or replay is not None) else None
        case = run_case(library, bank, speaker, scene_seed, layout, prefer, baseline, explain, image)
        if case is None:
            if replay is not None and attempts >= len(replay):
                break
            continue
        cases.append(case)
        bar.update(1)
    bar.close()
    return summarise(cases)


def _med(x) -> float:
    x = np.asarray([v for v in x if np.isfinite(v)], dtype=float)
    return float(np.median(x)) if len(x) else float("nan")


def summarise(cases: list[Case]) -> dict:
    n = len(cases)
    right = np.array([c.right for c in cases])
    occl = np.array([c.occluded for c in cases])
    ious = np.array([c.iou for c in cases])
    s = {
        "n": n,
        "right_instance_pct": 100 * right.mean() if n else float("nan"),
        "s_aoi_pct": 100 * s_aoi(ious),
        "s_aoi_occluded_pct": 100 * s_aoi(ious[occl]) if occl.any() else float("nan"),
        "n_occluded": int(occl.sum()),
        "median_ecpe_cm": _med([c.ecpe_cm for c in cases]),
        "median_re_deg": _med([c.re_deg for c in cases]),
        "median_adds_mm": _med([c.adds_mm for c in cases]),
        "share_re_below_5deg_pct": 100 * float(np.mean([c.re_deg < 5 for c in cases if np.isfinite(c.re_deg)] or [np.nan])),
        "median_time_s": _med([c.time_s for c in cases]),
        "median_cpu_s": _med([c.cpu_s for c in cases]),
        "baseline_median_cpu_s": _med([c.base_cpu_s for c in cases]),
        "median_pose_time_s": _med([c.ours_pose_s for c in cases]),
        "status": {k: int(sum(c.status == k for c in cases)) for k in ("ok", "ambiguous", "not_found")},
        "by_form_right_pct": {f: 100 * float(np.mean([c.right for c in cases if c.kind == f])) for f in sorted({c.kind for c in cases})},
        "by_layout_right_pct": {f: 100 * float(np.mean([c.right for c in cases if c.layout == f])) for f in sorted({c.layout for c in cases})},
        "baseline_s_aoi_pct_oracle_instance": 100 * s_aoi([c.base_iou for c in cases]),
        "baseline_median_ecpe_cm": _med([c.base_ecpe_cm for c in cases]),
        "baseline_median_re_deg": _med([c.base_re_deg for c in cases]),
        "baseline_median_adds_mm": _med([c.base_adds_mm for c in cases]),
        "baseline_median_time_s": _med([c.base_time_s for c in cases]),
    }
    s["speedup_vs_baseline"] = s["baseline_median_time_s"] / s["median_time_s"] if n else float("nan")
    s["cpu_speedup_vs_baseline"] = s["baseline_median_cpu_s"] / s["median_cpu_s"] if n else float("nan")
    s["ecpe_ratio_baseline_over_ours"] = s["baseline_median_ecpe_cm"] / s["median_ecpe_cm"] if n else float("nan")
    s["re_ratio_baseline_over_ours"] = s["baseline_median_re_deg"] / max(s["median_re_deg"], 1e-3) if n else float("nan")
    s["failures"] = [
        {"seed": c.seed, "layout": c.layout, "text": c.text, "target": c.target, "status": c.status, "iou": round(c.iou, 3), **c.notes}
        for c in cases
        if not c.right
    ]
    s["cases"] = [c.__dict__ for c in cases]
    return s


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenes", type=int, default=100)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--no-baseline", action="store_true")
    ap.add_argument("--json", default="", help="write all numbers and per-case results here")
    ap.add_argument("--images", default="", help="write annotated images of the first cases (every replayed case) here")
    ap.add_argument("--show-misses", action="store_true", help="list every miss with what each proposal covers in the ground truth")
    ap.add_argument("--replay", default="", help="rerun only the misses of this --json file (add --replay-all for all its cases)")
    ap.add_argument("--replay-all", action="store_true")
    a = ap.parse_args(argv)
    logging.basicConfig(level=logging.WARNING)
    replay = None
    if a.replay:
        with open(a.replay) as f:
            old = json.load(f)
        # Files written before 'prefer' was recorded: the form asked for was FORMS[case index % 5].
        replay = [{**c, "prefer": c.get("prefer") or FORMS[i % len(FORMS)]} for i, c in enumerate(old["cases"]) if a.replay_all or not c["right"]]
    s = run(a.scenes, a.seed, baseline=not a.no_baseline, out_dir=a.images or None, explain=a.show_misses, replay=replay)
    if a.json:
        with open(a.json, "w") as f:
            json.dump(s, f, indent=1, default=float)
    print(f"scenes: {s['n']} (occluded targets: {s['n_occluded']})")
    print(f"right instance:      {s['right_instance_pct']:.1f} %   (target >= 98 %)   status {s['status']}")
    print("  by command form:   " + ", ".join(f"{k} {v:.0f} %" for k, v in s["by_form_right_pct"].items()))
    print("  by layout:         " + ", ".join(f"{k} {v:.0f} %" for k, v in s["by_layout_right_pct"].items()))
    print(f"S-AOI (IoU>=0.5):    {s['s_aoi_pct']:.1f} %   occluded targets {s['s_aoi_occluded_pct']:.1f} %   (target >= 95 %)")
    print(f"median E-CPE:        {s['median_ecpe_cm']:.3f} cm   (target <= 0.4)   baseline {s['baseline_median_ecpe_cm']:.3f} cm  ratio {s['ecpe_ratio_baseline_over_ours']:.2f}x")
    print(f"median RE:           {s['median_re_deg']:.2f} deg   (target <= 3)   baseline {s['baseline_median_re_deg']:.2f} deg  ratio {s['re_ratio_baseline_over_ours']:.2f}x;  RE < 5 deg: {s['share_re_below_5deg_pct']:.0f} %")
    print(f"median ADD-S:        {s['median_adds_mm']:.2f} mm   baseline {s['baseline_median_adds_mm']:.2f} mm")
    print(f"time per view:       {1000 * s['median_time_s']:.0f} ms (pose {1000 * s['median_pose_time_s']:.0f} ms)   (target < 400 ms)   baseline {1000 * s['baseline_median_time_s']:.0f} ms  speed-up {s['speedup_vs_baseline']:.2f}x")
    print(f"CPU time per view:   {1000 * s['median_cpu_s']:.0f} ms   baseline {1000 * s['baseline_median_cpu_s']:.0f} ms  speed-up {s['cpu_speedup_vs_baseline']:.2f}x  (CPU time excludes waiting for the shared cores)")
    print(f"baseline S-AOI with oracle instance choice: {s['baseline_s_aoi_pct_oracle_instance']:.1f} %")
    for f in s["failures"] if a.show_misses else s["failures"][:15]:
        lines = f.pop("proposals", None)
        print("  miss:", f)
        for line in lines or ():
            print("       ", line)
    return 0


if __name__ == "__main__":
    sys.exit(main())
