"""find_place_pose: free spots that match the destination, and refusals when there are none."""

import numpy as np
import pytest

from saygrasp.core.spatial import SpeakerFrame
from saygrasp.grasp.placement import Footprint, PlaceReference, PlacementError, TableExtent, find_place_pose
from saygrasp.grasp.synthetic import STANDIN_SHAPES
from saygrasp.core.command import Destination, NounPhrase

TABLE = TableExtent(height=0.0)
CUP = Footprint(radius=0.04, height=0.1)
MUG = PlaceReference("mug", np.array([0.5, 0.0, 0.05]), 0.045, 0.095)


def _cylinder_points(centre, radius, height, n=800, seed=0):
    rng = np.random.default_rng(seed)
    a = rng.uniform(0, 2 * np.pi, n)
    z = rng.uniform(0.0, height, n)
    return np.column_stack([centre[0] + radius * np.cos(a), centre[1] + radius * np.sin(a), z])


def _dest(kind, ref="mug"):
    return Destination(kind, NounPhrase(ref) if ref else None, words=f"{kind} {ref or 'me'}")


@pytest.mark.parametrize("kind, axis, sign", [("left_of", 1, -1), ("right_of", 1, 1), ("in_front_of", 0, 1), ("behind", 0, -1)])
def test_relations_to_a_reference_follow_the_speaker_directions(kind, axis, sign):
    scene = _cylinder_points(MUG.center, MUG.radius, 0.095)
    T = find_place_pose(_dest(kind), CUP, scene, TABLE, [MUG])
    offset = T[:3, 3] - MUG.center
    # Speaker's left is world -y, "in front" is toward the speaker at +x.
    assert sign * offset[axis] >= MUG.radius + CUP.radius
    assert abs(offset[1 - axis]) <= abs(offset[axis])
    assert np.hypot(*offset[:2]) < MUG.radius + CUP.radius + 0.06  # next to it, not across the table
    assert T[2, 3] == pytest.approx(0.005)


def test_robot_view_flips_left_and_right():
    T = find_place_pose(_dest("left_of"), CUP, None, TABLE, [MUG], SpeakerFrame.robot_view())
    assert T[1, 3] > MUG.center[1]


def test_next_to_keeps_a_gap_but_stays_close():
    scene = _cylinder_points(MUG.center, MUG.radius, 0.095)
    T = find_place_pose(_dest("near"), CUP, scene, TABLE, [MUG])
    d = np.linalg.norm(T[:2, 3] - MUG.center[:2])
    assert MUG.radius + CUP.radius + 0.015 <= d <= MUG.radius + CUP.radius + 0.05


def test_in_front_of_me_is_the_free_spot_closest_to_the_speaker():
    T = find_place_pose(_dest("in_front_of", ref=None), CUP, None, TABLE)
    assert T[0, 3] >= 0.7  # as close to the speaker (+x) as the reach allows
    # Something already there: the spot moves aside, still in front.
    blocker = _cylinder_points([T[0, 3], T[1, 3]], 0.05, 0.1)
    T2 = find_place_pose(_dest("in_front_of", ref=None), CUP, blocker, TABLE)
    assert np.linalg.norm(T2[:2, 3] - T[:2, 3]) >= 0.05 + CUP.radius
    assert np.min(np.linalg.norm(blocker[:, :2] - T2[:2, 3], axis=1)) >= CUP.radius + 0.015


def test_on_the_plate_goes_on_its_top_and_avoids_what_is_on_it():
    plate = PlaceReference("plate", np.array([0.55, 0.2, 0.01]), 0.11, 0.021)
    T = find_place_pose(_dest("on", "plate"), CUP, None, TABLE, [plate])
    np.testing.assert_allclose(T[:2, 3], plate.center[:2], atol=0.011)
    assert T[2, 3] == pytest.approx(plate.top + 0.005)
    lemon = _cylinder_points([0.61, 0.2], 0.02, 0.07)  # already on the plate, off-centre
    T2 = find_place_pose(_dest("on", "plate"), CUP, lemon, TABLE, [plate])
    assert np.min(np.linalg.norm(lemon[:, :2] - T2[:2, 3], axis=1)) >= CUP.radius + 0.015
    assert np.linalg.norm(T2[:2, 3] - plate.center[:2]) <= plate.radius
    assert T2[0, 3] < plate.center[0]  # moved away from the lemon


def test_between_two_objects():
    bowl = PlaceReference("bowl", np.array([0.5, 0.25, 0.03]), 0.075, 0.06)
    T = find_place_pose(Destination("between", NounPhrase("mug")), CUP, None, TABLE, [MUG, bowl])
    np.testing.assert_allclose(T[:2, 3], (MUG.center[:2] + bowl.center[:2]) / 2, atol=0.011)


