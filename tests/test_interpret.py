"""Hear with the eyes (app/interpret.py): a spoken command that names what is not on the table is
weighed against the readings that sound alike and are there."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np
import pytest

from saygrasp.app.interpret import (
    Evidence,
    SceneWeights,
    check_in_scene,
    checkable,
    decide,
    gather_evidence,
    in_view,
    names_unknown,
)
from saygrasp.language.parse import parse
from saygrasp.perception.colour import NAMES
from saygrasp.perception.seen import SeenObjects
from saygrasp.speech.hearing import Hypothesis
from saygrasp.speech.transcript import Transcript

WEIGHTS = SceneWeights(in_view=0.3, missing=0.1, adopt_nats=1.0, ask_nats=4.0, rival_nats=2.0)


class FakeHearing:
    """Sound-alikes and log p(text | audio) as given; counts what was scored."""

    def __init__(self, alikes: list[str], logprobs: dict[str, float]) -> None:
        self.alikes, self.logprobs, self.scored = alikes, logprobs, []

    def sound_alikes(self, text: str) -> list[str]:
        return list(self.alikes)

    def score(self, texts: list[str], prompted: bool = True) -> list[Hypothesis]:
        self.scored += texts
        return [Hypothesis(t, self.logprobs[t]) for t in texts]


def _table(library, *objects: tuple[str, str]) -> SeenObjects:
    """A table holding these (library name, colour) objects, each recognised for sure."""
    names = tuple(library.names())
    p = np.zeros((len(objects), len(names)))
    shares = np.zeros((len(objects), len(NAMES)))
    for i, (name, colour) in enumerate(objects):
        p[i, names.index(name)] = 0.9
        shares[i, NAMES.index(colour)] = 0.8
    return SeenObjects(names, p, shares, np.zeros((len(objects), 3)), 0.35)


def _heard(text: str, hearing: FakeHearing) -> Transcript:
    return Transcript(text, "en", 1.0, 0.9, hearing=hearing)


def _check(library, heard: str, alikes: dict[str, float], table: SeenObjects):
    hearing = FakeHearing(list(alikes), {heard: -10.0, **alikes})
    read = lambda t: parse(t, library)  # noqa: E731
    return check_in_scene(_heard(heard, hearing), read(heard), table, read, WEIGHTS), hearing


def test_what_is_on_the_table_costs_nothing(library):
    checked, hearing = _check(library, "pick up the ball", {"pick up the bowl": -9.0}, _table(library, ("ball", "red")))
    assert checked.outcome == "kept" and hearing.scored == []


def test_the_sound_alike_on_the_table_is_taken_when_the_audio_fits_it_as_well(library):
    table = _table(library, ("ball", "red"), ("mug", "blue"))
    checked, _ = _check(library, "pick up the bowl", {"pick up the ball": -10.5, "pick up the boat": -9.0}, table)
    assert checked.outcome == "adopted" and checked.command.target.object_names[0].startswith("ball")
    assert checked.text == "pick up the ball"


def test_a_sound_alike_the_audio_fits_less_well_is_asked_about(library):
    table = _table(library, ("ball", "red"))
    checked, _ = _check(library, "pick up the bowl", {"pick up the ball": -12.5}, table)
    assert checked.outcome == "ask" and "bowl" in checked.question and "ball" in checked.question
    assert checked.command.target.object_names == ("bowl",)  # nothing acted on


def test_two_readings_on_the_table_that_fit_alike_are_both_named(library):
    table = _table(library, ("ball", "red"), ("bowl", "white"))
    checked, _ = _check(library, "pick up the bottle", {"pick up the ball": -10.2, "pick up the bowl": -10.4}, table)
    assert checked.outcome == "ask" and "ball" in checked.question and "bowl" in checked.question


def test_a_reading_the_audio_does_not_support_is_not_taken(library):
    table = _table(library, ("ball", "red"))
    checked, _ = _check(library, "pick up the bowl", {"pick up the ball": -20.0}, table)
    assert checked.outcome == "kept" and checked.command.target.object_names == ("bowl",)


@pytest.mark.parametrize("colour,expected", [("red", True), ("green", False)])
def test_the_said_colour_must_be_in_view_too(library, colour, expected):
    table = _table(library, ("apple", "red"))
    assert (in_view(parse(f"pick up the {colour} apple", library), table) >= WEIGHTS.in_view) == expected


def test_the_numbers_load_from_their_file():
    """interpret.json holds what scripts/fit_interpret.py wrote: the weights, the score and the fit's
    own record (its command, and the held-out runs it was checked on)."""
    from dataclasses import asdict
    from importlib import resources

    data = json.loads(resources.files("saygrasp.app").joinpath("interpret.json").read_text())
    w = SceneWeights.load()
    assert {k: v for k, v in asdict(w).items() if k != "prompted"} == data["weights"]
    assert w.prompted == (data["score"] == "prompted")
    assert data["fit"]["command"].startswith("python scripts/fit_interpret.py") and data["fit"]["heldout"]["n"] > 0


@pytest.mark.parametrize("bowl_logprob,outcome", [(-10.5, "ask"), (-13.0, "kept")])
def test_heard_and_a_sound_alike_both_on_the_table_must_be_told_apart_by_the_audio(library, bowl_logprob, outcome):
    """"ball" heard, a ball and a bowl in view: asked which unless the audio clearly prefers the ball."""
    table = _table(library, ("ball", "red"), ("bowl", "white"))
    checked, hearing = _check(library, "pick up the ball", {"pick up the bowl": bowl_logprob}, table)
    assert checked.outcome == outcome and hearing.scored  # scored: a sound-alike is in view
    assert checked.command.target.object_names[0].startswith("ball")  # nothing is swapped in this case
    if outcome == "ask":
        assert "ball" in checked.question and "bowl" in checked.question and "both" in checked.question


def test_the_evidence_written_out_and_read_back_decides_as_the_check_did(library):
    """The fit (scripts/fit_interpret.py) replays ``decide`` on evidence stored as JSON: it must give
    what the check gave on the live run, for every kind of outcome."""
    read = lambda t: parse(t, library)  # noqa: E731
    cases = [("pick up the bowl", {"pick up the ball": -10.5, "pick up the boat": -9.0}, (("ball", "red"), ("mug", "blue"))),
             ("pick up the bowl", {"pick up the ball": -12.5}, (("ball", "red"),)),
             ("pick up the ball", {"pick up the bowl": -10.5}, (("ball", "red"), ("bowl", "white")))]
    for heard, alikes, objects in cases:
        table = _table(library, *objects)
        live, _ = _check(library, heard, alikes, table)
        hearing = FakeHearing(list(alikes), {heard: -10.0, **alikes})
        evidence = gather_evidence(_heard(heard, hearing), read(heard), table, read, floor=WEIGHTS.in_view)
        stored = json.loads(json.dumps(evidence.to_dict()))
        replayed = decide(Evidence.from_dict(stored, read), WEIGHTS)
        assert (replayed.outcome, replayed.text, replayed.question) == (live.outcome, live.text, live.question)


def test_the_fit_finds_weights_that_take_the_sound_alike_the_table_holds(library):
    """Dev runs where "bowl" was heard at a table with a ball and no bowl: acting as heard refuses,
    the sound-alike is right. A fit that starts from never adopting must learn to adopt."""
    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "scripts"))
    import fit_interpret

    read = lambda t: parse(t, library)  # noqa: E731
    evidence = {"heard": {"text": "pick up the bowl", "logprob": -10.0, "in_view": 0.0},
                "others": [{"text": "pick up the ball", "logprob": -10.4, "in_view": 0.9, "verdict": "right"}],
                "missing": "bowl"}
    row = {"verdict": "refused", "language": "en", "condition": "clean", "evidence": evidence, "kind": "plain",
           "text": "pick up the ball", "heard": "pick up the bowl"}
    runs = [fit_interpret.Run(row, read) for _ in range(5)]
    never = SceneWeights(in_view=0.3, missing=0.1, adopt_nats=0.0, ask_nats=0.0, rival_nats=0.0)
    assert fit_interpret.rates(runs, never)["right"] == 0.0
    fitted, tried = fit_interpret.fit(runs, never)
    assert tried > 100 and fitted.adopt_nats >= 0.4
    assert fit_interpret.rates(runs, fitted)["right"] == 100.0


def test_a_name_the_library_lacks_is_read_as_the_sound_alike_on_the_table(library):
    """"line" is no object saygrasp knows (the parse is rejected); "lime" sounds alike and one is on the
    table: the table decides what was said."""
    heard = parse("pick up the line", library)
    assert heard.status == "rejected" and names_unknown(heard) and checkable(heard)
    table = _table(library, (parse("pick up the lime", library).target.object_name, "green"), ("mug", "blue"))
    checked, _ = _check(library, "pick up the line", {"pick up the lime": -10.3, "pick up the pen": -25.0}, table)
    assert checked.outcome == "adopted" and checked.text == "pick up the lime" and checked.command.status == "ok"


def test_a_name_the_library_lacks_stays_refused_when_nothing_like_it_is_there(library):
    checked, _ = _check(library, "pick up the line", {"pick up the lime": -10.3}, _table(library, ("mug", "blue")))
    assert checked.outcome == "kept" and checked.command.status == "rejected"


@pytest.mark.parametrize("text", ["what is the weather", "hello robot", "pick up"])
def test_a_command_rejected_for_another_reason_is_not_read_again(library, text):
    """Only an unknown name is a possible mishearing of what is on the table: a remark, a question
    or a broken command is refused as it was heard."""
    command = parse(text, library)
    assert command.status != "ok" and not names_unknown(command) and not checkable(command)


def test_a_reading_that_does_something_else_with_the_same_objects_is_weighed_too(library):
    """"pick up" and "put" name the same pen and phone; the table cannot tell them apart, so the
    audio must: a reading it fits better is asked about, one it fits worse is not."""
    table = _table(library, ("pen", "blue"), ("phone", "black"))
    heard = "pick up the pen next to the phone"
    asked, _ = _check(library, heard, {"put the pen next to the phone": -9.0}, table)
    assert asked.outcome == "ask" and "put the pen" in asked.question
    kept, _ = _check(library, heard, {"put the pen next to the phone": -15.0}, table)
    assert kept.outcome == "kept" and kept.command.action == parse(heard, library).action


def test_with_rivals_never_asked_a_reading_in_view_costs_nothing(library):
    """rival_nats -inf (the fit may choose it): "ball" heard with a ball and a bowl in view stands, and
    the audio is not scored at all (the common path stays as fast as without the check)."""
    table = _table(library, ("ball", "red"), ("bowl", "white"))
    hearing = FakeHearing(["pick up the bowl", "pick up the ball"], {"pick up the ball": -10.0, "pick up the bowl": -10.3})
    read = lambda t: parse(t, library)  # noqa: E731
    never = SceneWeights(in_view=0.3, missing=0.1, adopt_nats=1.0, ask_nats=4.0, rival_nats=float("-inf"))
    checked = check_in_scene(_heard("pick up the ball", hearing), read("pick up the ball"), table, read, never)
    assert checked.outcome == "kept" and hearing.scored == []
    missing = check_in_scene(_heard("pick up the bowl", hearing), read("pick up the bowl"),
                             _table(library, ("ball", "red")), read, never)
    assert hearing.scored  # a heard object that is not there is still weighed
    assert missing.outcome in ("adopted", "ask")
