"""docs/benchmarks.md from the result files under benchmarks/history/.

    python benchmarks/report.py                  # write docs/benchmarks.md
    python benchmarks/report.py --check          # exit 1 when docs/benchmarks.md is out of date
    python benchmarks/report.py --history SUITE  # every stored run of one suite, oldest first
    python benchmarks/report.py --add out/bench/report.json --variant "Panda" \\
        --command "saygrasp bench --suite wsgs_table --robot panda --workers 1"   # store a `saygrasp bench` run

benchmarks/history/<suite>/suite.json describes a suite (title, order, about, rerun commands, optional
anchor_label, targets and column order "variants"); every other JSON file there is one run of one
column ("variant"): {suite, variant, date (ISO, UTC), commit, cpu, command, metrics: [[name, value,
anchor?], ...], note?}. The page shows, per suite, the latest run of each column; a metric that run did
not measure is taken from the column's latest run that did, and marked with that run's commit.
The history itself stays as data: nothing here summarises or drops old runs.
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from dataclasses import dataclass, field
from datetime import UTC, datetime
from pathlib import Path

from saygrasp.eval.machine import cpu_model

ROOT = Path(__file__).resolve().parents[1]
HISTORY = ROOT / "benchmarks" / "history"
DOC = ROOT / "docs" / "benchmarks.md"
REQUIRED = ("suite", "variant", "date", "commit", "cpu", "command", "metrics")
Value = float | int | str | None


@dataclass(frozen=True)
class Run:
    suite: str
    variant: str
    date: str
    commit: str | None
    cpu: str
    command: str
    metrics: tuple[tuple[str, Value, Value], ...]
    note: str | None
    path: Path

    def value(self, name: str) -> tuple[bool, Value, Value]:
        for metric, value, anchor in self.metrics:
            if metric == name:
                return True, value, anchor
        return False, None, None


@dataclass
class Suite:
    sid: str
    title: str
    order: int
    about: str
    rerun: list[str]
    anchor_label: str | None = None
    targets: dict[str, str] = field(default_factory=dict)
    variants: list[str] = field(default_factory=list)
    runs: list[Run] = field(default_factory=list)


def _shown(path: Path) -> str:
    return str(path.relative_to(ROOT)) if path.is_relative_to(ROOT) else str(path)


class HistoryError(Exception):
    """A malformed history file; the message names it."""


def _read_json(path: Path) -> dict:
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError) as exc:
        raise HistoryError(f"{path.relative_to(ROOT)}: {exc}") from exc
    if not isinstance(data, dict):
        raise HistoryError(f"{path.relative_to(ROOT)}: expected a JSON object")
    return data


def _run(path: Path, data: dict) -> Run:
    missing = [k for k in REQUIRED if k not in data]
    if missing:
        raise HistoryError(f"{path.relative_to(ROOT)}: missing {', '.join(missing)}")
    metrics = []
    for item in data["metrics"]:
        if not isinstance(item, list) or not 2 <= len(item) <= 3 or not isinstance(item[0], str):
            raise HistoryError(f"{path.relative_to(ROOT)}: a metric must be [name, value] or [name, value, anchor]: {item!r}")
        metrics.append((item[0], item[1], item[2] if len(item) == 3 else None))
    return Run(data["suite"], data["variant"], data["date"], data["commit"], data["cpu"], data["command"],
               tuple(metrics), data.get("note"), path)


def load_history(folder: Path = HISTORY) -> list[Suite]:
    suites = []
    for sub in sorted(p for p in folder.iterdir() if p.is_dir()):
        meta_path = sub / "suite.json"
        if not meta_path.is_file():
            raise HistoryError(f"{sub.relative_to(ROOT)}: no suite.json")
        meta = _read_json(meta_path)
        suite = Suite(sub.name, meta["title"], int(meta["order"]), meta["about"], list(meta["rerun"]),
                      meta.get("anchor_label"), dict(meta.get("targets", {})), list(meta.get("variants", [])))
        for path in sorted(sub.glob("*.json")):
            if path.name == "suite.json":
                continue
            run = _run(path, _read_json(path))
            if run.suite != sub.name:
                raise HistoryError(f"{path.relative_to(ROOT)}: suite {run.suite!r} stored under {sub.name}/")
            suite.runs.append(run)
        suite.runs.sort(key=lambda r: (r.date, r.path.name))
        suites.append(suite)
    return sorted(suites, key=lambda s: (s.order, s.sid))


def fmt(value: Value) -> str:
    if value is None:
        return "–"
    if isinstance(value, bool):
        return str(value).lower()
    if isinstance(value, float):  # a bench report's raw float: at most four significant digits
        return f"{float(f'{value:.4g}'):g}"
    return str(value)


def _cell(text: str) -> str:
    return text.replace("|", "\\|")


def _columns(suite: Suite) -> list[str]:
    seen = list(dict.fromkeys(r.variant for r in suite.runs))
    ordered = [v for v in suite.variants if v in seen]
    return ordered + [v for v in seen if v not in ordered]


def _metric_names(runs: list[Run]) -> list[str]:
    names: dict[str, None] = {}
    for run in runs:
        for name, _, _ in run.metrics:
            names.setdefault(name, None)
    return list(names)


def render_suite(suite: Suite) -> list[str]:
    columns = _columns(suite)
    per_column = {v: [r for r in suite.runs if r.variant == v] for v in columns}
    latest = {v: runs[-1] for v, runs in per_column.items()}
    names = _metric_names(list(latest.values())) if columns else []
    for v in columns:  # metrics only older runs of a column measured still get a row
        for name in _metric_names(per_column[v]):
            if name not in names:
                names.append(name)
    anchors = {}
    for name in names:
        for v in columns:
            for run in reversed(per_column[v]):
                found, _, anchor = run.value(name)
                if found and anchor is not None:
                    anchors.setdefault(name, anchor)
    with_target = any(n in suite.targets for n in names)
    with_anchor = bool(anchors)
    head = ["metric", *columns] + (["target"] if with_target else []) + ([suite.anchor_label or "anchor"] if with_anchor else [])
    lines = [f"## {suite.title}", "", suite.about, "",
             "| " + " | ".join(_cell(h) for h in head) + " |", "|" + " --- |" * len(head)]
    for name in names:
        cells = [name]
        for v in columns:
            text = "–"
            for run in reversed(per_column[v]):
                found, value, _ = run.value(name)
                if found:
                    text = fmt(value) if run is latest[v] else f"{fmt(value)} (`{run.commit or run.date[:10]}`)"
                    break
            cells.append(text)
        if with_target:
            cells.append(suite.targets.get(name, ""))
        if with_anchor:
            cells.append(fmt(anchors[name]) if name in anchors else "")
        lines.append("| " + " | ".join(_cell(c) for c in cells) + " |")
    tail = [""] * (int(with_target) + int(with_anchor))
    lines.append("| commit | " + " | ".join(f"`{latest[v].commit}`" if latest[v].commit else "not recorded" for v in columns)
                 + "".join(f" | {t}" for t in tail) + " |")
    lines.append("| date (UTC) | " + " | ".join(latest[v].date.replace("T", " ") for v in columns)
                 + "".join(f" | {t}" for t in tail) + " |")
    lines += ["", "Runs shown:"]
    grouped: dict[tuple[str, str, str | None], list[str]] = {}
    for v in columns:  # columns run alike share one line
        run = latest[v]
        grouped.setdefault((run.cpu, run.command, run.note), []).append(v)
    for (cpu, command, note), names_of in grouped.items():
        lines.append(f"- {'; '.join(names_of)}: {cpu}; `{command}`" + (f"; {note}." if note else "."))
    stored = len(suite.runs)
    lines += ["", (f"{stored} run{'s' if stored != 1 else ''} stored ({stored - len(columns)} earlier) in "
                  f"`benchmarks/history/{suite.sid}/`: `python benchmarks/report.py --history {suite.sid}`."), ""]
    return lines


def render(suites: list[Suite]) -> str:
    lines = [
        "# Benchmarks",
        "",
        "<!-- Generated by benchmarks/report.py from benchmarks/history/. Do not edit by hand. -->",
        ("Generated by `python benchmarks/report.py` from the result files under `benchmarks/history/`; "
        "do not edit this page by hand (`python benchmarks/report.py --check`, run by "
        "`tests/test_docs_generated.py`, fails when it is out of date)."),
        "",
        ("Each table shows the latest run of each column, with its commit and date; the CPU and the exact command "
        "are listed under it. A value in brackets comes from an earlier run of that column (its commit shown) "
        "because the latest one did not measure it. Whisper's readings depend on the CPU "
        "([decision 0001](decisions/0001-whisper-numerics-per-cpu.md)), so compare speech numbers only on one CPU. "
        "Anchors are the papers' numbers (`shared/GUIDE.md` section 5). Why the tuned settings are what they "
        "are: [docs/decisions/](decisions/README.md)."),
        "",
        ("To add a run: `saygrasp bench ... --out out/b` then `python benchmarks/report.py --add out/b/report.json "
        "--variant NAME --command \"...\"` (commit, CPU and date are filled in), or write a history file by hand "
        "for the other scripts; then `python benchmarks/report.py`."),
        "",
    ]
    for suite in suites:
        lines += render_suite(suite)
    # Each section's "Runs shown" has its exact commands; the commands to rerun a suite stay in its suite.json.
    lines += ["To rerun a section: the commands under it, or its suite's `rerun` list in "
              "`benchmarks/history/<suite>/suite.json`."]
    return "\n".join(lines) + "\n"


def render_history(suite: Suite) -> str:
    names = _metric_names(suite.runs)
    head = ["date", "commit", "variant", *names]
    out = ["| " + " | ".join(_cell(h) for h in head) + " |", "|" + " --- |" * len(head)]
    for run in suite.runs:
        cells = [run.date, run.commit or "", run.variant]
        for name in names:
            found, value, _ = run.value(name)
            cells.append(fmt(value) if found else "")
        out.append("| " + " | ".join(_cell(c) for c in cells) + " |")
    return "\n".join(out) + "\n"


def _git_commit() -> str | None:
    try:
        return subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True,
                              text=True, check=True).stdout.strip() or None
    except (OSError, subprocess.CalledProcessError):
        return None




def add_bench_report(report_path: Path, variant: str, command: str, commit: str | None, cpu: str | None,
                     date: str | None, note: str | None) -> Path:
    """Store a `saygrasp bench` report.json ({suite, robot, metrics: [[name, value, anchor]]}) as one run."""
    report = _read_json(report_path)
    suite = report.get("suite")
    folder = HISTORY / str(suite)
    if not (folder / "suite.json").is_file():
        raise HistoryError(f"no benchmarks/history/{suite}/suite.json: describe the suite first")
    run = {"suite": suite, "variant": variant,
           "date": date or datetime.now(UTC).strftime("%Y-%m-%dT%H:%M"),
           "commit": commit or _git_commit(), "cpu": cpu or f"{cpu_model()}, {os.cpu_count()} cores",
           "command": command, "metrics": [list(m) for m in report["metrics"]]}
    if note:
        run["note"] = note
    slug = "".join(c if c.isalnum() else "-" for c in variant.lower()).strip("-")
    path = folder / f"{run['date'][:16].replace(':', '')}_{run['commit'] or 'nocommit'}_{slug}.json"
    path.write_text(json.dumps(run, ensure_ascii=False, indent=1) + "\n", encoding="utf-8")
    return path


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="exit 1 when docs/benchmarks.md is out of date")
    ap.add_argument("--history", metavar="SUITE", help="print every stored run of SUITE")
    ap.add_argument("--add", type=Path, metavar="REPORT_JSON", help="store a `saygrasp bench` report.json as a run")
    ap.add_argument("--variant", help="--add: the column (e.g. 'Panda', 'Panda, d435 depth')")
    ap.add_argument("--command", help="--add: the command that produced the report")
    ap.add_argument("--commit", help="--add: default: git rev-parse --short HEAD")
    ap.add_argument("--cpu", help="--add: default: this machine's CPU model and core count")
    ap.add_argument("--date", help="--add: ISO date and time, UTC (default: now)")
    ap.add_argument("--note", help="--add: one short note shown with the run")
    args = ap.parse_args(argv)
    try:
        if args.add:
            if not args.variant or not args.command:
                ap.error("--add needs --variant and --command")
            print(add_bench_report(args.add, args.variant, args.command, args.commit, args.cpu, args.date, args.note))
            return 0
        suites = load_history()
        if args.history:
            match = [s for s in suites if s.sid == args.history]
            if not match:
                print(f"error: no suite {args.history!r}; stored: {', '.join(s.sid for s in suites)}", file=sys.stderr)
                return 2
            sys.stdout.write(render_history(match[0]))
            return 0
        text = render(suites)
    except HistoryError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    if args.check:
        current = DOC.read_text(encoding="utf-8") if DOC.is_file() else ""
        if current != text:
            print(f"{_shown(DOC)} is out of date: run python benchmarks/report.py", file=sys.stderr)
            return 1
        return 0
    DOC.write_text(text, encoding="utf-8")
    print(f"wrote {_shown(DOC)} ({len(text.encode('utf-8'))} bytes, {len(suites)} suites)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
