"""The session's confirmation margin: read from its fitted data file, and doubt() asks below it only."""

from __future__ import annotations

import json
from dataclasses import replace
from importlib import resources

import pytest

from saygrasp.app import confirm
from saygrasp.app.results import PipelineResult
from saygrasp.perception.decide import empty
from saygrasp.perception.options import PerceptionOptions
from saygrasp.speech.transcript import Transcript


def _result(target: float, runner_up: float | None) -> PipelineResult:
    """A planned result whose perception chose proposal 0, with proposal 1 as runner-up or none."""
    perception = replace(empty("ok", ""), target_index=0, target_object="apple", target_score=target,
                         runner_up_index=None if runner_up is None else 1,
                         runner_up_score=0.0 if runner_up is None else runner_up)
    return PipelineResult(status="planned", stage="execution", perception=perception)


def test_the_fitted_margin_loads_and_lies_above_the_ask_back_margin():
    record = json.loads(resources.files("saygrasp.app").joinpath("confirm_margin.json").read_text("utf-8"))
    assert confirm.CONFIRM_MARGIN == record["value"] == confirm.load_confirm_margin()
    assert PerceptionOptions().ambiguity_margin < confirm.CONFIRM_MARGIN < 1.0
    assert record["rule"] and record["dev"] and record["heldout"]


@pytest.mark.parametrize("offset, asks", [(-0.03, True), (-0.005, True), (0.005, False), (0.2, False)])
def test_doubt_asks_below_the_margin_and_not_above_it(offset, asks):
    gap = confirm.CONFIRM_MARGIN + offset  # the target's lead over its runner-up
    why = confirm.doubt(_result(0.95, 0.95 - gap), None)
    assert bool(why) is asks
    if asks:
        assert "almost as likely" in why


def test_doubt_ignores_a_choice_without_a_runner_up_and_still_reads_corrected_words():
    assert confirm.doubt(_result(0.5, None), None) == ""
    heard = Transcript(text="pick up the mug", language="en", language_probability=1.0, confidence=0.9,
                       raw_text="pick up the mud", corrections=(("mud", "mug"),))
    assert "read it as" in confirm.doubt(_result(0.9, None), heard)
    # A margin handed in (a session's own) overrides the fitted one.
    assert confirm.doubt(_result(0.9, 0.5), None, margin=0.5) == "another object is almost as likely (0.90 vs 0.50)"
