"""Designs of the built-in fruit, dishes, containers and drinks (``generate.py`` writes them out).

One small function per object builds its mesh with trimesh in metres, in its resting pose (z up,
standing on z = 0); the collision parts are exact convex pieces where the object is built from
them, else the hull or CoACD parts (``Built.decomposition``).
"""

from __future__ import annotations

import numpy as np
import trimesh

from saygrasp.objects import shapes
from saygrasp.objects.design import Built, info


# ---------------------------------------------------------------- fruit


def apple() -> Built:
    # 7.5 cm wide, 7 cm tall, a bit wider at the shoulders, dimples at both poles, a stem.
    theta = np.linspace(0, np.pi, 33)
    rho = 0.0375 * (1 - 0.22 * np.exp(-((theta / 0.33) ** 2)) - 0.30 * np.exp(-(((np.pi - theta) / 0.33) ** 2)))
    rho *= 1 + 0.05 * -np.cos(theta)
    prof = np.c_[rho * np.sin(theta), -rho * np.cos(theta) * 0.93]
    prof[0, 0] = prof[-1, 0] = 0.0
    body = shapes.revolve(prof, sections=40)
    top = prof[-1, 1]
    stem = trimesh.creation.cylinder(radius=0.0022, height=0.014, sections=8)
    stem.apply_translation([0.001, 0, top + 0.006])
    mesh = shapes.on_ground(trimesh.util.concatenate([body, stem]))
    return Built(mesh, info("fruit", ["apple", "red apple"], ["苹果"], ["red", "green", "yellow"],
                             (0.80, 0.08, 0.08, 1), 0.18, 0.7, "cylinder"),
                 parts=[shapes.on_ground(body.copy()).convex_hull])


def banana() -> Built:
    # 19 cm along the curve, 3.6 cm thick, lying on its side (curve in the table plane).
    phi = np.linspace(-0.75, 0.75, 36)
    R = 0.13
    path = np.c_[R * np.sin(phi), R * (1 - np.cos(phi)), np.full_like(phi, 0.018)]
    s = np.linspace(-1, 1, len(phi))
    radii = 0.018 * np.sqrt(np.clip(1 - s**6, 0.02, 1))
    radii[-4:] = [0.006, 0.0045, 0.004, 0.004]  # the stem end
    mesh = shapes.tube(path, radii, sections=14)
    parts = shapes.segment_hulls(path, radii, pieces=6, sections=14)
    return Built(mesh, info("fruit", ["banana"], ["香蕉"], ["yellow", "green"], (0.95, 0.82, 0.15, 1),
                             0.12, 0.6, "none"), parts=parts)


def orange() -> Built:
    # 7.5 cm, slightly flattened, a face down so it does not roll.
    mesh = trimesh.creation.icosphere(subdivisions=3, radius=0.0375)
    mesh.apply_scale([1.0, 1.0, 0.95])
    mesh = shapes.on_ground(shapes.face_down(mesh))
    return Built(mesh, info("fruit", ["orange", "mandarin", "tangerine"], ["橙子", "橘子", "桔子"], ["orange"],
                             (1.0, 0.5, 0.05, 1), 0.2, 0.7, "sphere"))


def lemon() -> Built:
    # 7 cm long, 5.2 cm thick, pointed ends, lying on its side along x.
    t = np.linspace(0, np.pi, 28)  # no ring at the equator: a flat quad strip lies on the table
    tip = 0.005 * (np.exp(-((t / 0.35) ** 2)) + np.exp(-(((np.pi - t) / 0.35) ** 2)))
    prof = np.c_[0.026 * np.sin(t), -(0.030 + tip) * np.cos(t)]
    mesh = shapes.on_ground(shapes.lay_along_x(shapes.revolve(prof, sections=32), 32))
    return Built(mesh, info("fruit", ["lemon", "lime"], ["柠檬"], ["yellow", "green"], (0.95, 0.88, 0.2, 1),
                             0.1, 0.7, "box"))


# ---------------------------------------------------------------- dishes and containers


# 7.8 cm wide (a common mug size that still fits the Panda's 80 mm hand), 9.5 cm tall,
# 4 mm wall, 6 mm base.
MUG_OUTER = [(0.037, 0.0), (0.039, 0.003), (0.039, 0.095)]
MUG_INNER = [(0.035, 0.006), (0.035, 0.095)]


def mug() -> Built:
    body = shapes.revolve([(0, 0)] + MUG_OUTER + MUG_INNER[::-1] + [(0, 0.006)], sections=40)
    # A D-shaped handle in the xz plane, its ends sunk into the wall.
    a = np.linspace(-np.pi / 2, np.pi / 2, 24)
    path = np.c_[0.036 + 0.030 * np.cos(a), np.zeros_like(a), 0.050 + 0.028 * np.sin(a)]
    handle = shapes.tube(path, 0.0055, sections=12, scale_xy=(1.0, 1.5))
    mesh = trimesh.util.concatenate([body, handle])
    parts = shapes.shell_sectors(MUG_OUTER, MUG_INNER, 8) + shapes.segment_hulls(path, 0.0055, 3, 12, (1.0, 1.5))
    return Built(mesh, info("container", ["mug", "coffee mug", "cup with a handle", "tea mug"],
                             ["马克杯", "杯子", "茶杯"], ["white", "red", "blue", "black", "yellow"],
                             (0.92, 0.92, 0.90, 1), 0.33, 0.7, "none"), parts=parts)


