"""Grasp contacts judged on what the physics collides: the outer surface of an object's convex parts."""

from __future__ import annotations

import numpy as np
import trimesh

from saygrasp.core.gripper import PANDA_HAND
from saygrasp.grasp.contact_surface import part_surface_samples
from saygrasp.grasp.plan import plan_grasps
from saygrasp.grasp.synthetic import object_pose, observed_points


def _two_blocks():
    """Two 40 mm cubes overlapping by 10 mm along x: a 70 mm bar as two convex parts."""
    a = trimesh.creation.box(extents=[0.04, 0.04, 0.04])
    b = a.copy()
    a.apply_translation([-0.015, 0.0, 0.02])
    b.apply_translation([0.015, 0.0, 0.02])
    return [a, b]


def test_samples_lie_on_the_outer_surface_with_outward_normals():
    parts = _two_blocks()
    P, N = part_surface_samples(parts, 2000, np.random.default_rng(0))
    assert 1500 <= len(P) <= 2000
    # On the bar's outer boundary: some coordinate at its extreme (x = +-35 mm, y = +-20 mm, z = 0 or 40 mm).
    on_x = np.isclose(np.abs(P[:, 0]), 0.035, atol=1e-6)
    on_y = np.isclose(np.abs(P[:, 1]), 0.02, atol=1e-6)
    on_z = np.isclose(P[:, 2], 0.0, atol=1e-6) | np.isclose(P[:, 2], 0.04, atol=1e-6)
    assert (on_x | on_y | on_z).all()  # none on the faces inside the overlap (x = +-5 mm)
    centre = np.array([0.0, 0.0, 0.02])
    assert (np.einsum("ij,ij->i", N, P - centre) > 0).all()


def test_a_grasp_judged_on_the_parts_closes_on_the_parts():
    """A visual mesh thinner than its collision part (a 30 mm box whose part is 44 mm: a decomposition's
    hull over a concave side): judged on the parts, the width is the part's."""
    visual = trimesh.creation.box(extents=[0.03, 0.03, 0.06])
    visual.apply_translation([0, 0, 0.03])
    part = trimesh.creation.box(extents=[0.044, 0.044, 0.06])
    part.apply_translation([0, 0, 0.03])
    T = np.eye(4)
    T[:3, 3] = [0.5, 0.0, 0.0]
    pose = object_pose("box", visual, T)
    seen = observed_points(visual, T, np.random.default_rng(0))  # the camera sees the visual mesh
    on_visual = plan_grasps(pose, visual, seen, 0.0, PANDA_HAND, rng=np.random.default_rng(0))
    on_parts = plan_grasps(pose, visual, seen, 0.0, PANDA_HAND, rng=np.random.default_rng(0), parts=[part])
    assert on_visual.best.object_width < 0.035
    assert abs(on_parts.best.object_width - 0.044) < 0.004
