"""A human-readable report of one pipeline run: Markdown and HTML with pictures.

Written into an ``app.outputs.OutputFolder`` (files saygrasp owns there, each
written atomically), with ``result.json`` last: until it is replaced, the
folder's ``result.json`` says the run is still going, never that an earlier
run succeeded.
"""

from __future__ import annotations

import html
import io
import json
from pathlib import Path
from typing import Any, Sequence

import numpy as np
from numpy.typing import NDArray
from PIL import Image

from saygrasp.app.outputs import OutputError, OutputFolder
from saygrasp.app.record import write_record
from saygrasp.app.results import PipelineResult
from saygrasp.core.camera import RGBDFrame
from saygrasp.core.gripper import GripperGeometry
from saygrasp.core.io import atomic_write_bytes, atomic_write_text, to_jsonable
from saygrasp.grasp.draw import draw_grasp
from saygrasp.perception.annotate import annotate


def save_png(path: Path, image: NDArray[np.uint8]) -> Path:
    buf = io.BytesIO()
    Image.fromarray(np.asarray(image, dtype=np.uint8)).save(buf, format="PNG")
    return atomic_write_bytes(path, buf.getvalue())


def save_gif(path: Path, frames: Sequence[NDArray[np.uint8]], fps: float = 8.0, max_width: int = 480) -> Path:
    """An animated GIF, frames scaled down to ``max_width`` to keep it small."""
    images = []
    for frame in frames:
        img = Image.fromarray(np.asarray(frame, dtype=np.uint8))
        if img.width > max_width:
            img = img.resize((max_width, round(img.height * max_width / img.width)))
        images.append(img.convert("P", palette=Image.Palette.ADAPTIVE))
    buf = io.BytesIO()
    images[0].save(buf, format="GIF", save_all=True, append_images=images[1:], duration=int(1000 / fps), loop=0)
    return atomic_write_bytes(path, buf.getvalue())


def summarise(result: PipelineResult, ground_truth: dict[str, object] | None = None) -> dict[str, Any]:
    """The JSON-able ``result.json`` of a ``PipelineResult``; ``ground_truth`` (simulation only, an
    ``app.sim_run.EpisodeJudge``'s verdict) adds the comparison with the simulator's truth."""
    perception = result.perception
    out: dict[str, Any] = {
        "status": result.status,
        "stage": result.stage,
        "reason": result.reason,
        "question": result.question or None,
        "transcript": getattr(result.transcript, "text", None),
        "transcript_language": getattr(result.transcript, "language", None),
        "command": result.command.to_dict() if result.command is not None else None,
        "timings": dict(result.timings),
        # What the request did, in order (app.clear_way): objects set aside first, looks, the grasp.
        "actions": [a.to_dict() for a in result.actions],
    }
    if perception is not None:
        out["target"] = {
            "object": perception.target_object,
            "score": perception.target_score,
            "runner_up_score": perception.runner_up_score,
            "ambiguous": perception.ambiguous,
            "proposals": len(perception.proposals),
            "scores": [v.__dict__ for v in perception.verdicts] if perception.verdicts else None,
        }
        if perception.pose is not None:
            pose = perception.pose
            out["pose"] = {"object": pose.object_name, "T_world_obj": pose.T_world_obj, "fitness": pose.fitness,
                           "rmse": pose.rmse, "box_center": pose.box.center, "box_half_extents": pose.box.half_extents}
    if result.place_outcome is not None:
        out["place_outcome"] = {k: v for k, v in vars(result.place_outcome).items()}
    if result.plan is not None:
        g = result.plan.grasp
        out["grasp"] = {"kind": g.kind, "score": g.score, "T_world_tcp": g.T_world_tcp, "opening": g.opening,
                        "object_width": g.object_width, "candidate_index": result.plan.grasp_index,
                        "planning_time": result.plan.planning_time}
    if result.outcome is not None:
        out["outcome"] = {k: v for k, v in vars(result.outcome).items()}
    if ground_truth is not None:
        out["ground_truth"] = ground_truth
    return out


def result_images(frame: RGBDFrame, result: PipelineResult, gripper: GripperGeometry) -> dict[str, NDArray[np.uint8]]:
    """The camera image, and (once perception ran) the annotated one with the chosen grasp drawn in."""
    images = {"camera": frame.rgb}
    if result.perception is not None:
        images["annotated"] = annotate(frame, result.perception)
        if result.plan is not None:
            images["annotated"] = draw_grasp(images["annotated"], frame, result.plan.grasp, gripper)
    return images


