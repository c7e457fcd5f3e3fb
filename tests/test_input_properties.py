"""Property tests that hunt: scene files and frame folders either load or fail with the project's own error.

(a) Scene YAML: a valid scene (tabletop_explicit) mutated anywhere (numbers replaced by NaN, inf, huge,
negative, strings, None, lists; keys deleted, added or changed in type), and arbitrary text and bytes.
``load_scene`` / ``check_scene_file`` must succeed or report SceneError, never raise anything else.
(b) Frame folders: rgb.png, depth.npy and camera.json with arbitrary dtypes, shapes and values; ``read_frame``
returns a frame that satisfies the contract (finite K, rigid T, 2-D float depth matching the RGB) or raises a
SaygraspError.
"""

from __future__ import annotations

import copy
import json
import tempfile
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp
from PIL import Image

from saygrasp.core.frame_io import read_frame
from saygrasp.core.errors import SaygraspError, SceneError
from saygrasp.objects.library import ObjectLibrary
from saygrasp.sim.scene import Scene
from saygrasp.sim.scene_file import BUILTIN_SCENES_DIR, check_scene_file, load_scene, parse_scene

SETTINGS = settings(max_examples=100, deadline=None, suppress_health_check=[HealthCheck.too_slow])
LIBRARY = ObjectLibrary.builtin()
BASE_SCENE = yaml.safe_load((BUILTIN_SCENES_DIR / "tabletop_explicit.yaml").read_text())

# Values that a number (or anything) in a scene file may be replaced by.
odd_values = st.one_of(
    st.sampled_from([float("nan"), float("inf"), -float("inf"), 1e300, -1e300, 2**64, -(2**40), -1, 0, -0.0,
                     True, False, None, "", "nan", "1.5", "red", [], {}, [1, 2], [[0.5]], {"x": 1}]),
    st.floats(allow_nan=True, allow_infinity=True),
    st.integers(min_value=-(2**70), max_value=2**70),
    st.text(max_size=12),
    st.lists(st.floats(allow_nan=True, allow_infinity=True), max_size=6),
)
field_names = st.sampled_from(sorted({f for m in Scene.__mro__ for f in getattr(m, "model_fields", {})} |
                                     {"position", "quat_wxyz", "yaw_deg", "seed", "count", "region", "size",
                                      "height", "fovy_deg", "look_at", "width", "colour", "bogus"}))


def _paths(node: Any, prefix: tuple = ()) -> list[tuple]:
    """Every location in a YAML-like tree (mapping keys and list indices)."""
    out = [prefix]
    if isinstance(node, dict):
        for k, v in node.items():
            out += _paths(v, (*prefix, k))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            out += _paths(v, (*prefix, i))
    return out


def _get(node: Any, path: tuple) -> Any:
    for p in path:
        node = node[p]
    return node


@st.composite
def mutated_scenes(draw) -> Any:
    """The base scene with a few mutations: replace a value, delete a key, add a key, wrap a value."""
    doc = copy.deepcopy(BASE_SCENE)
    doc.setdefault("placement", {"layout": "packed", "seed": 0})
    doc.setdefault("table", {"size": [1.1, 1.2], "height": 0.0})
    doc.setdefault("lights", [{"position": [0.6, 0, 2], "direction": [0, 0, -1]}])
    for _ in range(draw(st.integers(1, 4))):
        paths = [p for p in _paths(doc) if p]
        if not paths:
            break
        path = draw(st.sampled_from(paths))
        parent = _get(doc, path[:-1])
        action = draw(st.sampled_from(["replace", "replace", "replace", "delete", "add", "wrap"]))
        if action == "replace":
            parent[path[-1]] = draw(odd_values)
        elif action == "delete":
            del parent[path[-1]]
        elif action == "add" and isinstance(parent, dict):
            parent[draw(field_names)] = draw(odd_values)
        elif action == "wrap":
            parent[path[-1]] = [parent[path[-1]]]
    if draw(st.integers(0, 4)):
        return doc
    return draw(st.sampled_from([[doc], "a scene", 42, None]))  # documents that are not a mapping at all