def test_full_table_is_refused_with_a_reason():
    xs, ys = np.meshgrid(np.arange(0.2, 0.9, 0.02), np.arange(-0.5, 0.5, 0.02))
    clutter = np.column_stack([xs.ravel(), ys.ravel(), np.full(xs.size, 0.05)])
    for dest, refs in ((_dest("in_front_of", ref=None), []), (_dest("left_of"), [MUG]), (_dest("near"), [MUG])):
        with pytest.raises(PlacementError, match="no free spot") as err:
            find_place_pose(dest, CUP, clutter, TABLE, refs)
        assert err.value.fix


def test_full_plate_and_too_small_plate_are_refused():
    plate = PlaceReference("plate", np.array([0.55, 0.2, 0.01]), 0.11, 0.021)
    xs, ys = np.meshgrid(np.arange(0.44, 0.66, 0.02), np.arange(0.09, 0.31, 0.02))
    heap = np.column_stack([xs.ravel(), ys.ravel(), np.full(xs.size, 0.06)])
    with pytest.raises(PlacementError, match="plate has no free space"):
        find_place_pose(_dest("on", "plate"), CUP, heap, TABLE, [plate])
    saucer = PlaceReference("saucer", np.array([0.55, 0.2, 0.01]), 0.02, 0.015)
    with pytest.raises(PlacementError, match="does not fit on the saucer"):
        find_place_pose(_dest("on", "saucer"), CUP, None, TABLE, [saucer])


def test_bad_destinations():
    with pytest.raises(PlacementError, match="no destination"):
        find_place_pose(None, CUP, None, TABLE)
    with pytest.raises(PlacementError, match="reference object"):
        find_place_pose(_dest("left_of"), CUP, None, TABLE, [])
    with pytest.raises(PlacementError, match="footprint"):
        find_place_pose(_dest("in_front_of", ref=None), Footprint(0.0, 0.1), None, TABLE)


def test_footprint_from_a_library_style_mesh():
    fp = Footprint.from_mesh(STANDIN_SHAPES["can"]())
    assert fp.radius == pytest.approx(0.033, abs=1e-3)
    assert fp.height == pytest.approx(0.122, abs=1e-6)


def test_a_lying_object_is_put_down_lying_as_it_was_picked():
    from saygrasp.core.transforms import apply
    from saygrasp.grasp.synthetic import resting_poses

    mesh = STANDIN_SHAPES["bottle"]()
    T_pick = resting_poses(mesh)["lying_x"]
    fp = Footprint.from_mesh(mesh, T_pick[:3, :3])
    assert fp.height == pytest.approx(0.068, abs=1e-3) and fp.radius > 0.11  # lying: low and long
    T = find_place_pose(_dest("in_front_of", ref=None), fp, None, TABLE)
    np.testing.assert_allclose(T[:3, :3], T_pick[:3, :3], atol=1e-12)  # no turning over in the hand
    v = apply(T, np.asarray(mesh.vertices))
    assert v[:, 2].min() == pytest.approx(0.005, abs=1e-9)
    # The footprint centre is the chosen spot: on the grid, reachable, toward the speaker.
    centre = (v[:, :2].min(axis=0) + v[:, :2].max(axis=0)) / 2
    np.testing.assert_allclose(centre, T[:2, 3] - fp.offset[:2], atol=1e-12)
    assert 0.30 <= np.linalg.norm(centre) <= 0.78 and centre[0] > 0.6


def test_table_outline_and_reference_from_observations():
    class Plane:  # perception's TablePlane carries height and hull_xy
        height = 0.02
        hull_xy = np.array([[0.3, -0.3], [0.7, -0.3], [0.7, 0.3], [0.3, 0.3]])

    table = TableExtent.from_plane(Plane())
    T = find_place_pose(_dest("in_front_of", ref=None), CUP, None, table)
    assert T[0, 3] <= 0.7 - CUP.radius - 0.01 + 1e-9 and T[2, 3] == pytest.approx(0.025)
    mug = PlaceReference.from_points("mug", _cylinder_points([0.5, 0.1], 0.045, 0.095))
    assert mug.radius == pytest.approx(0.045, abs=0.003) and mug.top == pytest.approx(0.095, abs=0.002)
    T = find_place_pose(_dest("right_of"), CUP, None, table, [mug])
    assert T[1, 3] > 0.1 + 0.045 + 0.04 and T[1, 3] <= 0.3 - CUP.radius - 0.01 + 1e-9
    with pytest.raises(PlacementError, match="no free spot"):
        # Right of a mug at the table's right edge: no room.
        edge = PlaceReference("mug", np.array([0.5, 0.26, 0.05]), 0.045, 0.095)
        find_place_pose(_dest("right_of"), CUP, None, table, [edge])
