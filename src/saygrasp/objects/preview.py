"""A picture of one library object: three MuJoCo views side by side with a size label.

Used by ``saygrasp objects show``. Rendering is headless (EGL unless MUJOCO_GL says
otherwise); shadows are off for speed.
"""

from __future__ import annotations

import os

import numpy as np
from numpy.typing import NDArray
from PIL import Image, ImageDraw, ImageFont

from saygrasp.objects.entry import ObjectEntry

VIEW_SIZE = 400
# (azimuth, elevation) in degrees: front, three-quarter, top.
VIEWS = (("side (x to the right)", 90.0, -12.0), ("3/4", 135.0, -35.0), ("top (x right, y up)", 90.0, -89.9))
GRID_M = 0.01  # one floor square


def render_views(entry: ObjectEntry, rgba: tuple[float, float, float, float] | None = None, collision: bool = False,
                 size: int = VIEW_SIZE) -> list[NDArray[np.uint8]]:
    """RGB images (size x size x 3, uint8) of ``entry`` standing on a 1 cm checker floor."""
    os.environ.setdefault("MUJOCO_GL", "egl")
    # Imported here, after the line above: MuJoCo reads MUJOCO_GL once, when it is first imported
    # (mjcf imports it too), and the object library sits below the sim's GL choice (sim/gl.py).
    import mujoco

    from saygrasp.objects.mjcf import COLLISION_GROUP, VISUAL_GROUP, add_object

    spec = mujoco.MjSpec()
    spec.visual.quality.offsamples = 4
    spec.visual.headlight.ambient = [0.35, 0.35, 0.35]
    spec.visual.headlight.diffuse = [0.55, 0.55, 0.55]
    spec.visual.global_.offwidth = size
    spec.visual.global_.offheight = size
    tex = spec.add_texture(name="grid", type=mujoco.mjtTexture.mjTEXTURE_2D,
                           builtin=mujoco.mjtBuiltin.mjBUILTIN_CHECKER,
                           rgb1=[0.86, 0.86, 0.86], rgb2=[0.74, 0.74, 0.74], width=64, height=64)
    mat = spec.add_material(name="grid", texrepeat=[1 / (2 * GRID_M), 1 / (2 * GRID_M)], texuniform=True)
    mat.textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = tex.name
    sky = spec.add_texture(name="sky", type=mujoco.mjtTexture.mjTEXTURE_SKYBOX,
                           builtin=mujoco.mjtBuiltin.mjBUILTIN_GRADIENT, rgb1=[1, 1, 1], rgb2=[0.8, 0.85, 0.9],
                           width=64, height=64)
    del sky  # a skybox texture is used by MuJoCo without a material
    spec.worldbody.add_geom(type=mujoco.mjtGeom.mjGEOM_PLANE, size=[1, 1, 0.01], material="grid")
    spec.worldbody.add_light(pos=[0.3, -0.3, 1.0], dir=[-0.3, 0.3, -1.0], diffuse=[0.5, 0.5, 0.5],
                             castshadow=False)
    add_object(spec, entry, "object", pos=(0, 0, 0), rgba=rgba, free=False)
    model = spec.compile()
    if collision:  # one colour per convex part, so the decomposition is readable
        palette = np.array([[0.9, 0.3, 0.2], [0.2, 0.6, 0.9], [0.3, 0.8, 0.3], [0.95, 0.75, 0.2],
                            [0.7, 0.4, 0.85], [0.3, 0.85, 0.8]])
        for g in range(model.ngeom):
            if model.geom_group[g] == COLLISION_GROUP:
                model.geom_rgba[g] = [*palette[g % len(palette)], 0.85]
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)

    ext = np.asarray(entry.extents or (0.1, 0.1, 0.1))
    centre = np.array([0.0, 0.0, ext[2] / 2])
    option = mujoco.MjvOption()
    option.geomgroup[:] = 0
    option.geomgroup[0] = 1  # the floor
    option.geomgroup[COLLISION_GROUP if collision else VISUAL_GROUP] = 1
    images = []
    with mujoco.Renderer(model, size, size) as renderer:
        for _, azimuth, elevation in VIEWS:
            cam = mujoco.MjvCamera()
            cam.lookat[:] = centre
            cam.azimuth, cam.elevation = azimuth, elevation
            # Fit the bounding sphere in the 45-degree field of view with some margin.
            cam.distance = max(1.25 * np.linalg.norm(ext) / (2 * np.tan(np.radians(22.5))), 0.06)
            renderer.update_scene(data, camera=cam, scene_option=option)
            renderer.scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = False
            images.append(renderer.render().copy())
    return images


def compose(entry: ObjectEntry, images: list[NDArray[np.uint8]], collision: bool = False) -> Image.Image:
    """The views side by side under a label with name, Chinese name, size and mass (a PIL image)."""
    h, w = images[0].shape[:2]
    banner = 70
    canvas = Image.new("RGB", (w * len(images), h + banner), (255, 255, 255))
    for i, img in enumerate(images):
        canvas.paste(Image.fromarray(img), (i * w, banner))
    draw = ImageDraw.Draw(canvas)
    big = _font(ImageFont, 26)
    small = _font(ImageFont, 17)
    ext_mm = " x ".join(f"{e * 1000:.0f}" for e in (entry.extents or (0, 0, 0)))
    title = f"{entry.name}   {ext_mm} mm (x, y, z)   {entry.mass * 1000:.0f} g"
    draw.text((12, 8), title, fill=(0, 0, 0), font=big)
    sub = (f"{entry.category}, symmetry {entry.symmetry}, {len(entry.collision_paths)} convex parts"
           f"{' (shown)' if collision else ''}; colours: {', '.join(entry.colours)}; floor squares 1 cm")
    draw.text((12, 42), sub, fill=(60, 60, 60), font=small)
    for i, (view, _, _) in enumerate(VIEWS):
        draw.text((i * w + 8, banner + 6), view, fill=(30, 30, 30), font=small)
    return canvas


def _font(ImageFont, size: int):
    # DejaVu is on most Linux machines; Pillow's scalable default otherwise.
    for name in ("DejaVuSans.ttf", "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf"):
        try:
            return ImageFont.truetype(name, size)
        except OSError:
            continue
    return ImageFont.load_default(size=size)
