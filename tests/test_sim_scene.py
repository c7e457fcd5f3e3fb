"""Scene files: structure and meaning errors with file:line, defaults, camera geometry, colours."""

from __future__ import annotations

import textwrap
from pathlib import Path

import numpy as np
import pytest

from saygrasp.core.errors import SceneError
from saygrasp.objects.library import ObjectLibrary
from saygrasp.sim.camera import CV_TO_MJ, mujoco_camera_rotation, opencv_T_world_cam, project_points
from saygrasp.core.colours import COLOURS, colour_rgba, nearest_colour_name
from saygrasp.sim.scene import CameraSpec
from saygrasp.sim.scene_file import check_scene_file, load_scene, parse_scene
from saygrasp.sim.footprint import footprint_overlap, object_footprint


def _write(tmp_path: Path, text: str, name: str = "scene.yaml") -> Path:
    p = tmp_path / name
    p.write_text(textwrap.dedent(text).lstrip("\n"))
    return p


def _issues(path: Path, library: ObjectLibrary) -> list:
    scene, issues = check_scene_file(path, library)
    return issues


def test_defaults_robot_table_camera():
    scene = parse_scene("{}")
    assert scene.robot is not None and scene.robot.name == "panda"
    np.testing.assert_allclose(scene.robot.T_world_base, np.eye(4))
    assert scene.table.height == 0.0
    assert scene.table.contains_xy(np.array([0.0, 0.0]))  # the robot base stands on the table
    cam = scene.cameras[0]
    assert (cam.width, cam.height) == (640, 480) and cam.position == (1.2, 0.0, 0.75)


def test_default_camera_image_left_is_world_minus_y():
    cam = CameraSpec(look_at=(0.5, 0.0, 0.0))
    uv, z = project_points(cam.T_world_cam, cam.fovy_deg, cam.width, cam.height, [[0.5, -0.2, 0.0], [0.5, 0.2, 0.0], [0.5, 0.0, 0.0]])
    assert np.all(z > 0)
    assert uv[0, 0] < uv[2, 0] < uv[1, 0]  # speaker's left (world -y) is image left
    np.testing.assert_allclose(uv[2], [(640 - 1) / 2, (480 - 1) / 2], atol=1e-6)  # look_at lands in the centre


def test_opencv_mujoco_camera_conversion_round_trip():
    cam = CameraSpec(position=(1.0, 0.3, 0.8), look_at=(0.4, -0.1, 0.0))
    T = cam.T_world_cam
    R_mj = mujoco_camera_rotation(T)
    # MuJoCo cameras look along -z: the MuJoCo -z axis must be the OpenCV +z (optical) axis.
    np.testing.assert_allclose(-R_mj[:, 2], T[:3, 2], atol=1e-12)
    np.testing.assert_allclose(R_mj[:, 1], -T[:3, 1], atol=1e-12)  # MuJoCo y up = OpenCV -y
    np.testing.assert_allclose(opencv_T_world_cam(T[:3, 3], R_mj), T, atol=1e-12)
    np.testing.assert_allclose(CV_TO_MJ @ CV_TO_MJ, np.eye(3))


def test_colours_names_and_rgba():
    assert set(COLOURS) >= {"red", "green", "blue", "yellow", "orange", "purple", "pink", "white", "black", "grey", "brown"}
    assert colour_rgba("Gray") == COLOURS["grey"]
    assert colour_rgba([1, 0, 0]) == (1.0, 0.0, 0.0, 1.0)
    assert nearest_colour_name([0.9, 0.1, 0.1]) == "red"
    with pytest.raises(SceneError):
        colour_rgba("reddish")
    with pytest.raises(SceneError):
        colour_rgba([2, 0, 0])


def test_malformed_yaml_reports_line(tmp_path, library):
    p = _write(tmp_path, """
    robot:
      name: panda
    objects:
      - name: apple
        position: [0.5, 0.0
      - name: can
    """)
    issues = _issues(p, library)
    assert len(issues) == 1 and "malformed YAML" in issues[0].message
    assert issues[0].line in (5, 6)
    assert str(issues[0]).startswith(f"{p}:{issues[0].line}: ") and "Fix:" in str(issues[0])


def test_unknown_field_with_line_and_suggestion(tmp_path, library):
    p = _write(tmp_path, """
    table:
      height: 0.0
      colur: brown
    """)
    (issue,) = _issues(p, library)
    assert issue.line == 3 and issue.field == "table.colur"
    assert "'colour'" in issue.fix


def test_wrong_type_and_range_with_line(tmp_path, library):
    p = _write(tmp_path, """
    robot: {name: kuka}
    cameras:
      - name: front
        position: [1.2, 0, 0.75]
        look_at: [0.5, 0, 0]
        width: lots
    """)
    issues = _issues(p, library)
    by_field = {i.field: i for i in issues}
    assert by_field["robot.name"].line == 1 and "panda" in by_field["robot.name"].message
    assert by_field["cameras.0.width"].line == 6


def test_unknown_object_name_suggests_closest(tmp_path, library):
    p = _write(tmp_path, """
    objects:
      - name: aple
        position: [0.5, 0.0]
    """)
    (issue,) = _issues(p, library)
    assert issue.line == 2 and issue.field == "objects.0.name"
    assert "aple" in issue.message and "'apple'" in issue.fix
    with pytest.raises(SceneError) as err:
        load_scene(p, library)
    assert f"{p}:2" in err.value.problem


def test_missing_and_broken_mesh(tmp_path, library):
    (tmp_path / "broken.obj").write_text("this is not a mesh\nv 1 2\n")
    p = _write(tmp_path, """
    objects:
      - mesh: meshes/nothing_here.obj
        position: [0.5, 0.0]
      - mesh: broken.obj
        position: [0.5, 0.2]
    """)
    issues = _issues(p, library)
    assert [i.line for i in issues] == [2, 4]
    assert "does not exist" in issues[0].message
    assert "broken.obj" in issues[1].message