def _assert_loads_or_scene_error(path: Path) -> None:
    scene, issues = check_scene_file(path, LIBRARY)  # must never raise
    event("scene ok" if not issues else f"scene issue: {issues[0].message[:30]}")
    assert scene is not None or issues, "a file that does not parse must come with its problems"
    for issue in issues:
        assert issue.message and issue.fix
    try:
        load_scene(path, check=False)
    except SceneError as err:
        assert err.problem and err.fix
    except Exception as err:  # pragma: no cover - the failure message is the point
        pytest.fail(f"load_scene raised {type(err).__name__}: {err}")


@SETTINGS
@given(doc=mutated_scenes())
def test_mutated_scene_yaml_loads_or_reports_scene_errors(doc: Any) -> None:
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "scene.yaml"
        # allow_unicode/width: any value hypothesis makes must survive the dump.
        path.write_text(yaml.safe_dump(doc, allow_unicode=True, width=10**6), encoding="utf-8")
        _assert_loads_or_scene_error(path)


@SETTINGS
@given(data=st.one_of(st.binary(max_size=400), st.text(max_size=400).map(lambda t: t.encode("utf-8", "surrogatepass"))))
def test_arbitrary_bytes_are_a_scene_error_or_a_scene(data: bytes) -> None:
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "scene.yaml"
        path.write_bytes(data)
        _assert_loads_or_scene_error(path)


@SETTINGS
@given(text=st.text(alphabet=st.sampled_from(list("{}[]:-,&*!|>'\"#? \n\tab1.e+")), max_size=200))
def test_yaml_punctuation_soup_is_parsed_or_refused(text: str) -> None:
    try:
        parse_scene(text)
    except SceneError as err:
        assert err.problem
    except Exception as err:  # pragma: no cover
        pytest.fail(f"parse_scene raised {type(err).__name__}: {err}")


# --------------------------------------------------------------------------- frame folders

W, H = 8, 6


def _good_camera() -> dict:
    f = 6.0
    return {"K": [[f, 0, (W - 1) / 2], [0, f, (H - 1) / 2], [0, 0, 1]], "width": W, "height": H,
            "T_world_cam": np.eye(4).tolist()}


json_values = st.recursive(
    st.one_of(st.none(), st.booleans(), st.integers(-(2**70), 2**70), st.floats(allow_nan=True, allow_infinity=True),
              st.text(max_size=5)),
    lambda inner: st.one_of(st.lists(inner, max_size=5), st.dictionaries(st.text(max_size=4), inner, max_size=3)),
    max_leaves=20,
)
camera_keys = st.sampled_from(["K", "T_world_cam", "T_world_base", "width", "height", "depth_scale", "joints",
                               "robot", "camera"])


@st.composite
def camera_docs(draw) -> Any:
    doc = _good_camera()
    for _ in range(draw(st.integers(0, 3))):
        key = draw(camera_keys)
        action = draw(st.sampled_from(["replace", "delete", "poke"]))
        if action == "delete":
            doc.pop(key, None)
        elif action == "poke" and isinstance(doc.get(key), list) and doc[key]:
            rows = doc[key]
            i = draw(st.integers(0, len(rows) - 1))
            if isinstance(rows[i], list) and rows[i]:
                rows[i][draw(st.integers(0, len(rows[i]) - 1))] = draw(json_values)
            else:
                rows[i] = draw(json_values)
        else:
            doc[key] = draw(json_values)
    return doc if draw(st.integers(0, 9)) else draw(json_values)


dtypes = st.one_of(hnp.floating_dtypes(), hnp.integer_dtypes(), hnp.unsigned_integer_dtypes(), hnp.boolean_dtypes(),
                   hnp.complex_number_dtypes(), hnp.byte_string_dtypes(max_len=3), hnp.unicode_string_dtypes(max_len=3),
                   hnp.datetime64_dtypes())
depth_shapes = st.one_of(st.just((H, W)), st.just((H, W, 1)), st.just((H, W, 3)), st.just((W, H)),
                         hnp.array_shapes(min_dims=0, max_dims=4, min_side=0, max_side=7))


@st.composite
def depth_arrays(draw) -> np.ndarray:
    dtype = draw(st.one_of(st.just(np.dtype(np.float32)), st.just(np.dtype(np.float64)), dtypes))
    shape = draw(depth_shapes)
    return draw(hnp.arrays(dtype, shape))