def _timings_rows(timings: dict[str, float]) -> list[tuple[str, str]]:
    rows = [(name, f"{seconds * 1000:.0f} ms") for name, seconds in timings.items()]
    rows.append(("total", f"{sum(timings.values()):.2f} s"))
    return rows


def write_report(
    folder: OutputFolder,
    summary: dict[str, Any],
    images: dict[str, NDArray[np.uint8]],
    frames: Sequence[NDArray[np.uint8]] = (),
    title: str = "saygrasp run",
) -> Path:
    """Write one PNG per image, ``motion.gif``, ``report.md``, ``report.html`` and, last, ``result.json``.

    ``summary`` is the JSON-able result (status, transcript, command, timings, ...).
    If writing the report fails (disk full, the folder removed), the record still goes to
    ``result.json`` or, failing that, to the fallback file ``app.record.write_record`` names.
    Returns the path of the record.
    """
    try:
        _write_pages(folder, summary, images, frames, title)
    except (OSError, OutputError) as err:
        summary = {**summary, "report_error": f"the pictures and pages could not be written: {err}"}
    return write_record(folder, summary)


def _write_pages(folder: OutputFolder, summary: dict[str, Any], images: dict[str, NDArray[np.uint8]],
                 frames: Sequence[NDArray[np.uint8]], title: str) -> None:
    pictures = []
    for name, image in images.items():
        save_png(folder.file(f"{name}.png"), image)
        pictures.append(f"{name}.png")
    if len(frames) > 1:
        save_gif(folder.file("motion.gif"), frames)
        pictures.append("motion.gif")

    status = summary.get("status", "?")
    headline = f"**{status}**" + (f" at stage `{summary.get('stage')}`: {summary.get('reason')}" if status != "success" else "")
    command_json = json.dumps(to_jsonable(summary.get("command")), indent=2, ensure_ascii=False)
    timings = summary.get("timings", {}) or {}

    md = [f"# {title}", "", headline, ""]
    if summary.get("transcript"):
        md += [f"Transcript: “{summary['transcript']}”", ""]
    if summary.get("question"):
        md += [f"Question back to the user: “{summary['question']}”", ""]
    md += [f"![{p}]({p})" for p in pictures] + [""]
    md += ["## Command", "", "```json", command_json, "```", ""]
    for key in ("target", "pose", "grasp", "outcome", "ground_truth"):
        if summary.get(key) is not None:
            md += [f"## {key.replace('_', ' ').title()}", "", "```json",
                   json.dumps(to_jsonable(summary[key]), indent=2, ensure_ascii=False), "```", ""]
    md += ["## Timings", "", "| stage | time |", "| --- | --- |"]
    md += [f"| {name} | {value} |" for name, value in _timings_rows(timings)]
    atomic_write_text(folder.file("report.md"), "\n".join(md) + "\n")

    esc = html.escape
    body = [f"<h1>{esc(title)}</h1>", f"<p><b>{esc(str(status))}</b>"]
    if status != "success":
        body.append(f" at stage <code>{esc(str(summary.get('stage')))}</code>: {esc(str(summary.get('reason')))}")
    body.append("</p>")
    if summary.get("transcript"):
        body.append(f"<p>Transcript: “{esc(summary['transcript'])}”</p>")
    if summary.get("question"):
        body.append(f"<p>Question back to the user: “{esc(summary['question'])}”</p>")
    body += [f'<figure><img src="{p}" style="max-width:640px"><figcaption>{p}</figcaption></figure>' for p in pictures]
    body.append(f"<h2>Command</h2><pre>{esc(command_json)}</pre>")
    for key in ("target", "pose", "grasp", "outcome", "ground_truth"):
        if summary.get(key) is not None:
            body.append(f"<h2>{esc(key.replace('_', ' ').title())}</h2><pre>"
                        f"{esc(json.dumps(to_jsonable(summary[key]), indent=2, ensure_ascii=False))}</pre>")
    body.append("<h2>Timings</h2><table>" + "".join(
        f"<tr><td>{esc(n)}</td><td>{esc(v)}</td></tr>" for n, v in _timings_rows(timings)) + "</table>")
    page = ("<!doctype html><html><head><meta charset='utf-8'><title>" + esc(title) +
            "</title><style>body{font-family:sans-serif;max-width:900px;margin:2em auto}"
            "pre{background:#f4f4f4;padding:.5em}td{padding:0 1em}</style></head><body>"
            + "\n".join(body) + "</body></html>\n")
    atomic_write_text(folder.file("report.html"), page)
