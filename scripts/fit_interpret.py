"""Fit the scene check's five numbers (src/saygrasp/app/interpret.json) on recorded evidence, and check
them on runs the fit never saw.

    python benchmarks/bench_spoken_scenes.py --split dev --voices recorded --conditions clean white10 white0 \
        --record-evidence --json dev.json
    python benchmarks/bench_spoken_scenes.py --split heldout ... --record-evidence --json heldout.json
    python scripts/fit_interpret.py --dev dev.json --heldout heldout.json            # prints the fit
    python scripts/fit_interpret.py --dev dev.json --heldout heldout.json --write    # and stores it

Each recorded spoken run acted on the command as heard (its verdict is what "kept" gives) and holds
what the check would weigh: the heard reading and the sound-alike readings naming other objects, each
with log p(text | audio), how likely its objects are in view, and the verdict of acting on it
(``saygrasp.eval.scene_evidence``). ``interpret.decide`` is replayed on that evidence for every point of
a grid of weights; a run's outcome is then the heard verdict (kept), the adopted reading's verdict, or
"asked". A run is right when it would move the intended object with the action said ("put the pen
by the phone" done as "pick up the pen" is "other action"). The fit maximises, over the dev runs whose
typed text was right, right - COST_WRONG x wrong object - COST_OTHER_ACTION x other action: a wrong
object moved costs as much as COST_WRONG questions (asking back is allowed; moving the wrong thing is
what the check is for), another action with the right object as much as one. Ties go to fewer
questions, then to the grid point nearest the current numbers. Each way of scoring the audio (after
the decode's prompt, or without it: 3-4x cheaper) is fitted so, and the one with the better dev
utility is kept. Rates are per counted run, as in bench_spoken_scenes.py.
"""

from __future__ import annotations

import argparse
import itertools
import json
import math
import subprocess
import sys
from collections import Counter
from dataclasses import asdict, fields, replace
from pathlib import Path

from saygrasp.app.interpret import Evidence, SceneWeights, decide
from saygrasp.eval.machine import cpu_description
from saygrasp.language import parse
from saygrasp.objects.library import ObjectLibrary

ROOT = Path(__file__).resolve().parents[1]
WEIGHTS_FILE = ROOT / "src" / "saygrasp" / "app" / "interpret.json"
COST_WRONG = 10.0
COST_OTHER_ACTION = 1.0
GRID = {
    "in_view": (0.05, 0.1, 0.2, 0.3, 0.45, 0.6),
    "missing": (0.05, 0.1, 0.2, 0.3),
    "adopt_nats": (-math.inf, 0.0, 0.5, 1.0, 2.0, 3.0),  # -inf: never adopted
    "ask_nats": (-math.inf, 1.0, 2.0, 4.0, 6.0, 8.0),  # -inf: never asked about
    "rival_nats": (-math.inf, -4.0, -2.0, -1.0, 0.0, 1.0, 2.0, 4.0),  # -inf: never asked, nothing scored
}


class Run:
    """One counted spoken run: its verdict as heard and the evidence, parsed once."""

    def __init__(self, row: dict, read, score: str = "logprob") -> None:
        self.kept = row["verdict"]
        self.language, self.condition = row["language"], row["condition"]
        data = row.get("evidence")
        if data and score != "logprob":  # another recorded score of the same readings
            data = {**data, "heard": {**data["heard"], "logprob": data["heard"][score]},
                    "others": [{**o, "logprob": o[score]} for o in data["others"]]}
        self.evidence = Evidence.from_dict(data, read) if data else None
        self.verdicts = {o["text"]: o["verdict"] for o in data["others"]} if data else {}
        # The object alone does not make a run right: "put the pen by the phone" done as "pick up the pen".
        self.said_action = read(row["text"]).action if row["kind"] != "unknown" else None
        self.kept = self._with_action(self.kept, read(row["heard"]).action if row.get("heard") else None)

    def _with_action(self, verdict: str, action: str | None) -> str:
        return "other action" if verdict == "right" and self.said_action not in (None, action) else verdict

    def outcome(self, w: SceneWeights) -> str:
        if self.evidence is None:
            return self.kept
        check = decide(self.evidence, w)
        if check.outcome == "kept":
            return self.kept
        if check.outcome == "ask":
            return "asked"
        return self._with_action(self.verdicts[check.text], check.command.action)


def load_runs(paths: list[Path], library: ObjectLibrary, score: str = "logprob") -> list[Run]:
    parsed: dict[str, object] = {}

    def read(text: str):
        if text not in parsed:
            parsed[text] = parse(text, library)
        return parsed[text]

    runs = []
    for path in paths:
        rows = json.loads(path.read_text(encoding="utf-8"))["rows"]
        missing = [r for r in rows if r["voice_set"] != "typed" and "evidence" not in r]
        if missing:
            raise SystemExit(f"{path}: {len(missing)} spoken runs hold no evidence; run the benchmark with --record-evidence")
        runs += [Run(r, read, score) for r in rows if r["voice_set"] != "typed" and r["typed_verdict"] == "right"]
    return runs


def rates(runs: list[Run], w: SceneWeights | None) -> dict[str, float]:
    """Percent right / wrong / asked or refused; ``w`` None: no check (every run as heard)."""
    got = Counter(r.kept if w is None else r.outcome(w) for r in runs)
    n = max(1, len(runs))
    return {"n": len(runs), "right": 100 * got["right"] / n, "wrong": 100 * got["wrong"] / n,
            "other action": 100 * got["other action"] / n, "asked or refused": 100 * (got["asked"] + got["refused"]) / n}