@st.composite
def rgb_images(draw) -> Image.Image:
    mode = draw(st.sampled_from(["RGB", "RGB", "RGBA", "L", "P", "I;16", "I", "F", "1", "LA", "CMYK"]))
    w, h = draw(st.sampled_from([(W, H), (W, H), (H, W), (1, 1), (W + 1, H)]))
    return Image.new(mode, (w, h), color=draw(st.integers(0, 255)))


@pytest.mark.slow
@SETTINGS
@given(broken=st.sampled_from(["nothing", "camera", "depth", "rgb", "all"]), data=st.data())
def test_frame_folders_read_as_valid_frames_or_raise_saygrasp_errors(broken: str, data) -> None:
    # One part broken at a time (or all, or none) so that every loader's checks are reached, and good frames are read.
    camera = data.draw(camera_docs()) if broken in ("camera", "all") else _good_camera()
    depth = (data.draw(depth_arrays()) if broken in ("depth", "all")
             else data.draw(hnp.arrays(np.float32, (H, W), elements=st.floats(-1, 5, width=32) | st.just(np.nan))))
    rgb = data.draw(rgb_images()) if broken in ("rgb", "all") else Image.new("RGB", (W, H))
    rgb_bytes = data.draw(st.one_of(st.none(), st.binary(max_size=64))) if broken in ("rgb", "all") else None
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        (folder / "camera.json").write_text(json.dumps(camera))  # NaN/Infinity literals included
        np.save(folder / "depth.npy", depth, allow_pickle=False)
        if rgb_bytes is not None:
            (folder / "rgb.png").write_bytes(rgb_bytes)
        elif rgb.mode in ("CMYK", "F", "I"):  # PNG cannot hold these: a TIFF named rgb.png (Pillow reads the content)
            rgb.save(folder / "rgb.png", format="TIFF")
        else:
            rgb.save(folder / "rgb.png")
        try:
            frame, info = read_frame(folder)
        except SaygraspError as err:
            assert err.problem and err.fix
            event(f"refused: {err.problem.replace(str(folder), '')[:40]}")
            return
        except Exception as err:  # pragma: no cover
            pytest.fail(f"read_frame raised {type(err).__name__}: {err}")
        event("frame read")
        _assert_frame_contract(frame)
        assert np.asarray(info.T_world_base).shape == (4, 4) and np.isfinite(info.T_world_base).all()
        assert info.joints is None or (info.joints.ndim == 1 and np.isfinite(info.joints).all())


@pytest.mark.slow
@SETTINGS
@given(depth=hnp.arrays(st.sampled_from([np.dtype("uint16"), np.dtype("int32"), np.dtype("uint8")]),
                        st.sampled_from([(H, W), (H, W), (W, H)])),
       scale=st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.just(0.001), st.text(max_size=3), st.none()))
def test_depth_png_reads_or_raises(depth: np.ndarray, scale: Any) -> None:
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        cam = _good_camera()
        if scale is not None:
            cam["depth_scale"] = scale
        (folder / "camera.json").write_text(json.dumps(cam))
        Image.new("RGB", (W, H)).save(folder / "rgb.png")
        # 32-bit integers do not fit a PNG: a TIFF under the name (Pillow reads the content, as a user's file would be).
        Image.fromarray(depth).save(folder / "depth.png", format="TIFF" if depth.dtype.itemsize == 4 else "PNG")
        try:
            frame, _ = read_frame(folder)
        except SaygraspError:
            return
        _assert_frame_contract(frame)


def _assert_frame_contract(frame) -> None:
    assert frame.rgb.dtype == np.uint8 and frame.rgb.ndim == 3 and frame.rgb.shape[2] == 3
    assert frame.depth.ndim == 2 and frame.depth.dtype.kind == "f" and frame.depth.shape == frame.rgb.shape[:2]
    assert (frame.intrinsics.width, frame.intrinsics.height) == frame.depth.shape[::-1]
    assert np.isfinite(frame.K).all() and frame.K[0, 0] > 0 and frame.K[1, 1] > 0
    T = frame.T_world_cam
    assert np.isfinite(T).all() and np.allclose(T[:3, :3].T @ T[:3, :3], np.eye(3), atol=1e-6)
    assert np.linalg.det(T[:3, :3]) > 0 and np.allclose(T[3], [0, 0, 0, 1])
    d = frame.depth[np.isfinite(frame.depth)]
    assert d.size > 0 and (d > 0).all(), "every depth value is a positive reading or NaN"
