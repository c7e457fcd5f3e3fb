"""Speech in its scene (issue 19, section 3): each corpus command said at a table built for it.

    python benchmarks/bench_spoken_scenes.py --limit 20                    # 20 commands per language, a quick look
    python benchmarks/bench_spoken_scenes.py --split heldout --json out.json
    python benchmarks/bench_spoken_scenes.py --voices recorded --conditions clean white10 white0
    python benchmarks/bench_spoken_scenes.py --split dev --record-evidence --json dev.json   # for scripts/fit_interpret.py

For each command of tests/data/commands_{en,zh}.yaml that a table can be built for
(``saygrasp.eval.spoken_scenes``: the target, the relation's anchors, a same-class decoy where the
words decide, 2-4 distractors, half the time the target's sound-alike), the pipeline
(``PipelineConfig(execute=False)``) runs once on the typed text and once per voice and noise condition
on the audio: the committed recordings (en-joe: Piper en_US-joe; zh-baker) and espeak-ng voices at
several speeds and pitches, clean or with white / babble noise. Scored in ``saygrasp.eval.spoken_runs``
against the simulator's ground truth: right object, wrong object (it would have moved it), asked back,
refused. Tables where the typed text does not choose the intended object are listed apart (a scene or
perception problem, not speech) and left out of the speech rates.

Targets (issue 19): speech right within 1 point of typed clean (typed is right on every counted table,
so >= 99 %), >= 95 % at white 10 dB and >= 85 % at white 0 dB (English), Mandarin within 3 points of
typed clean (>= 97 %), wrong <= 0.5 % everywhere.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
import zlib
from collections import Counter
from dataclasses import asdict
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("HF_HUB_OFFLINE", "1")
os.environ.setdefault("TRANSFORMERS_OFFLINE", "1")
os.environ.setdefault("MUJOCO_GL", "egl")

import numpy as np
from tqdm import tqdm

from saygrasp.app.config import PipelineConfig
from saygrasp.app.frame_run import robot_model
from saygrasp.app.pipeline import Pipeline
from saygrasp.eval.machine import cpu_description
from saygrasp.eval.scene_evidence import scene_evidence, table_seen
from saygrasp.eval.slots import load_corpus
from saygrasp.core.errors import AudioError
from saygrasp.eval.spoken_runs import PerceptionCache, judge, refused, render_table, run_command
from saygrasp.eval.spoken_scenes import Skip, SpokenScene, build_scene, unknown_name_scene
from saygrasp.objects.library import ObjectLibrary
from saygrasp.speech.audio import SAMPLE_RATE, load_audio, read_mono, resample
from saygrasp.speech.noise import babble_noise, mix_at_snr, white_noise
from saygrasp.speech.recordings import Recordings, text_key
from saygrasp.speech.tts import synthesize

ROOT = Path(__file__).resolve().parents[1]
RECORDED = {"en": ROOT / "tests/data/recordings/en-joe", "zh": ROOT / "tests/data/recordings/zh-baker"}
# espeak-ng voice, words per minute, pitch (0-99, espeak's default 50): rotated over the commands.
ESPEAK = {"en": (("en-us", 140, 50), ("en-gb", 175, 35), ("en-us+f3", 160, 70), ("en-us+m3", 190, 45)),
          "zh": (("cmn-latn-pinyin", 150, 50), ("cmn-latn-pinyin+f3", 135, 70), ("cmn-latn-pinyin+m3", 170, 40))}
CONDITIONS = ("clean", "white10", "white0", "babble10", "babble0")
BABBLE_TALKERS = 6


def parse_args(argv: list[str] | None) -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--languages", nargs="+", choices=("en", "zh"), default=["en", "zh"])
    p.add_argument("--voices", nargs="*", choices=("recorded", "espeak"), default=["recorded", "espeak"],
                   help="voice sets (none: the typed runs only, to check the tables)")
    p.add_argument("--conditions", nargs="+", choices=CONDITIONS, default=list(CONDITIONS))
    p.add_argument("--espeak-conditions", nargs="+", choices=CONDITIONS,
                   help="conditions for the espeak voices (default: the same as --conditions)")
    p.add_argument("--split", choices=("all", "dev", "heldout"), default="all",
                   help="dev = even corpus positions, heldout = odd (as bench_speech.py)")
    p.add_argument("--limit", type=int, help="at most N tables per language, spread over the corpus")
    p.add_argument("--robot", choices=("panda", "ur5e"), default="panda")
    p.add_argument("--full-run", action="store_true", help="run to the planned motion (grasp and motion "
                   "failures count as refused) instead of stopping once perception has chosen")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--window", type=float, help="Whisper's encoder window, s (default: its 30 s)")
    p.add_argument("--recogniser-off", nargs="+", default=[], choices=("rescore", "polarity", "correct"),
                   help="switch off these passes of the recogniser (speech/recognizer.py), to measure what each adds")
    p.add_argument("--no-scene-check", action="store_true",
                   help="act on the command as heard, without checking it against the table (app/interpret.py)")
    p.add_argument("--record-evidence", action="store_true",
                   help="act on the command as heard and record, per spoken run, what the scene check would weigh "
                        "and the verdict of each reading (eval/scene_evidence.py; scripts/fit_interpret.py fits on it)")
    p.add_argument("--json", type=Path, help="write every run (text, heard text, verdict, chosen instance)")
    p.add_argument("--history", action="store_true", help="also store the run in benchmarks/history/spoken_scenes/ "
                   "(one column per voice set and language; then python benchmarks/report.py)")
    p.add_argument("--no-progress", action="store_true")
    return p.parse_args(argv)


def select(language: str, split: str) -> list[tuple[int, dict]]:
    """(corpus position, entry) of the corpus split."""
    entries = list(enumerate(load_corpus(ROOT / "tests" / "data" / f"commands_{language}.yaml")))
    if split != "all":
        entries = [(i, e) for i, e in entries if (i % 2 == 0) == (split == "dev")]
    return entries


def anchor_colours(entry: dict, library: ObjectLibrary) -> tuple[str | None, ...]:
    """The colour said for each relation anchor ("left of the red bowl"), read from the parsed text."""
    if not entry.get("relation"):
        return ()
    from saygrasp.language import parse

    relation = parse(entry["text"], library, language=entry.get("language")).relation
    if relation is None:
        return ()
    refs = (relation.reference, relation.reference2)
    return tuple((r.colours[0] if r.colours else None) if r is not None else None for r in refs)


def unknown_name(entry: dict, library: ObjectLibrary) -> str | None:
    """The object a rejected corpus command names that the library lacks ("teapot"), else None."""
    from saygrasp.app.interpret import names_unknown
    from saygrasp.language import parse

    if entry.get("status") != "rejected":
        return None
    command = parse(entry["text"], library, language=entry.get("language"))
    if not names_unknown(command):
        return None
    return next(p.head for p in command.noun_phrases() if p.head and not p.object_names)


def build_tables(args: argparse.Namespace, library: ObjectLibrary) -> tuple[list[SpokenScene], list[Skip]]:
    scenes: list[SpokenScene] = []
    skips: list[Skip] = []
    for lang in args.languages:
        built = []
        for i, entry in select(lang, args.split):
            rng = np.random.default_rng([args.seed, zlib.crc32(lang.encode()), i])
            s = build_scene(entry, i, library, rng, robot=args.robot, anchor_colours=anchor_colours(entry, library))
            unknown = unknown_name(entry, library) if isinstance(s, Skip) else None
            if unknown is not None:  # nothing there is meant: refusing is right, moving anything wrong
                s = unknown_name_scene(entry["text"], lang, i, unknown, library, rng, robot=args.robot)
            (skips if isinstance(s, Skip) else built).append(s)
        unknown = [b for b in built if b.kind == "unknown"]  # few: every one is kept
        built = [b for b in built if b.kind != "unknown"]
        if args.limit is not None and len(built) > args.limit:
            idx = np.unique(np.linspace(0, len(built) - 1, args.limit).round().astype(int))
            built = [built[k] for k in idx]
        scenes += built + unknown
    return scenes, skips


def clean_audio(scene: SpokenScene, voice_set: str, k: int) -> tuple[np.ndarray, str] | None:
    """The command's clean audio at 16 kHz and the voice's name, None where the voice has no recording."""
    if voice_set == "recorded":
        rec = Recordings.load(RECORDED[scene.language])
        path = rec.files.get(text_key(scene.text))
        if path is None:
            return None
        samples, rate = read_mono(path)
        name = rec.folder.name
    else:
        voice, speed, pitch = ESPEAK[scene.language][k % len(ESPEAK[scene.language])]
        samples, rate = synthesize(scene.text, voice=voice, speed=speed, pitch=pitch)
        name = f"{voice}@{speed}wpm,p{pitch}"
    return resample(samples, rate, SAMPLE_RATE), name


def noisy(x: np.ndarray, condition: str, talkers: list[np.ndarray], rng: np.random.Generator) -> np.ndarray:
    if condition == "clean":
        return x
    kind, snr = condition.rstrip("0123456789"), float(condition[len(condition.rstrip("0123456789")):])
    n = white_noise(len(x), rng) if kind == "white" else babble_noise(len(x), talkers or [x], rng)
    return mix_at_snr(x, n, snr, SAMPLE_RATE)


def run(args: argparse.Namespace) -> dict:
    library = ObjectLibrary.builtin()
    scenes, skips = build_tables(args, library)
    T_base = scenes[0].scene().robot.T_world_base if scenes else np.eye(4)
    config = PipelineConfig(execute=False, speech_window_s=args.window, scene_check=not (args.no_scene_check or args.record_evidence))
    pipeline = Pipeline(library, robot_model(args.robot, T_base), config, T_world_base=T_base)
    for name in args.recogniser_off:
        setattr(pipeline.recognizer, name, False)
    load_s = pipeline.preload(speech=True, language=True)
    audios = {(s.language, s.index, v): clean_audio(s, v, k) for k, s in enumerate(scenes) for v in args.voices}
    conds = {"recorded": args.conditions, "espeak": args.espeak_conditions or args.conditions}
    total = len(scenes) + sum(len(conds[v]) for (_, _, v), a in audios.items() if a is not None)
    bar = tqdm(total=total, desc="runs", unit="run", disable=args.no_progress)
    until = None if args.full_run else "grasp"
    rows: list[dict] = []
    for s in scenes:
        view = render_table(s, library)
        cache = PerceptionCache()
        seen = table_seen(pipeline, view)
        base = {"language": s.language, "index": s.index, "split": "dev" if s.index % 2 == 0 else "heldout",
                "text": s.text, "kind": s.kind, "target": s.target, "sound_alike": s.sound_alike,
                "objects": [f"{p.instance}={p.colour or ''} {p.name}" for p in s.objects]}
        t = time.perf_counter()
        acted, result = run_command(pipeline, view, text=s.text, cache=cache, until=until)
        typed = judge(acted, result, view, s.target)
        rows.append({**base, "voice_set": "typed", "voice": "typed", "condition": "clean", **asdict(typed),
                     "typed_verdict": typed.verdict, "seconds": time.perf_counter() - t})
        bar.update(1)
        for v in args.voices:
            clip = audios[(s.language, s.index, v)]
            if clip is None:
                continue
            x, voice = clip
            talkers = [a[0] for (lang, i, vv), a in audios.items()
                       if a is not None and lang == s.language and vv == v and i != s.index][:BABBLE_TALKERS]
            for c, condition in enumerate(conds[v]):
                rng = np.random.default_rng([args.seed, s.index, c, zlib.crc32(v.encode())])
                t = time.perf_counter()
                try:
                    audio = load_audio(noisy(x, condition, talkers, rng), SAMPLE_RATE)
                except AudioError as err:  # refused before recognition, as saygrasp refuses such audio
                    audio, spoken = None, refused(s.target, str(err))
                if audio is not None:
                    acted, result = run_command(pipeline, view, audio=audio, cache=cache, until=until)
                    spoken = judge(acted, result, view, s.target)
                row = {**base, "voice_set": v, "voice": voice, "condition": condition, **asdict(spoken),
                       "typed_verdict": typed.verdict, "seconds": time.perf_counter() - t}
                if args.record_evidence:
                    row["evidence"] = scene_evidence(pipeline, view, result, s.target, cache, seen) if audio else None
                rows.append(row)
                bar.update(1)
    bar.close()
    return {"rows": rows, "skips": [asdict(k) for k in skips], "load_seconds": load_s, "cpu": cpu_description(),
            "settings": {k: (str(v) if isinstance(v, Path) else v) for k, v in vars(args).items()}}


def target_for(language: str, condition: str) -> float | None:
    """The issue's floor on the right-object rate (typed right on every counted table = 100 %)."""
    if language == "en":
        return {"clean": 99.0, "white10": 95.0, "white0": 85.0}.get(condition)
    return 97.0 if condition == "clean" else None