def _cup(r_bottom: float, r_top: float, height: float) -> tuple[trimesh.Trimesh, list[trimesh.Trimesh]]:
    # 3 mm wall, 4 mm floor; parts: 8 wall sectors and the floor.
    w, floor = 0.003, 0.004
    outer = [(r_bottom, 0.0), (r_top, height)]
    inner = [(r_bottom - w + (r_top - r_bottom) * floor / height, floor), (r_top - w, height)]
    mesh = shapes.revolve([(0, 0)] + outer + inner[::-1] + [(0, floor)], sections=40)
    return mesh, shapes.shell_sectors(outer, inner, 8)


def cup() -> Built:
    # Plastic tumbler tapering from 8 cm at the rim to 5.6 cm at the base, 9.5 cm tall.
    mesh, parts = _cup(0.028, 0.040, 0.095)
    return Built(mesh, info("container", ["cup", "tumbler", "plastic cup", "glass"], ["杯子", "塑料杯", "水杯"],
                             ["white", "blue", "red", "green", "yellow"], (0.30, 0.55, 0.90, 1), 0.05, 0.6,
                             "cylinder"), parts=parts)


def cup_large() -> Built:
    b = cup()
    b.mesh, b.parts = _cup(0.032, 0.044, 0.12)
    b.info.update(mass=0.08, variant_of="cup")
    return b


def bowl() -> Built:
    # Cereal bowl: 15 cm across, 6 cm deep, 4 mm wall, 7 cm flat base.
    outer = shapes.smooth_profile([(0, 0), (0.035, 0), (0.055, 0.012), (0.07, 0.035), (0.075, 0.06)], 16)
    inner = shapes.smooth_profile([(0.071, 0.06), (0.066, 0.037), (0.05, 0.016), (0.03, 0.005), (0, 0.005)], 16)
    mesh = shapes.revolve(np.vstack([outer, inner]), sections=36)
    return Built(mesh, info("dish", ["bowl", "cereal bowl", "soup bowl"], ["碗"],
                             ["white", "blue", "red", "green"], (0.95, 0.95, 0.92, 1), 0.25, 0.7, "cylinder"),
                 decomposition="coacd", threshold=0.05, max_parts=12)


def plate() -> Built:
    # Dinner plate: 22 cm across, 2 cm tall, 14 cm flat centre.
    mesh = shapes.revolve([(0, 0), (0.065, 0), (0.07, 0.004), (0.11, 0.018), (0.11, 0.021), (0.106, 0.021),
                           (0.07, 0.008), (0, 0.008)], sections=48)
    return Built(mesh, info("dish", ["plate", "dish", "dinner plate"], ["盘子", "碟子"],
                             ["white", "blue", "green"], (0.96, 0.96, 0.94, 1), 0.45, 0.6, "cylinder"),
                 decomposition="coacd", threshold=0.04, max_parts=12)


def _bottle_profile(r: float, h: float, neck_r: float, cap_r: float, shoulder: float, waist: bool):
    pts = [(0, 0), (r - 0.004, 0), (r, 0.004)]
    if waist:  # PET soft-drink bottles have a grip waist
        pts += [(r, 0.40 * h), (r - 0.004, 0.47 * h), (r, 0.54 * h)]
    pts += [(r, shoulder * h)]
    shoulder_curve = [(r - (r - neck_r) * f**1.6, shoulder * h + (0.86 * h - shoulder * h) * f)
                      for f in np.linspace(0.1, 1.0, 9)]
    pts += shoulder_curve
    pts += [(neck_r, 0.90 * h), (cap_r, 0.90 * h), (cap_r, h - 0.002), (cap_r - 0.002, h), (0, h)]
    return np.asarray(pts)


def bottle() -> Built:
    # 500 ml water bottle: 6.6 cm x 21 cm, shoulder, 2.8 cm neck, screw cap.
    h = 0.21
    prof = _bottle_profile(0.033, h, 0.0135, 0.0155, 0.66, waist=False)
    mesh = shapes.revolve(prof, sections=36)
    parts = shapes.revolve_parts(prof, [0, 0.66 * h, 0.76 * h, 0.9 * h, h], sections=24)
    return Built(mesh, info("container", ["bottle", "water bottle", "plastic bottle"], ["瓶子", "水瓶", "矿泉水瓶"],
                             ["blue", "white", "green"], (0.55, 0.75, 0.95, 1), 0.52, 0.6, "cylinder"),
                 parts=parts)


def soda_bottle() -> Built:
    # 500 ml soft-drink bottle: 6.5 cm x 23 cm, grip waist, long shoulder.
    h = 0.23
    prof = _bottle_profile(0.0325, h, 0.0125, 0.0145, 0.58, waist=True)
    mesh = shapes.revolve(prof, sections=36)
    parts = shapes.revolve_parts(prof, [0, 0.40 * h, 0.54 * h, 0.58 * h, 0.72 * h, 0.9 * h, h], sections=24)
    return Built(mesh, info("drink", ["soda bottle", "soft drink bottle", "coke bottle", "pop bottle",
                                       "cola bottle"], ["汽水瓶", "可乐瓶", "饮料瓶"],
                             ["red", "green", "orange", "black"], (0.75, 0.12, 0.12, 1), 0.55, 0.6, "cylinder"),
                 parts=parts)


def can() -> Built:
    # Drinks can, 330 ml: 6.6 cm x 12.2 cm, necked top with a rim, domed base.
    r, h = 0.033, 0.122
    prof = [(0, 0.004), (0.026, 0.0), (0.031, 0.002), (r, 0.008), (r, h - 0.012),
            (0.028, h - 0.004), (0.0275, h), (0.025, h - 0.001), (0, h - 0.002)]
    mesh = shapes.on_ground(shapes.revolve(prof, sections=48))
    return Built(mesh, info("drink", ["can", "soda can", "tin", "drink can", "coke can"], ["易拉罐", "罐子"],
                             ["red", "blue", "grey", "green"], (0.80, 0.10, 0.10, 1), 0.35, 0.6, "cylinder"))
