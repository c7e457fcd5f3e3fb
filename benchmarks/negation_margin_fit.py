"""Fit the polarity check's margin (speech/polarity.py, ``NEGATION_MARGIN``).

    .venv/bin/python benchmarks/negation_margin_fit.py --split dev --out out/negation_dev.jsonl
    .venv/bin/python benchmarks/negation_margin_fit.py --split heldout --out out/negation_heldout.jsonl
    .venv/bin/python benchmarks/negation_margin_fit.py --report out/negation_dev.jsonl [--margin 0.25]

Two sets per split, one JSON line per reading with the check's ``gap`` (heard minus the likeliest
rival reading in mean token log p; absent where no boundary or marker gave a rival):

- ``joe``: the en-joe recordings of the split's half of the command corpus (even positions: dev, as
  bench_speech.py --split dev) that say no negation: the check must not fire (false alarms);
- ``espeak``: negated commands written from the library's names and colours, objects alternating
  between the splits (dev: the even ones), spoken by espeak-ng en-us and en-gb at 140/175/200 wpm:
  the check must fire, or the reading must already hold the said exclusion.

The margin is read off the two distributions (``--report`` counts both rates at a margin); the
recogniser's decision itself is not used here, so one run serves any margin.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))

from bench_speech import load_corpus, split_entries  # noqa: E402

VOICES = ("en-us", "en-gb")
SPEEDS = (140, 175, 200)
# Negated command shapes the language stage reads as exclusions (language/exclusions_en.py).
TEMPLATES = (
    "pick up the {o}, not the {c} one",
    "give me the {o} but not the {c} one",
    "grab the {o}, except the {c} one",
    "pick up the {c2} {o}, not the {c} one",
    "pick up the {o}, not the {o2}",
    "hand me the {o} except the {c} one",
)
NEGATION_WORDS = ("not", "except", "never", "other than", "but")


def negated_commands(library, split: str) -> list[str]:
    names = [n for n in library.names() if not n.endswith("_large")]
    picked = names[0::2] if split == "dev" else names[1::2]
    out = []
    for i, name in enumerate(picked):
        obj = library.get(name)
        colours = list(obj.colours)
        if len(colours) < 2 and "{c" in TEMPLATES[i % len(TEMPLATES)]:
            template = "pick up the {o}, not the {o2}"
        else:
            template = TEMPLATES[i % len(TEMPLATES)]
        other = picked[(i + 1) % len(picked)]
        out.append(template.format(o=name.replace("_", " "), c=colours[-1], c2=colours[0],
                                   o2=other.replace("_", " ")))
    return out


def _has_negation(text: str) -> bool:
    words = text.lower().replace(",", " ").replace(".", " ").split()
    return any(" ".join(words[i:i + len(m.split())]) == m for m in NEGATION_WORDS for i in range(len(words)))


def run(args) -> None:
    from saygrasp.core.errors import SaygraspError
    from saygrasp.language import parse
    from saygrasp.objects.library import ObjectLibrary
    from saygrasp.speech import polarity
    from saygrasp.speech.audio import SAMPLE_RATE, load_audio, read_mono, resample
    from saygrasp.speech.recognizer import Recognizer
    from saygrasp.speech.recordings import Recordings, text_key
    from saygrasp.speech.tts import speak
    from saygrasp.speech.vocabulary import vocabulary_prompts

    library = ObjectLibrary.builtin()
    prompts = vocabulary_prompts(library)
    rec = Recognizer(read_command=parse)
    rec.prepare(library)
    checks: list = []
    original = polarity.check_polarity

    def spy(*a, **k):  # keep the check's numbers (the gap), whatever the margin decides
        result = original(*a, **k)
        checks.append(result)
        return result

    polarity.check_polarity = spy
    items: list[tuple[str, str, object]] = []
    tmp = Path(tempfile.mkdtemp(prefix="negfit-"))
    if "espeak" in args.sets:  # first: the smaller set, so that a run cut short still has it
        for k, text in enumerate(negated_commands(library, args.split)):
            for voice in VOICES:
                for speed in SPEEDS:
                    items.append((f"espeak:{voice}:{speed}", text, speak(text, tmp / f"{k}-{voice}-{speed}.wav", voice=voice, speed=speed)))
    if "joe" in args.sets:
        entries, _ = load_corpus("en")
        files = Recordings.load(ROOT / "tests" / "data" / "recordings" / "en-joe").files
        joe = [("joe", e["text"], files[text_key(e["text"])]) for e in split_entries(entries, args.split)
               if text_key(e["text"]) in files and not _has_negation(e["text"])]
        items += joe[args.skip: args.limit]
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    with out.open("w", encoding="utf-8") as fh:
        for source, said, path in items:
            x, rate = read_mono(path)
            row: dict = {"set": source.split(":")[0], "source": source, "said": said}
            checks.clear()
            try:
                tr = rec.transcribe(load_audio(resample(x, rate, SAMPLE_RATE), SAMPLE_RATE), prompt=prompts, library=library)
            except SaygraspError as err:
                row.update(status="audio_error", message=err.problem)
            else:
                check = checks[-1] if checks else None
                row.update(status=tr.status, doubt=tr.doubt, text=tr.text, raw_text=tr.raw_text,
                           polarity_s=round(tr.timings.get("polarity", 0.0), 4), total_s=round(tr.timings["total"], 3),
                           has_negation=_has_negation(tr.text), rival=check.rival if check else None,
                           gap=None if check is None or check.rival is None else round(check.gap, 4),
                           scored=check.scored if check else 0)
            fh.write(json.dumps(row, ensure_ascii=False) + "\n")
            fh.flush()
            print(row["source"], row.get("status"), row.get("gap"), row.get("raw_text"), "->", row.get("text"), flush=True)


def report(paths: list[str], margin: float) -> None:
    for p in paths:
        rows = [json.loads(line) for line in Path(p).read_text(encoding="utf-8").splitlines()]
        joe = [r for r in rows if r["set"] == "joe" and "gap" in r]
        esp = [r for r in rows if r["set"] == "espeak" and "gap" in r]

        def fires(r: dict) -> bool:
            return r.get("gap") is not None and r["gap"] <= margin

        print(f"{p} (margin {margin}):")
        if joe:
            gaps = sorted(r["gap"] for r in joe if r["gap"] is not None)
            t = [r["polarity_s"] for r in joe]
            print(f"  en-joe, no negation said: {sum(map(fires, joe))} of {len(joe)} fire; "
                  f"{len(gaps)} had a rival, smallest gaps {gaps[:5]}; polarity time mean {sum(t) / len(t):.3f} s "
                  f"(max {max(t):.3f}), mean total {sum(r['total_s'] for r in joe) / len(joe):.2f} s")
        if esp:
            caught = [r for r in esp if fires(r) or r["has_negation"]]
            read = sum(r["has_negation"] for r in esp)
            gaps = sorted(r["gap"] for r in esp if r["gap"] is not None and not r["has_negation"])
            print(f"  espeak negated: {len(caught)} of {len(esp)} fire or read the negation ({read} read it, "
                  f"{sum(fires(r) for r in esp)} fire, {sum(fires(r) and r['has_negation'] for r in esp)} of them "
                  f"on a reading that has it); gaps of readings that lost it: {gaps}")
            for r in esp:
                if not (fires(r) or r["has_negation"]):
                    print(f"    missed: {r['source']} {r['said']!r} -> {r.get('raw_text')!r} / {r.get('text')!r} gap {r.get('gap')}")


def main() -> None:
    p = argparse.ArgumentParser()
    p.add_argument("--split", default="dev", choices=("dev", "heldout"))
    p.add_argument("--sets", nargs="+", default=["joe", "espeak"], choices=("joe", "espeak"))
    p.add_argument("--out", default="out/negation_dev.jsonl")
    p.add_argument("--limit", type=int, default=None, help="en-joe recordings up to this position")
    p.add_argument("--skip", type=int, default=0, help="en-joe recordings before this position are left out")
    p.add_argument("--report", nargs="+", default=None)
    p.add_argument("--margin", type=float, default=None)
    args = p.parse_args()
    if args.report:
        from saygrasp.speech.polarity import NEGATION_MARGIN

        report(args.report, NEGATION_MARGIN if args.margin is None else args.margin)
    else:
        run(args)


if __name__ == "__main__":
    main()