def fit(runs: list[Run], start: SceneWeights) -> tuple[SceneWeights, int]:
    """The grid point with the best utility on ``runs`` (see the module doc), and how many were tried."""
    checked = [r for r in runs if r.evidence is not None]  # the others do not depend on the weights
    names = [f.name for f in fields(SceneWeights) if f.name in GRID]
    best_key, best, tried = None, start, 0
    for values in itertools.product(*(GRID[n] for n in names)):
        w = SceneWeights(**dict(zip(names, values)), prompted=start.prompted)
        if w.adopt_nats > w.ask_nats:
            continue
        tried += 1
        got = Counter(r.outcome(w) for r in checked)
        distance = sum(_apart(getattr(w, n), getattr(start, n), max(GRID[n])) for n in names)
        key = (got["right"] - COST_WRONG * got["wrong"] - COST_OTHER_ACTION * got["other action"], -got["asked"], -distance)
        if best_key is None or key > best_key:
            best_key, best = key, w
    return best, tried


def _apart(a: float, b: float, scale: float) -> float:
    """How far apart two values of one weight are, 0-1 (an infinite one is 1 from any finite one)."""
    return 0.0 if a == b else min(1.0, abs(a - b) / scale)


def table(groups: dict[str, list[Run]], settings: dict[str, SceneWeights | None]) -> str:
    lines = ["| runs | n | " + " | ".join(f"{s}: right / wrong object / other action / asked %" for s in settings) + " |",
             "|---|---:|" + "---|" * len(settings)]
    for label, runs in groups.items():
        cells = []
        for w in settings.values():
            r = rates(runs, w)
            cells.append(f"{r['right']:.1f} / {r['wrong']:.1f} / {r['other action']:.1f} / {r['asked or refused']:.1f}")
        lines.append(f"| {label} | {len(runs)} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def by_condition(runs: list[Run], split: str) -> dict[str, list[Run]]:
    keys = sorted({(r.language, r.condition) for r in runs})
    out = {f"{split} {lang} {cond}": [r for r in runs if (r.language, r.condition) == (lang, cond)] for lang, cond in keys}
    out[f"{split}, all"] = runs
    return out


SCORES = {"prompted": "logprob", "unprompted": "logprob_unprompted"}  # how the audio is scored -> recorded field


def utility(runs: list[Run], w: SceneWeights) -> float:
    got = Counter(r.outcome(w) for r in runs)
    return got["right"] - COST_WRONG * got["wrong"] - COST_OTHER_ACTION * got["other action"]


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--dev", type=Path, nargs="+", required=True, help="bench_spoken_scenes.py --record-evidence JSON (dev split)")
    p.add_argument("--heldout", type=Path, nargs="+", required=True, help="the same on the held-out split")
    p.add_argument("--write", action="store_true", help=f"store the fitted numbers in {WEIGHTS_FILE.relative_to(ROOT)}")
    args = p.parse_args(argv)
    library = ObjectLibrary.builtin()
    current = SceneWeights.load()
    fits = {}
    for score, field_name in SCORES.items():  # each way of scoring the audio, fitted on its own
        dev = load_runs(args.dev, library, field_name)
        start = replace(current, prompted=score == "prompted")
        fitted, tried = fit(dev, start)
        fits[score] = (utility(dev, fitted), fitted, dev, load_runs(args.heldout, library, field_name), tried)
        print(f"{score}: {tried} weightings tried on {sum(r.evidence is not None for r in dev)} dev runs with evidence "
              f"(of {len(dev)}); best dev utility {fits[score][0]:g}: {asdict(fitted)}")
    score = max(fits, key=lambda k: fits[k][0])  # dev decides the score too; ties go to the first (prompted)
    _, fitted, dev, heldout, _ = fits[score]
    print(f"\nchosen: {score} (cost of a wrong object = {COST_WRONG:g} questions, another action {COST_OTHER_ACTION:g})")
    settings = {"no check": None, "current": replace(current, prompted=score == "prompted"), "fitted": fitted}
    print("\n\n".join([table(by_condition(dev, "dev"), settings), table(by_condition(heldout, "held-out"), settings)]))
    if args.write:
        commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True, text=True,
                                check=False).stdout.strip()
        data = json.loads(WEIGHTS_FILE.read_text(encoding="utf-8"))
        data["score"] = score
        data["weights"] = {k: v for k, v in asdict(fitted).items() if k in GRID}
        data["fit"] = {"command": "python scripts/fit_interpret.py " + " ".join(sys.argv[1:] if argv is None else argv),
                       "commit": commit, "cpu": cpu_description(), "cost_wrong": COST_WRONG,
                       "cost_other_action": COST_OTHER_ACTION,
                       "dev": {k: round(v, 1) for k, v in rates(dev, fitted).items()},
                       "dev_without_check": {k: round(v, 1) for k, v in rates(dev, None).items()},
                       "heldout": {k: round(v, 1) for k, v in rates(heldout, fitted).items()},
                       "heldout_without_check": {k: round(v, 1) for k, v in rates(heldout, None).items()}}
        WEIGHTS_FILE.write_text(json.dumps(data, ensure_ascii=False, indent=1) + "\n", encoding="utf-8")
        print(f"\nstored in {WEIGHTS_FILE.relative_to(ROOT)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
