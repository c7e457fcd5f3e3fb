"""app.place's pick-and-place search: a grasp must suit both the pick and the put-down, so a
put-down that cannot be planned sends the search to the next grasp, up to a limit, and some
failures (nothing to put it on, no free space) end it at once."""

from __future__ import annotations

import ast
from dataclasses import dataclass
from pathlib import Path

import pytest

from saygrasp.app.place import MAX_PLACE_TRIES, plan_pick_and_place
from saygrasp.core.errors import MotionError


@dataclass(frozen=True)
class Pick:  # what the search reads of a PickPlan: which candidate it used
    grasp_index: int


def _search(candidates, fails_for, first=0):
    """Run the search where the put-down fails for the grasps in ``fails_for`` (index -> problem)."""
    replanned, placed = [], []

    def replan(remaining):
        replanned.append(list(remaining))
        return Pick(0)  # the planner numbers from the start of what it was given

    def place(pick):
        placed.append(pick.grasp_index)
        if pick.grasp_index in fails_for:
            raise MotionError(fails_for[pick.grasp_index])
        return f"place with grasp {pick.grasp_index}"

    return plan_pick_and_place(Pick(first), candidates, replan, place), replanned, placed


def test_the_first_pick_that_can_also_put_down_wins():
    (pick, place), replanned, placed = _search(list("abcde"), {0: "out of reach", 1: "collides"})
    assert pick.grasp_index == 2 and place == "place with grasp 2"
    assert placed == [0, 1, 2]
    assert replanned == [list("bcde"), list("cde")]  # each replan starts after the pick that failed


def test_nothing_to_put_it_on_ends_the_search_at_once():
    with pytest.raises(MotionError) as err:
        _search(list("abc"), {0: "I can't see the plate to put it on"})
    assert err.value.problem == "grasp 0: I can't see the plate to put it on"


def test_the_search_gives_up_after_its_tries_and_names_each_failure():
    fails = {i: f"problem {i}" for i in range(10)}
    with pytest.raises(MotionError) as err:
        _search(list("abcdefghij"), fails)
    assert err.value.problem == "; ".join(f"grasp {i}: problem {i}" for i in range(MAX_PLACE_TRIES))


def test_no_candidates_left_ends_the_search():
    with pytest.raises(MotionError) as err:
        _search(list("ab"), {0: "x", 1: "y"})
    assert err.value.problem == "grasp 0: x; grasp 1: y"


def test_the_product_never_imports_evaluation():
    """app/ is the product and eval/ is built on it: no module of app/ imports eval/ (at any depth)."""
    app = Path(__file__).resolve().parents[1] / "src" / "saygrasp" / "app"
    for path in app.glob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            names = ([a.name for a in node.names] if isinstance(node, ast.Import)
                     else [node.module or ""] if isinstance(node, ast.ImportFrom) else [])
            assert not any(n.startswith("saygrasp.eval") for n in names), path.name