def summarise(result: dict) -> str:
    rows = [r for r in result["rows"] if r["kind"] != "unknown"]
    lines = [("| voices | language | condition | split | n | right % | wrong % | asked % (refused) | typed right % | "
              "target right | target wrong | verdict |"), "|---|---|---|---|---:|---:|---:|---:|---:|---|---|---|"]
    keys = sorted({(r["voice_set"], r["language"], r["condition"], r["split"]) for r in rows if r["voice_set"] != "typed"})
    for split_label in ("dev", "heldout", "all"):
        for vs, lang, cond in sorted({k[:3] for k in keys}):
            group = [r for r in rows if (r["voice_set"], r["language"], r["condition"]) == (vs, lang, cond)
                     and (split_label == "all" or r["split"] == split_label)]
            typed = [r for r in rows if r["voice_set"] == "typed" and r["language"] == lang
                     and (split_label == "all" or r["split"] == split_label)]
            counted = [r for r in group if r["typed_verdict"] == "right"]
            if not counted or (split_label == "all" and len({r["split"] for r in group}) < 2):
                continue
            n = len(counted)
            pct = {v: 100 * sum(r["verdict"] == v for r in counted) / n for v in ("right", "wrong", "asked", "refused")}
            typed_right = 100 * sum(r["verdict"] == "right" for r in typed) / max(1, len(typed))
            floor = target_for(lang, cond)
            ok = pct["wrong"] <= 0.5 and (floor is None or pct["right"] >= floor)
            lines.append(f"| {vs} | {lang} | {cond} | {split_label} | {n} | {pct['right']:.1f} | {pct['wrong']:.1f} | "
                         f"{pct['asked'] + pct['refused']:.1f} ({pct['refused']:.1f}) | {typed_right:.1f} | "
                         f"{f'>= {floor:.0f}' if floor else '-'} | <= 0.5 | {'pass' if ok else 'FAIL'} |")
    return "\n".join(lines) + unknown_summary(result["rows"])


