"""The papers' metrics from episode records, and the Markdown table that puts them beside the papers.

- ``wsgs_metrics``: WSGS Table I (S-AOI, E-CPE, RE, U-GSR / O-GSR, times)
- ``seed2_metrics``: the second paper's Fig. 17 (success by input, recognition only, times)
- ``speech_noise_metrics``: success and right object at each SNR
- ``episodes_metrics``: an explicit suite's success and right object
(``eval.clutter.clutter_metrics`` has GIGA's clutter-removal ones.)
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Iterable

import numpy as np

from saygrasp.eval.clutter import TO_GRASP_STAGES
from saygrasp.eval.stats import mean_sd, median, rate
from saygrasp.eval.suites import Suite

SPEECH_NOISE_SNRS: list[float | None] = [None, 20.0, 10.0, 0.0]


@dataclass
class BenchReport:
    suite: str
    robot: str
    metrics: list[tuple[str, float, float | None]]  # (name, ours, anchor)
    records: list[dict[str, Any]]
    markdown: str = ""
    extra: dict[str, Any] = field(default_factory=dict)


def _times(records: Iterable[dict[str, Any]]) -> tuple[list[float], list[float]]:
    """Operation times (every stage, speech to lift; not the once-per-session setup nor the
    simulator's scene building), and end of speech -> chosen grasp (recognition .. motion planning)."""
    total, to_grasp = [], []
    for r in records:
        t = r.get("timings") or {}
        if t:
            total.append(sum(v for k, v in t.items() if k != "setup"))
            to_grasp.append(sum(t.get(k, 0.0) for k in TO_GRASP_STAGES))
    return total, to_grasp


# Thinking from the end of speech until the arm may move: recognition .. motion planning, and the
# put-down's planning for place commands (the pipeline plans it before the pick moves).
THINKING_STAGES = TO_GRASP_STAGES + ("place_planning",)


def clock_metrics(records: Iterable[dict[str, Any]]) -> list[tuple[str, float]]:
    """The time a user waits, like for like with the papers' operation times (which include the arm
    moving): the robot's motion on the simulation clock (episodes where the arm moved), and the
    thinking plus that motion from the end of speech until the robot holds the object up (end of the
    lift) / has set it down and backed off (place commands), over the episodes that got there.
    (``operation time`` above is compute only: its "execution" is the wall time of the physics.)"""
    motion, lifted, placed = [], [], []
    for r in records:
        clock = r.get("robot_time") or {}
        pick, place = clock.get("pick") or {}, clock.get("place") or {}
        if not pick:
            continue
        thinking = sum((r.get("timings") or {}).get(k, 0.0) for k in THINKING_STAGES)
        motion.append(sum(pick.values()) + sum(place.values()))
        if clock.get("lifted"):
            lifted.append(thinking + sum(pick.values()))
        if clock.get("placed"):
            placed.append(thinking + sum(pick.values()) + sum(place.values()))
    rows = [("robot motion time, sim clock (s)", mean_sd(motion)[0]),
            ("total, speech end -> lifted (s)", mean_sd(lifted)[0])]
    if placed:
        rows.append(("total, speech end -> placed (s)", mean_sd(placed)[0]))
    return rows


def wsgs_metrics(records: list[dict[str, Any]]) -> list[tuple[str, float]]:
    occl = [r for r in records if r["tags"].get("occluded")]
    free = [r for r in records if not r["tags"].get("occluded")]
    right = [r for r in records if r.get("right_instance")]
    total, to_grasp = _times(records)
    return [
        ("S-AOI (%)", rate(r.get("right_instance") for r in records)),
        ("S-AOI occluded (%)", rate(r.get("right_instance") for r in occl)),
        ("E-CPE (cm)", mean_sd(r.get("centre_error_cm") for r in right)[0]),
        ("E-CPE median (cm)", median(r.get("centre_error_cm") for r in right)),
        ("RE (deg)", mean_sd(r.get("rotation_error_deg") for r in right)[0]),
        ("RE median (deg)", median(r.get("rotation_error_deg") for r in right)),
        ("U-GSR (%)", rate(r.get("grasp_success") for r in free)),
        ("O-GSR (%)", rate(r.get("grasp_success") for r in occl)),
        ("operation time mean (s)", mean_sd(total)[0]),
        ("speech end -> grasp chosen, mean (s)", mean_sd(to_grasp)[0]),
        *clock_metrics(records),
    ]


def seed2_metrics(records: list[dict[str, Any]]) -> list[tuple[str, float]]:
    text = [r for r in records if r["tags"].get("input") == "text"]
    speech = [r for r in records if r["tags"].get("input") == "speech"]
    right = [r for r in records if r.get("right_instance")]
    total, to_grasp = _times(records)
    t_mean, t_sd = mean_sd(total)
    return [
        ("total SR (%)", rate(r.get("grasp_success") for r in records)),
        ("training SR: text input (%)", rate(r.get("grasp_success") for r in text)),
        ("testing SR: speech input (%)", rate(r.get("grasp_success") for r in speech)),
        ("tp&spec SR: pose and grasp only (%)", rate(r.get("grasp_success") for r in right)),
        ("others SR: recognition only (%)", rate(r.get("right_instance") for r in records)),
        ("operation time mean (s)", t_mean),
        ("operation time SD (s)", t_sd),
        ("speech end -> grasp chosen, mean (s)", mean_sd(to_grasp)[0]),
        *clock_metrics(records),
    ]


def speech_noise_metrics(records: list[dict[str, Any]]) -> list[tuple[str, float]]:
    out = []
    for snr in SPEECH_NOISE_SNRS:
        rows = [r for r in records if r["tags"].get("snr_db") == snr]
        label = "clean" if snr is None else f"{snr:g} dB SNR"
        out.append((f"testing SR, {label} (%)", rate(r.get("grasp_success") for r in rows)))
        out.append((f"right object, {label} (%)", rate(r.get("right_instance") for r in rows)))
    return out


def episodes_metrics(records: list[dict[str, Any]]) -> list[tuple[str, float]]:
    total, to_grasp = _times(records)
    return [
        ("success (%)", rate(r.get("grasp_success") for r in records)),
        ("right object (%)", rate(r.get("right_instance") for r in records)),
        ("operation time mean (s)", mean_sd(total)[0]),
        ("speech end -> grasp chosen, mean (s)", mean_sd(to_grasp)[0]),
        *clock_metrics(records),
    ]


def _fmt(value: float | None) -> str:
    if value is None or not np.isfinite(value):
        return "–"
    return f"{value:.1f}" if abs(value) >= 10 else f"{value:.2f}"


def render_markdown(report: BenchReport, suite: Suite) -> str:
    noise = (f", depth noise {suite.depth_noise}" if suite.depth_noise else "") + \
        (", lighting varied" if suite.lighting == "varied" else "") + \
        (f", generated objects from seeds {suite.unseen_seeds[0]}-{suite.unseen_seeds[1] - 1}" if suite.unseen_seeds else "")
    lines = [f"## {suite.name} ({report.robot}{noise})", "", suite.description.strip(), ""]
    if suite.protocol in ("seed2_table", "speech_noise"):
        lines += [f"Speech voices: {', '.join(suite.speech.voices)}.", ""]
    lines += ["| metric | saygrasp | paper |", "| --- | --- | --- |"]
    for name, ours, anchor in report.metrics:
        lines.append(f"| {name} | {_fmt(ours)} | {_fmt(anchor)} |")
    failures: dict[str, int] = {}
    for r in report.records:
        for row in r.get("turns", [r]):
            ok = row.get("grasp_success", row.get("success"))
            if not ok:
                key = f"{row.get('stage', '?')}: {str(row.get('reason', ''))[:90]}"
                failures[key] = failures.get(key, 0) + 1
    if failures:
        lines += ["", "Failures by stage and reason:", ""]
        lines += [f"- {n}× {k}" for k, n in sorted(failures.items(), key=lambda kv: -kv[1])[:12]]
    return "\n".join(lines) + "\n"
