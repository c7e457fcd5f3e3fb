"""Designs of the built-in office and household objects, tools and toys (``generate.py`` writes them out).

One small function per object builds its mesh with trimesh in metres, in its resting pose (z up,
standing on z = 0); the collision parts are exact convex pieces where the object is built from
them, else the hull or CoACD parts (``Built.decomposition``).
"""

from __future__ import annotations

import numpy as np
import trimesh

from saygrasp.objects import shapes
from saygrasp.objects.convex import convex_parts
from saygrasp.objects.design import Built, info


# ---------------------------------------------------------------- office and household


def marker() -> Built:
    # Whiteboard marker: 1.9 cm x 12 cm barrel, a wider cap and an end plug as wide as the cap
    # (so it lies level), lying along x.
    prof = [(0, 0), (0.0092, 0), (0.0102, 0.001), (0.0102, 0.008), (0.0095, 0.009), (0.0095, 0.088),
            (0.0102, 0.088), (0.0102, 0.118), (0.009, 0.12), (0, 0.12)]
    mesh = shapes.on_ground(shapes.lay_along_x(shapes.revolve(prof, sections=24), 24))
    return Built(mesh, info("stationery", ["marker", "whiteboard marker", "dry erase marker", "felt pen",
                                            "marker pen"], ["白板笔", "记号笔", "马克笔"],
                             ["black", "red", "blue", "green"], (0.10, 0.10, 0.10, 1), 0.015, 0.6, "none"))


def pen() -> Built:
    # Hexagonal ballpoint pen, 8.5 mm across, 14.5 cm with the tip; a flat side down so it does not roll.
    prof = [(0, 0), (0.0045, 0), (0.0045, 0.125), (0.003, 0.135), (0.0008, 0.145), (0, 0.145)]
    mesh = shapes.on_ground(shapes.lay_along_x(shapes.revolve(prof, sections=6), 6))
    return Built(mesh, info("stationery", ["pen", "ballpoint pen", "biro", "ballpoint"], ["笔", "圆珠笔", "钢笔"],
                             ["blue", "black", "red", "yellow"], (0.15, 0.25, 0.75, 1), 0.01, 0.6, "none"))


def cereal_box() -> Built:
    # Standing cereal box, 19 x 7 x 27 cm.
    return Built(shapes.rounded_box((0.19, 0.07, 0.27), radius=0.003, subdivisions=1),
                 info("box", ["cereal box", "cereal", "box of cereal", "cornflakes"], ["麦片盒", "麦片", "谷物盒"],
                       ["yellow", "red", "blue", "green"], (0.95, 0.75, 0.10, 1), 0.4, 0.5, "box"))


def sponge() -> Built:
    # Kitchen sponge, 9.5 x 6.5 x 3 cm.
    return Built(shapes.rounded_box((0.095, 0.065, 0.03), radius=0.005, subdivisions=2),
                 info("household", ["sponge", "kitchen sponge", "scrubber"], ["海绵", "洗碗海绵"],
                       ["yellow", "green", "blue", "pink"], (0.98, 0.85, 0.25, 1), 0.012, 1.0, "box"))


def book() -> Built:
    # Paperback, 15 x 22 x 3 cm, lying flat.
    return Built(shapes.rounded_box((0.15, 0.22, 0.03), radius=0.002, subdivisions=1),
                 info("stationery", ["book", "paperback", "notebook"], ["书", "书本", "本子"],
                       ["red", "blue", "green", "brown", "black"], (0.20, 0.35, 0.65, 1), 0.45, 0.5, "box"))


def phone() -> Built:
    # Smartphone, 7.1 x 14.7 x 0.8 cm, rounded corners, screen up.
    return Built(shapes.rounded_rect_prism(0.071, 0.147, 0.008, 0.009),
                 info("electronics", ["phone", "smartphone", "mobile phone", "cell phone", "mobile"],
                       ["手机", "电话"], ["black", "white", "grey", "blue"], (0.10, 0.10, 0.12, 1), 0.17, 0.5,
                       "box"))


