"""Textured objects: the baked atlas, object folders that carry one, and what the simulator draws."""

from __future__ import annotations

import json
from pathlib import Path

import mujoco
import numpy as np
import pytest
import trimesh
import yaml
from PIL import Image

from saygrasp.core.errors import ObjectLibraryError
from saygrasp.objects.add import MANIFEST, AddRequest, add_mesh
from saygrasp.objects.appearance import DETAIL, bake, corner_normals, write_visual
from saygrasp.objects.library import ObjectLibrary, load_object_folder
from saygrasp.objects.mjcf import add_object
from saygrasp.objects.appearance import seen_weights
from saygrasp.objects.unseen_patterns import MAX_ACCENT_SHARE, paint, pattern_kind
from saygrasp.sim.layout import random_colour

RED, BLUE = np.array([0.85, 0.1, 0.1]), np.array([0.12, 0.3, 0.85])


def red_top(points: np.ndarray) -> np.ndarray:
    """Red where z > 1 cm, blue below."""
    return np.where(points[:, 2:3] > 0.01, RED[None], BLUE[None])


def render(spec: mujoco.MjSpec, eye, target=(0.0, 0.0, 0.0), size=(120, 160)) -> np.ndarray:
    spec.worldbody.add_light(pos=[0, 0, 2], dir=[0, 0, -1], type=mujoco.mjtLightType.mjLIGHT_DIRECTIONAL,
                             diffuse=[0.45] * 3, ambient=[0.2] * 3, specular=[0.0] * 3, castshadow=False)
    # Light summing to at most 1, as in the worlds (sim/build.py): MuJoCo clamps the light a texture is
    # multiplied by at 1, and tints highlights on a texture, so brighter light would draw it unlike a plain colour.
    spec.visual.headlight.ambient, spec.visual.headlight.diffuse = [0.1] * 3, [0.25] * 3
    spec.visual.headlight.specular = [0.0] * 3
    eye, target = np.asarray(eye, float), np.asarray(target, float)
    forward = (target - eye) / np.linalg.norm(target - eye)
    right = np.cross(forward, [0, 0, 1.0])
    right /= np.linalg.norm(right)
    up = np.cross(right, forward)
    spec.worldbody.add_camera(name="eye", pos=list(eye), xyaxes=[*right, *up])
    model = spec.compile()
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    with mujoco.Renderer(model, *size) as r:
        r.update_scene(data, "eye")
        return r.render()