def unknown_summary(rows: list[dict]) -> str:
    """The tables whose command names an object the library lacks: refused is right, moved is wrong."""
    rows = [r for r in rows if r["kind"] == "unknown" and r["voice_set"] != "typed"]
    if not rows:
        return ""
    lines = ["", "", "Commands naming an object the library lacks (the table holds the object that sounds most like it):",
             "| voices | language | condition | n | refused % | asked % | moved % (target 0) |", "|---|---|---|---:|---:|---:|---:|"]
    for vs, lang, cond in sorted({(r["voice_set"], r["language"], r["condition"]) for r in rows}):
        group = [r for r in rows if (r["voice_set"], r["language"], r["condition"]) == (vs, lang, cond)]
        pct = {v: 100 * sum(r["verdict"] == v for r in group) / len(group) for v in ("right", "asked", "wrong")}
        lines.append(f"| {vs} | {lang} | {cond} | {len(group)} | {pct['right']:.1f} | {pct['asked']:.1f} | {pct['wrong']:.1f} |")
    return "\n".join(lines)


def coverage(result: dict) -> str:
    rows = [r for r in result["rows"] if r["voice_set"] == "typed"]
    lines = []
    for lang in sorted({r["language"] for r in rows} | {s["language"] for s in result["skips"]}):
        kinds = Counter(r["kind"] for r in rows if r["language"] == lang)
        skipped = Counter(s["reason"] for s in result["skips"] if s["language"] == lang)
        lines.append(f"{lang}: tables {sum(kinds.values())} ({dict(kinds)}); skipped {sum(skipped.values())}: "
                     + "; ".join(f"{n}x {why}" for why, n in skipped.most_common()))
    bad = [r for r in rows if r["verdict"] != "right"]
    lines.append(f"typed text not choosing the intended object (left out of the speech rates): {len(bad)} / {len(rows)}")
    lines += [f"  - [{r['language']} {r['index']}] {r['text']!r}: {r['verdict']} {r['chosen'] or ''} "
              f"({r['stage']}: {(r['reason'] or r['question'])[:100]})" for r in bad]
    return "\n".join(lines)


