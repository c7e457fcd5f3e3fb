import numpy as np
import pytest

from saygrasp.cli import main
from saygrasp.core.camera import CameraIntrinsics
from saygrasp.core.spatial import SpeakerFrame
from saygrasp.core.transforms import apply, invert, look_at, make_transform, matrix_to_quat_wxyz, quat_wxyz_to_matrix, rot_z


def test_invert_round_trip():
    T = make_transform(rot_z(0.7), [0.1, -0.2, 0.3])
    pts = np.random.default_rng(0).normal(size=(5, 3))
    np.testing.assert_allclose(apply(invert(T), apply(T, pts)), pts, atol=1e-12)


def test_quaternion_round_trip():
    R = rot_z(1.1)
    np.testing.assert_allclose(quat_wxyz_to_matrix(matrix_to_quat_wxyz(R)), R, atol=1e-12)


def test_look_at_points_optical_axis_at_target():
    T = look_at([1.0, 0.0, 1.0], [0.0, 0.0, 0.0])
    z_world = T[:3, 2]
    np.testing.assert_allclose(z_world, -np.array([1.0, 0.0, 1.0]) / np.sqrt(2), atol=1e-12)
    # OpenCV: image y (down) points toward world -z as far as it can.
    assert T[:3, 1] @ np.array([0, 0, 1.0]) < 0


def test_intrinsics_from_fovy_square_pixels():
    K = CameraIntrinsics.from_fovy(np.deg2rad(60), 640, 480)
    assert K.fx == K.fy
    assert K.fy == pytest.approx(240 / np.tan(np.deg2rad(30)))


def test_speaker_left_is_world_minus_y_by_default():
    frame = SpeakerFrame()
    assert frame.leftness(np.array([[0, -1.0, 0], [0, 1.0, 0]])).argmax() == 0
    assert SpeakerFrame.robot_view().leftness(np.array([[0, -1.0, 0], [0, 1.0, 0]])).argmax() == 1


def test_cli_without_command_prints_help(capsys):
    assert main([]) == 2
    assert "saygrasp" in capsys.readouterr().out


def test_atomic_directory_keeps_previous_run_on_failure(tmp_path):
    from saygrasp.core.io import atomic_directory, atomic_write_json

    out = tmp_path / "run"
    with atomic_directory(out) as d:
        atomic_write_json(d / "result.json", {"a": np.float32(1.5), "b": np.arange(2)})
    assert (out / "result.json").read_text().count("1.5") == 1
    with pytest.raises(RuntimeError):
        with atomic_directory(out) as d:
            (d / "partial.txt").write_text("half")
            raise RuntimeError("interrupted")
    assert sorted(p.name for p in out.iterdir()) == ["result.json"]
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]


def test_rotation_vector_matches_rot_z_and_keeps_its_axis():
    from saygrasp.core.transforms import rot_z, rotvec_to_matrix

    assert np.allclose(rotvec_to_matrix([0.0, 0.0, 0.7]), rot_z(0.7))
    axis = np.array([1.0, 2.0, -0.5]) / np.linalg.norm([1.0, 2.0, -0.5])
    R = rotvec_to_matrix(1.3 * axis)
    assert np.allclose(R @ axis, axis) and np.allclose(R @ R.T, np.eye(3))
    assert np.allclose(rotvec_to_matrix(np.zeros(3)), np.eye(3))


def test_turn_about_keeps_the_point_on_its_axis_and_turns_everything_else_about_it():
    from saygrasp.core.transforms import apply, rotvec_to_matrix, turn_about

    point, rotvec = np.array([0.4, -0.2, 0.1]), np.array([0.0, 0.0, np.pi / 2])
    T = turn_about(rotvec, point)
    assert np.allclose(apply(T, point[None])[0], point)
    assert np.allclose(T[:3, :3], rotvec_to_matrix(rotvec))
    assert np.allclose(apply(T, (point + [0.1, 0.0, 0.3])[None])[0], point + [0.0, 0.1, 0.3])