def test_user_mesh_file_in_millimetres_is_refused_and_metres_accepted(tmp_path, library):
    import trimesh

    trimesh.creation.box([40.0, 40.0, 40.0]).export(tmp_path / "mm_box.stl")
    trimesh.creation.box([0.04, 0.04, 0.04]).export(tmp_path / "m_box.stl")  # centred at the origin: re-centred on load
    p = _write(tmp_path, """
    objects:
      - {mesh: mm_box.stl, position: [0.5, 0.0]}
      - {mesh: m_box.stl, position: [0.5, 0.2]}
    """)
    issues = _issues(p, library)
    assert len(issues) == 1 and issues[0].line == 2
    # The fix says how to scale it (the library guesses the unit from the size).
    assert "metres" in issues[0].fix and "divide" in issues[0].fix


def test_objects_inside_each_other(tmp_path, library):
    p = _write(tmp_path, """
    objects:
      - {name: can, position: [0.5, 0.0]}
      - {name: apple, position: [0.5, 0.03]}
      - {name: toy_block, position: [0.5, 0.2]}
    """)
    (issue,) = _issues(p, library)
    assert issue.line == 3 and "inside" in issue.message and "can" in issue.message


def test_stacked_objects_are_not_overlapping(tmp_path, library):
    h = float(library.mesh("toy_block_large").vertices[:, 2].max())
    p = _write(tmp_path, f"""
    objects:
      - {{name: toy_block_large, position: [0.5, 0.0]}}
      - {{name: toy_block, position: [0.5, 0.0, {h + 0.001}]}}
    """)
    assert _issues(p, library) == []


def test_object_off_the_table_and_into_it(tmp_path, library):
    p = _write(tmp_path, """
    objects:
      - {name: apple, position: [2.0, 0.0]}
      - {name: can, position: [0.5, 0.59]}
      - {name: toy_block, position: [0.4, 0.0, -0.02]}
    """)
    issues = _issues(p, library)
    msgs = {i.line: i.message for i in issues}
    assert "off the table" in msgs[2]
    assert "over the table edge" in msgs[3]
    assert "into the table" in msgs[4]


def test_camera_looking_away(tmp_path, library):
    p = _write(tmp_path, """
    cameras:
      - name: front
        position: [1.2, 0, 0.75]
        look_at: [3.0, 0, 0.75]
    """)
    (issue,) = _issues(p, library)
    assert issue.line == 4 and issue.field == "cameras.0.look_at" and "does not see the table" in issue.message


def test_unposed_object_without_rule_and_bad_region(tmp_path, library):
    p = _write(tmp_path, """
    objects:
      - name: apple
    """)
    (issue,) = _issues(p, library)
    assert issue.line == 2 and "placement" in issue.fix
    p = _write(tmp_path, """
    objects:
      - name: apple
    placement:
      layout: packed
      region: [0.3, -0.3, 3.0, 0.3]
    """, "region.yaml")
    (issue,) = _issues(p, library)
    assert issue.line == 5 and issue.field == "placement.region"


def test_good_scene_loads(tmp_path, library):
    p = _write(tmp_path, """
    robot: {name: ur5e, yaw_deg: 0}
    table: {size: [1.0, 1.2], colour: brown}
    cameras:
      - {name: front, position: [1.2, 0, 0.75], look_at: [0.5, 0, 0], fovy_deg: 45}
      - {name: top, position: [0.5, 0, 1.2], quat_wxyz: [0, 1, 0, 0]}
    objects:
      - {name: apple, colour: red, position: [0.5, -0.1], yaw_deg: 30}
      - {name: can, colour: [0.1, 0.2, 0.9], instance: my_can}
    placement: {layout: packed, seed: 3, count: 4}
    """)
    scene = load_scene(p, library)
    assert scene.robot.name == "ur5e" and len(scene.objects) == 2
    assert scene.camera("top").T_world_cam[2, 2] == pytest.approx(-1.0)  # looking straight down


def test_footprint_overlap_separating_axes():
    box = np.array([[x, y, z] for x in (-0.05, 0.05) for y in (-0.05, 0.05) for z in (0, 0.1)])
    a = object_footprint(box, np.eye(3), np.zeros(3))
    b = object_footprint(box, np.eye(3), np.array([0.09, 0.0, 0.0]))
    c = object_footprint(box, np.eye(3), np.array([0.12, 0.0, 0.0]))
    assert footprint_overlap(a, b) == pytest.approx(0.01)
    assert footprint_overlap(a, c) == pytest.approx(-0.02)
    # Rotated 45 degrees, a box at 0.125 (just beyond corner reach 0.05 * sqrt 2 + 0.05) is clear.
    from saygrasp.core.transforms import rot_z

    d = object_footprint(box, rot_z(np.pi / 4), np.array([0.125, 0.0, 0.0]))
    assert footprint_overlap(a, d) < 0


def test_duplicate_instance_names(tmp_path, library):
    p = _write(tmp_path, """
    objects:
      - {name: apple, instance: a, position: [0.5, 0.0]}
      - {name: can, instance: a, position: [0.5, 0.2]}
    """)
    (issue,) = _issues(p, library)
    assert issue.line == 3 and issue.field == "objects.1.instance"


def test_packed_rule_that_cannot_fit(tmp_path, library):
    p = _write(tmp_path, """
    robot: null
    placement:
      layout: packed
      count: 12
      region: [0.4, -0.06, 0.5, 0.06]
    """)
    (issue,) = _issues(p, library)
    assert issue.line == 3 and issue.field == "placement" and "cannot fit" in issue.message
