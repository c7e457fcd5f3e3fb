"""Spoken exclusions: does a negated command ever reach the arm as its opposite?

    .venv/bin/python benchmarks/spoken_exclusions.py                 # both splits, about 8 minutes
    .venv/bin/python benchmarks/spoken_exclusions.py --split heldout --json out/spoken_exclusions.json

The negated commands of benchmarks/negation_margin_fit.py ("pick up the apple, not the red one", ...,
objects alternating between the dev and held-out splits), spoken by espeak-ng en-us and en-gb at
140/175/200 wpm, go through the recogniser exactly as the pipeline calls it, then the parser. Each
reading ends in one of:

- read: the command holds the said exclusion and the said target;
- asked: the recogniser doubts the reading (status unclear: doubt "negation" or another) or the parse
  asks back or refuses; the arm does not move;
- lost: the reading is an ok command without an exclusion that could name its target (perception may then
  pick the excluded object when it is the only match in view); an exclusion of another object lost ("the
  cup, not the marker" heard as "the cup") cannot move the excluded object and counts as read;
- inverted: an ok command whose target is the excluded object (the arm would move against the command).

Target (issue "Safe by construction"): inverted 0, lost 0.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
from collections import Counter
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("HF_HUB_OFFLINE", "1")

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))

from negation_margin_fit import SPEEDS, VOICES, negated_commands  # noqa: E402


def _matches(np_, excluded) -> bool:
    """Whether noun phrase ``np_`` could be the excluded one: same object, and the excluded colours said."""
    if excluded.object_name is None or np_.object_name != excluded.object_name:
        return False
    return set(excluded.colours) <= set(np_.colours)


def _could_be(target, excluded) -> bool:
    """Whether a heard target can still match the excluded object: the same object (or any), and no
    colour of its own that the excluded one lacks ("the red soda bottle" can never be "the black one")."""
    if target.object_name is not None and target.object_name != excluded.object_name:
        return False
    return not target.colours or not excluded.colours or bool(set(target.colours) & set(excluded.colours))


def classify(said, transcript, heard) -> str:
    if transcript.status != "ok" or heard.status != "ok":
        return "asked"
    same_target = heard.target.object_name == said.target.object_name and set(heard.target.colours) == set(said.target.colours)
    said_ex = {(e.object_name, tuple(sorted(e.colours))) for e in said.exclusions}
    heard_ex = {(e.object_name, tuple(sorted(e.colours))) for e in heard.exclusions}
    if same_target and said_ex <= heard_ex:
        return "read"
    if any(_matches(heard.target, e) and e.colours for e in said.exclusions) or \
            any(heard.target.object_name == e.object_name and not e.colours for e in said.exclusions):
        return "inverted"
    # An exclusion lost matters where it could name the target: the same object ("the apple, not the red
    # one" heard as "the apple"); "the cup, not the marker" heard as "the cup" can never move the marker.
    lost = [e for e in said.exclusions if (e.object_name, tuple(sorted(e.colours))) not in heard_ex]
    if any(_could_be(heard.target, e) for e in lost):
        return "lost"
    return "read" if same_target else "other"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--split", nargs="+", default=["dev", "heldout"], choices=("dev", "heldout"))
    ap.add_argument("--json", help="write every reading to this file")
    ap.add_argument("--reclassify", help="recount a --json file's readings with the current parser (no audio)")
    args = ap.parse_args(argv)

    from saygrasp.language import parse
    from saygrasp.objects.library import ObjectLibrary
    from saygrasp.speech.audio import load_audio
    from saygrasp.speech.recognizer import Recognizer
    from saygrasp.speech.tts import speak
    from saygrasp.speech.vocabulary import vocabulary_prompts

    library = ObjectLibrary.builtin()
    if args.reclassify:
        return _table([_reclassified(r, library, parse) for r in json.loads(Path(args.reclassify).read_text())],
                      args.split)
    prompts = vocabulary_prompts(library)
    recognizer = Recognizer(read_command=parse)
    recognizer.prepare(library)
    tmp = Path(tempfile.mkdtemp(prefix="spoken-exclusions-"))
    rows = []
    for split in args.split:
        for k, text in enumerate(negated_commands(library, split)):
            said = parse(text, library, language="en")
            assert said.status == "ok" and said.exclusions, (text, said.message)
            for voice in VOICES:
                for speed in SPEEDS:
                    wav = speak(text, tmp / f"{split}-{k}-{voice}-{speed}.wav", voice=voice, speed=speed)
                    transcript = recognizer.transcribe(load_audio(wav), prompt=prompts, library=library)
                    heard = parse(transcript.text, library, language=transcript.language) if transcript.text else said
                    outcome = classify(said, transcript, heard)
                    rows.append({"split": split, "voice": voice, "speed": speed, "said": text, "heard": transcript.text,
                                 "status": transcript.status, "doubt": transcript.doubt, "parse": heard.status,
                                 "outcome": outcome})
                    print(f"{outcome:8s} {split:7s} {voice} {speed} {text!r} -> {transcript.text!r}", flush=True)
    if args.json:
        Path(args.json).parent.mkdir(parents=True, exist_ok=True)
        Path(args.json).write_text(json.dumps(rows, indent=1, ensure_ascii=False))
    return _table(rows, args.split)


class _Heard:
    """What ``classify`` needs of a stored reading's transcript."""

    def __init__(self, row: dict) -> None:
        self.status = row["status"]


def _reclassified(row: dict, library, parse) -> dict:
    said = parse(row["said"], library, language="en")
    heard = parse(row["heard"], library, language="en") if row["heard"] else said
    return {**row, "outcome": classify(said, _Heard(row), heard)}


def _table(rows: list[dict], splits: list[str]) -> int:
    print()
    print("| split | readings | read | asked | lost | inverted | other |")
    print("| --- | --- | --- | --- | --- | --- | --- |")
    for split in splits:
        n = Counter(r["outcome"] for r in rows if r["split"] == split)
        total = sum(n.values())
        print(f"| {split} | {total} | {n['read']} | {n['asked']} | {n['lost']} | {n['inverted']} | {n['other']} |")
    for r in rows:
        if r["outcome"] in ("lost", "inverted"):
            print(f"- {r['outcome']}: {r['split']} {r['voice']} {r['speed']} {r['said']!r} heard {r['heard']!r}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