def centre_pixel(img: np.ndarray) -> np.ndarray:
    h, w = img.shape[:2]
    return img[h // 2 - 3:h // 2 + 3, w // 2 - 3:w // 2 + 3].reshape(-1, 3).mean(axis=0)


def test_bake_gives_each_triangle_one_texel_at_the_surface_detail():
    box = trimesh.creation.box((0.06, 0.04, 0.04))
    box.apply_translation([0, 0, 0.02])
    baked = bake(box, red_top)
    tri = baked.vertices.reshape(-1, 3, 3)
    edges = np.linalg.norm(tri - np.roll(tri, 1, axis=1), axis=2)
    assert edges.max() <= DETAIL + 1e-9  # split to the detail the camera can tell apart
    uv = baked.uv.reshape(-1, 3, 2)
    assert np.allclose(uv, uv[:, :1])  # one texel a triangle: no texture change, so no mipmap mixing
    h, w = baked.image.shape[:2]
    texel = baked.image[np.round((1 - uv[:, 0, 1]) * h - 0.5).astype(int), np.round(uv[:, 0, 0] * w - 0.5).astype(int)]
    z = tri[:, :, 2]
    top, low = z.min(axis=1) > 0.012, z.max(axis=1) < 0.008
    assert np.allclose(texel[top] / 255, RED, atol=0.01) and np.allclose(texel[low] / 255, BLUE, atol=0.01)


def test_corner_normals_are_smooth_on_curves_and_sharp_on_a_box():
    box = trimesh.creation.box((0.05, 0.05, 0.05)).subdivide()
    n = corner_normals(box)
    assert np.allclose(np.einsum("fkj,fj->fk", n, box.face_normals), 1.0)  # a box's faces shade flat
    sphere = trimesh.creation.icosphere(subdivisions=3, radius=0.03)
    n = corner_normals(sphere).reshape(-1, 3)
    radial = sphere.triangles.reshape(-1, 3) / np.linalg.norm(sphere.triangles.reshape(-1, 3), axis=1, keepdims=True)
    assert np.einsum("ij,ij->i", n, radial).min() > 0.995  # a sphere's corners point out from its centre


def _textured_spec(tmp_path: Path, colour_at, mesh: trimesh.Trimesh | None = None) -> mujoco.MjSpec:
    if mesh is None:
        mesh = trimesh.creation.box((0.05, 0.05, 0.05))
        mesh.apply_translation([0, 0, 0.025])
    write_visual(bake(mesh, colour_at), tmp_path / "visual.obj", tmp_path / "texture.png")
    spec = mujoco.MjSpec()
    spec.add_texture(name="t", type=mujoco.mjtTexture.mjTEXTURE_2D, file=str(tmp_path / "texture.png"))
    spec.add_material(name="m").textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = "t"
    spec.add_mesh(name="v", file=str(tmp_path / "visual.obj"))
    spec.worldbody.add_geom(type=mujoco.mjtGeom.mjGEOM_MESH, meshname="v", material="m", rgba=[1, 1, 1, 1])
    return spec


def test_mujoco_draws_the_baked_texture_where_it_belongs(tmp_path):
    above = centre_pixel(render(_textured_spec(tmp_path, red_top), eye=(0.0, 0.001, 0.4), target=(0, 0, 0.05)))
    side = centre_pixel(render(_textured_spec(tmp_path, red_top), eye=(0.4, 0.0, 0.004), target=(0, 0, 0.004)))
    assert above[0] > 2 * above[2]  # the top is red
    assert side[2] > 2 * side[0]  # low on the side it is blue


def test_a_flat_texture_looks_like_the_same_plain_colour(tmp_path):
    """On a curved surface the visual's normals shade it as MuJoCo shades the plain mesh, so perception
    sees the colour it saw before the object had a texture."""
    ball = trimesh.creation.icosphere(subdivisions=3, radius=0.03)
    textured = render(_textured_spec(tmp_path, lambda p: np.tile(RED, (len(p), 1)), ball), eye=(0.25, 0.1, 0.2))
    ball.export(tmp_path / "plain.obj")
    plain_spec = mujoco.MjSpec()
    plain_spec.add_mesh(name="v", file=str(tmp_path / "plain.obj"))
    plain_spec.worldbody.add_geom(type=mujoco.mjtGeom.mjGEOM_MESH, meshname="v", rgba=[*RED, 1])
    plain = render(plain_spec, eye=(0.25, 0.1, 0.2))
    lit = plain.sum(axis=2) > 30
    diff = np.abs(textured[lit].astype(int) - plain[lit].astype(int)).max(axis=1)
    assert np.median(diff) <= 1 and np.mean(diff > 10) < 0.05  # the same but along the silhouette's edge


def two_colour_can(tmp_path: Path) -> Path:
    """A 70 x 110 mm can in millimetres, yellow with its top 30 mm blue through a texture."""
    can = trimesh.creation.cylinder(radius=35, height=110, sections=48)
    v = can.vertices
    uv = np.stack([(np.arctan2(v[:, 1], v[:, 0]) / (2 * np.pi)) % 1.0, (v[:, 2] + 55) / 110], axis=1)
    img = np.zeros((64, 8, 3), np.uint8)
    img[:] = (230, 200, 20)
    img[: int(64 * 30 / 110)] = (30, 60, 200)  # image rows from the top: v near 1 is the can's top
    can.visual = trimesh.visual.TextureVisuals(uv=uv, image=Image.fromarray(img))
    path = tmp_path / "can.glb"
    can.export(path)
    return path


def test_objects_add_bakes_a_texture_and_the_world_draws_it(tmp_path):
    result = add_mesh(AddRequest(two_colour_can(tmp_path), "tin", tmp_path / "lib", up_axis="+z", preview=False))
    entry = ObjectLibrary.from_folders(tmp_path / "lib").get("tin")
    assert entry.textured and entry.visual_path.is_file() and entry.texture_path.is_file()
    assert entry.colours[:2] == ("yellow", "blue")
    listed = json.loads((result.folder / MANIFEST).read_text())["files"]
    assert {"visual.obj", "texture.png"} <= set(listed)  # ours, so --force may replace them
    spec = mujoco.MjSpec()
    add_object(spec, entry, "tin", rgba=(0.0, 1.0, 0.0, 1.0))  # an instance colour does not repaint a texture
    top = centre_pixel(render(spec, eye=(0.0, 0.001, 0.5), target=(0, 0, 0.11)))
    spec = mujoco.MjSpec()
    add_object(spec, entry, "tin")
    low = centre_pixel(render(spec, eye=(0.5, 0.0, 0.03), target=(0, 0, 0.03)))
    assert top[2] > 1.5 * top[0] and top[2] > 1.5 * top[1]  # blue top
    assert low[0] > 2 * low[2] and low[1] > 2 * low[2]  # yellow side


def test_vertex_colours_are_baked_and_one_colour_writes_no_texture(tmp_path):
    box = trimesh.creation.box((60, 40, 80)).subdivide()
    box.visual = trimesh.visual.ColorVisuals(box, vertex_colors=np.where(
        box.vertices[:, 2:3] > 0, [[200, 30, 30, 255]], [[240, 240, 240, 255]]).astype(np.uint8))
    box.export(tmp_path / "box.ply")
    add_mesh(AddRequest(tmp_path / "box.ply", "box2", tmp_path / "lib", preview=False))
    plain = trimesh.creation.box((60, 40, 80))
    plain.visual = trimesh.visual.ColorVisuals(plain, vertex_colors=np.tile([[200, 30, 30, 255]],
                                                                           (len(plain.vertices), 1)).astype(np.uint8))
    plain.export(tmp_path / "plain.ply")
    add_mesh(AddRequest(tmp_path / "plain.ply", "plain", tmp_path / "lib", preview=False))
    lib = ObjectLibrary.from_folders(tmp_path / "lib")
    assert lib.get("box2").textured and set(lib.get("box2").colours[:2]) == {"red", "white"}
    assert not lib.get("plain").textured and not (tmp_path / "lib" / "plain" / "texture.png").exists()


def _folder_with(tmp_path: Path, **fields) -> Path:
    result = add_mesh(AddRequest(two_colour_can(tmp_path), "tin", tmp_path / "lib", up_axis="+z", preview=False))
    doc = yaml.safe_load((result.folder / "object.yaml").read_text())
    doc.update(fields)
    for key in [k for k, v in doc.items() if v is None]:
        del doc[key]
    (result.folder / "object.yaml").write_text(yaml.safe_dump(doc))
    return result.folder


@pytest.mark.parametrize("fields, match", [
    ({"texture": None}, "go together"),
    ({"collision": None}, "model frame"),
    ({"texture": "missing.png"}, "does not exist"),
    ({"texture": "texture.jpg"}, "png"),
])
def test_a_broken_texture_entry_is_refused_with_the_fix(tmp_path, fields, match):
    folder = _folder_with(tmp_path, **fields)
    with pytest.raises(ObjectLibraryError, match=match) as err:
        load_object_folder(folder)
    assert err.value.fix


def test_a_visual_without_texture_coordinates_is_refused(tmp_path):
    folder = _folder_with(tmp_path)
    trimesh.creation.box((0.05, 0.05, 0.05)).export(folder / "visual.obj", include_texture=False)
    with pytest.raises(ObjectLibraryError, match="texture coordinates"):
        load_object_folder(folder)


def test_generated_patterns_keep_the_named_colour_the_one_seen():
    patterned = [s for s in range(40) if pattern_kind(s, "red")[1] is not None][:6]
    mesh = trimesh.creation.box((0.06, 0.04, 0.03))
    mesh.apply_translation([0, 0, 0.015])
    points, face = trimesh.sample.sample_surface(mesh, 4000, seed=1)
    seen = seen_weights(mesh.face_normals[face])
    for seed in patterned:
        painted = paint(seed, "red", mesh)
        if painted.colour_at is None:
            continue  # no scale of this pattern fits the share: drawn plain
        rgb = painted.colour_at(points)
        accent = ~np.all(np.isclose(rgb, [0.85, 0.1, 0.1]), axis=1)
        assert (accent * seen).sum() / seen.sum() <= MAX_ACCENT_SHARE + 0.02
        assert painted.colours[0] == "red"


def test_a_textured_entry_is_not_given_a_random_colour(tmp_path):
    add_mesh(AddRequest(two_colour_can(tmp_path), "tin", tmp_path / "lib", up_axis="+z", preview=False))
    entry = ObjectLibrary.from_folders(tmp_path / "lib").get("tin")
    assert random_colour(entry, np.random.default_rng(0)) is None