def remote() -> Built:
    # TV remote, 4.5 x 17 x 2 cm, with a few buttons on top.
    body = shapes.rounded_rect_prism(0.045, 0.17, 0.02, 0.012)
    buttons = []
    for x, y in [(0.0, 0.06), (-0.012, 0.03), (0.012, 0.03), (-0.012, 0.0), (0.012, 0.0), (0.0, -0.03)]:
        b = trimesh.creation.cylinder(radius=0.004, height=0.003, sections=10)
        b.apply_translation([x, y, 0.0205])
        buttons.append(b)
    mesh = trimesh.util.concatenate([body] + buttons)
    return Built(mesh, info("electronics", ["remote", "remote control", "tv remote", "controller"],
                             ["遥控器", "电视遥控器"], ["black", "grey", "white"], (0.15, 0.15, 0.17, 1), 0.1, 0.6,
                             "none"), parts=[body.convex_hull])


def spoon() -> Built:
    # Table spoon, 17 cm, lying bowl-down on its back and the handle's end.
    dish = shapes.revolve([(0, 0), (0.010, 0.001), (0.0145, 0.004), (0.016, 0.007), (0.0145, 0.0075),
                           (0.0095, 0.003), (0, 0.0018)], sections=28)
    dish.apply_scale([1.45, 1.0, 1.0])
    t = np.linspace(0, 1, 20)
    path = np.c_[0.020 + 0.13 * t, np.zeros_like(t), 0.0065 + 0.010 * np.sin(np.pi * t * 0.8) - 0.0055 * t]
    handle = shapes.tube(path, np.linspace(0.0042, 0.0058, len(t)), sections=10, scale_xy=(0.45, 1.0))
    mesh = trimesh.util.concatenate([dish, handle])
    parts = convex_parts(dish, "coacd", 0.05, 6) + shapes.segment_hulls(
        path, np.linspace(0.0042, 0.0058, len(t)), 4, 10, (0.45, 1.0))
    return Built(mesh, info("utensil", ["spoon", "tablespoon", "teaspoon"], ["勺子", "汤匙", "调羹"],
                             ["grey", "white"], (0.75, 0.75, 0.78, 1), 0.03, 0.5, "none"), parts=parts)


def scissors() -> Built:
    # Scissors-like tool, 16 cm, lying flat: two 2.4 mm blades crossing at a pivot, two 8 mm
    # thick plastic ring handles (what a gripper can get hold of).
    th = 0.008
    pieces = []
    for side in (1, -1):
        tip = np.array([0.095, -0.004 * side])
        blade = np.array([[0.0, 0.006 * side], [0.0, -0.004 * side], tip, tip + [-0.004, 0.003 * side],
                          [0.05, 0.005 * side]])
        pieces.append(shapes.prism(blade, 0.0, th * 0.3))
        ring_c = np.array([-0.045, 0.019 * side])
        shank = np.array([[0.0, 0.004 * side], [0.0, -0.002 * side], ring_c + [0.012, -0.004 * side],
                          ring_c + [0.010, 0.006 * side]])
        pieces.append(shapes.prism(shank, 0.0, th))
        a = np.linspace(0, 2 * np.pi, 25)
        path = np.c_[ring_c[0] + 0.016 * np.cos(a), ring_c[1] + 0.013 * np.sin(a), np.full_like(a, th / 2)]
        pieces.append(("ring", path))
    parts, visuals = [], []
    for piece in pieces:
        if isinstance(piece, tuple):
            path = piece[1]
            visuals.append(shapes.tube(path, th / 2, sections=10))
            parts += shapes.segment_hulls(path, th / 2, 3, 10)
        else:
            visuals.append(piece)
            parts.append(piece)
    mesh = trimesh.util.concatenate(visuals)
    return Built(mesh, info("tool", ["scissors", "shears", "pair of scissors"], ["剪刀", "剪子"],
                             ["red", "black", "blue", "orange"], (0.85, 0.15, 0.10, 1), 0.08, 0.6, "none"),
                 parts=parts)