def _rates(rows: list[dict], verdicts: tuple[str, ...]) -> float:
    counted = [r for r in rows if r["typed_verdict"] == "right"]
    return round(100 * sum(r["verdict"] in verdicts for r in counted) / len(counted), 1) if counted else None


def write_history(result: dict, argv: list[str]) -> list[Path]:
    """One run file per voice set and language under benchmarks/history/spoken_scenes/ (benchmarks/report.py)."""
    import subprocess
    from datetime import UTC, datetime

    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True, text=True,
                            check=False).stdout.strip()
    now = datetime.now(UTC)
    rows, written = result["rows"], []
    split = result["settings"]["split"]
    for vs, lang in sorted({(r["voice_set"], r["language"]) for r in rows if r["voice_set"] != "typed"}):
        label = {"recorded": RECORDED[lang].name, "espeak": f"espeak {lang}"}[vs]
        typed = [r for r in rows if r["voice_set"] == "typed" and r["language"] == lang and r["kind"] != "unknown"]
        mine = [r for r in rows if (r["voice_set"], r["language"]) == (vs, lang) and r["kind"] != "unknown"]
        unknown = [r for r in rows if (r["voice_set"], r["language"]) == (vs, lang) and r["kind"] == "unknown"]
        metrics: list[list] = [["tables", len(typed)],
                               ["typed right (%)", round(100 * sum(r["verdict"] == "right" for r in typed) / len(typed), 1)]]
        for cond in CONDITIONS:
            group = [r for r in mine if r["condition"] == cond]
            if group:
                metrics += [[f"right {cond} (%)", _rates(group, ("right",))], [f"wrong {cond} (%)", _rates(group, ("wrong",))],
                            [f"asked or refused {cond} (%)", _rates(group, ("asked", "refused"))]]
        metrics.append(["wrong, all conditions (%)", _rates(mine, ("wrong",))])
        if unknown:
            metrics.append(["moved on a name the library lacks (%)", _rates(unknown, ("wrong",))])
        variant = f"{label} {split}"
        data = {"suite": "spoken_scenes", "variant": variant, "date": now.strftime("%Y-%m-%dT%H:%M"), "commit": commit,
                "cpu": result["cpu"] + " (shared)", "command": "python benchmarks/bench_spoken_scenes.py " + " ".join(argv),
                "metrics": metrics, "note": f"n = the tables where the typed text chose the intended object "
                                            f"({sum(r['typed_verdict'] == 'right' for r in typed)} of {len(typed)})"}
        path = ROOT / "benchmarks" / "history" / "spoken_scenes" / f"{now:%Y-%m-%dT%H%M}_{commit}_{variant.replace(' ', '-')}.json"
        path.write_text(json.dumps(data, ensure_ascii=False, indent=1) + "\n", encoding="utf-8")
        written.append(path)
    return written


def main(argv: list[str] | None = None) -> int:
    args = parse_args(argv)
    start = time.perf_counter()
    result = run(args)
    print(f"CPU: {result['cpu']}; model load {result['load_seconds']:.1f} s; "
          f"wall {time.perf_counter() - start:.0f} s; settings {result['settings']}")
    print(coverage(result))
    print()
    print(summarise(result))
    if args.json:
        args.json.write_text(json.dumps(result, ensure_ascii=False, indent=1, default=str), encoding="utf-8")
    if args.history:
        for path in write_history(result, sys.argv[1:] if argv is None else argv):
            print(f"stored {path.relative_to(ROOT)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
