"""Measure what the recogniser's own doubt signals look like on the recorded voices (dev half).

    .venv/bin/python benchmarks/speech_doubt_fit.py --out out/doubt_fit.jsonl [--every-narrow 4] [--every-forced 8]

For each dev-half recording of tests/data/recordings/en-joe and zh-baker (the corpus's even
positions, as bench_speech.py --split dev) it writes one JSON line per reading:

- ``clean``: the recording as it is, language detected (what ``saygrasp listen`` does);
- ``narrow``: every n-th recording band-limited to a telephone line (16 kHz -> 8 kHz -> 16 kHz);
- ``forced``: every n-th recording with the *other* language forced (``--language zh`` on English).

Each line has the transcript's status and message, Whisper's segment statistics (avg_logprob,
no_speech_prob, compression ratio), the detected language distribution's top entries and the
audio's measured bandwidth, so thresholds can be read off the distributions
(speech/doubt.py documents the numbers this produced).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")


ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))

from bench_speech import load_corpus, split_entries  # noqa: E402

from saygrasp.core.errors import SaygraspError  # noqa: E402
from saygrasp.speech.audio import SAMPLE_RATE, load_audio, read_mono, resample  # noqa: E402
from saygrasp.language import parse  # noqa: E402
from saygrasp.speech import whisper  # noqa: E402
from saygrasp.speech.recognizer import Recognizer  # noqa: E402
from saygrasp.speech.transcript import compression_ratio  # noqa: E402
from saygrasp.speech.recordings import Recordings, text_key  # noqa: E402
from saygrasp.speech.vocabulary import vocabulary_prompts  # noqa: E402


def main() -> None:
    p = argparse.ArgumentParser()
    p.add_argument("--out", default="out/doubt_fit.jsonl")
    p.add_argument("--every-narrow", type=int, default=4)
    p.add_argument("--every-forced", type=int, default=8)
    p.add_argument("--split", default="dev", choices=("dev", "heldout", "all"))
    p.add_argument("--limit", type=int, default=None)
    args = p.parse_args()

    from saygrasp.objects.library import ObjectLibrary

    library = ObjectLibrary.builtin()
    prompts = vocabulary_prompts(library)
    rec = Recognizer(read_command=parse)
    rec.prepare(library)
    probs_seen: list[dict[str, float]] = []
    detect = whisper.Encoding.detect

    def spy(encoding):  # keep the whole language distribution of the last detection
        best, p_best, probs = detect(encoding)
        probs_seen.append(probs)
        return best, p_best, probs

    whisper.Encoding.detect = spy
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    with out.open("w", encoding="utf-8") as fh:
        for lang, voice in (("en", "en-joe"), ("zh", "zh-baker")):
            entries, _ = load_corpus(lang)
            files = Recordings.load(ROOT / "tests" / "data" / "recordings" / voice).files
            paths = [files[text_key(e["text"])] for e in split_entries(entries, args.split)
                     if text_key(e["text"]) in files][: args.limit]
            for i, path in enumerate(paths):
                x, rate = read_mono(path)
                x = resample(x, rate, SAMPLE_RATE)
                kinds = [("clean", x, None)]
                if args.every_narrow and i % args.every_narrow == 0:
                    kinds.append(("narrow", resample(resample(x, SAMPLE_RATE, 8000), 8000, SAMPLE_RATE), None))
                if args.every_forced and i % args.every_forced == 0:
                    kinds.append(("forced", x, "zh" if lang == "en" else "en"))
                for kind, samples, forced in kinds:
                    row: dict = {"voice": voice, "file": path.name, "kind": kind, "language": lang, "forced": forced}
                    t = time.perf_counter()
                    try:
                        audio = load_audio(samples, SAMPLE_RATE)
                        row["bandwidth_hz"] = getattr(audio, "bandwidth_hz", None)
                        row["high_band_db"] = getattr(audio, "high_band_db", None)
                        probs_seen.clear()
                        tr = rec.transcribe(audio, prompt=prompts, language=forced, library=library)
                    except SaygraspError as err:
                        row.update(status="audio_error", message=err.problem)
                    else:
                        probs = probs_seen[-1] if probs_seen else {}
                        row.update(
                            status=tr.status, message=tr.message, text=tr.text, raw_text=tr.raw_text,
                            detected=tr.language, p=tr.language_probability, confidence=tr.confidence,
                            compression=compression_ratio(tr.text) if tr.text else None,
                            segments=[[s.avg_logprob, s.no_speech_prob, s.tokens] for s in tr.segments],
                            top=sorted(probs.items(), key=lambda kv: -kv[1])[:3],
                            extra={k: v for k, v in tr.to_dict().items() if k.startswith("doubt") or k == "detected"},
                        )
                    row["seconds"] = round(time.perf_counter() - t, 3)
                    fh.write(json.dumps(row, ensure_ascii=False) + "\n")
                    fh.flush()
                    print(voice, i, kind, row.get("status"), row.get("text", row.get("message")), flush=True)


if __name__ == "__main__":
    main()