# ---------------------------------------------------------------- toys


def _block(edge: float) -> trimesh.Trimesh:
    return shapes.rounded_box((edge, edge, edge), radius=edge * 0.06, subdivisions=2)


def toy_block() -> Built:
    # Wooden building block, 5 cm cube (~0.6 g/cm^3).
    return Built(_block(0.05), info("toy", ["toy block", "block", "cube", "building block", "wooden block"],
                                     ["积木", "方块", "木块"], ["red", "blue", "green", "yellow"],
                                     (0.15, 0.35, 0.85, 1), 0.075, 0.7, "box"))


def toy_block_large() -> Built:
    # 7 cm cube: still fits both grippers (Panda 80 mm, 2F-85 85 mm).
    b = toy_block()
    b.mesh = _block(0.07)
    b.info.update(mass=0.2, variant_of="toy_block")
    return b


def _ball(radius: float) -> trimesh.Trimesh:
    return shapes.on_ground(shapes.face_down(trimesh.creation.icosphere(subdivisions=3, radius=radius)))


def ball() -> Built:
    # Tennis-ball size, 6.5 cm.
    return Built(_ball(0.0325), info("toy", ["ball", "tennis ball", "rubber ball"], ["球", "小球", "网球"],
                                      ["yellow", "red", "blue", "green", "orange"], (0.85, 0.90, 0.20, 1), 0.058,
                                      0.8, "sphere"))


def ball_large() -> Built:
    # 7.6 cm: bigger, still inside both grippers' opening.
    b = ball()
    b.mesh = _ball(0.038)
    b.info.update(mass=0.1, variant_of="ball")
    return b


def toy_figure() -> Built:
    # 10 cm toy figure standing on two small legs with feet, arms at its sides.
    boxes = [  # (size, centre)
        ((0.022, 0.015, 0.006), (0.003, 0.010, 0.003)),  # feet
        ((0.022, 0.015, 0.006), (0.003, -0.010, 0.003)),
        ((0.012, 0.012, 0.030), (0.0, 0.010, 0.020)),  # legs
        ((0.012, 0.012, 0.030), (0.0, -0.010, 0.020)),
        ((0.018, 0.034, 0.034), (0.0, 0.0, 0.052)),  # torso
        ((0.010, 0.009, 0.030), (0.0, 0.0225, 0.052)),  # arms
        ((0.010, 0.009, 0.030), (0.0, -0.0225, 0.052)),
    ]
    parts = []
    for size, centre in boxes:
        b = shapes.rounded_box(size, radius=0.0015, subdivisions=1)
        b.apply_translation(np.asarray(centre) - [0, 0, size[2] / 2])
        parts.append(b)
    head = trimesh.creation.icosphere(subdivisions=2, radius=0.014)
    head.apply_translation([0, 0, 0.083])
    parts.append(head)
    mesh = trimesh.util.concatenate(parts)
    return Built(mesh, info("toy", ["toy figure", "figure", "doll", "action figure", "toy man", "figurine"],
                             ["玩偶", "玩具人", "公仔", "小人"], ["red", "blue", "green", "yellow", "purple"],
                             (0.85, 0.25, 0.20, 1), 0.05, 0.7, "none"), parts=[p.convex_hull for p in parts])


def wide_box() -> Built:
    # A box wider than both grippers on every axis (11 x 10 x 9.5 cm): ungraspable by design.
    return Built(shapes.rounded_box((0.11, 0.10, 0.095), radius=0.003, subdivisions=1),
                 info("box", ["wide box", "big box", "large box", "carton"], ["大盒子", "大箱子", "纸箱"],
                       ["brown", "white"], (0.62, 0.45, 0.28, 1), 0.3, 0.6, "box"))
