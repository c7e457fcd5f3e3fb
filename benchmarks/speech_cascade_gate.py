"""How often a second, bigger recogniser would run behind the default one, and how much it could fix.

A cascade (Whisper base first, a bigger model only when base is not sure) costs the bigger
model's latency times the fraction of commands the gate sends to it, and can fix at most the
misses the gate catches. This reads the rows of ``bench_speech.py --json`` (which carry each
transcript's ``confidence``, the mean token probability) and prints, per condition and per
confidence threshold C: how often "no command parsed, status not ok, or confidence < C" fires,
how many of base's misses it catches, how many right transcripts it re-decodes, and the ceiling
(slot accuracy if the second model fixed every command it sees and broke none).

    python benchmarks/bench_speech.py --limit 40 --languages en --conditions clean white10 --json /tmp/en.json
    python benchmarks/speech_cascade_gate.py /tmp/en.json
"""

from __future__ import annotations

import argparse
import json

import numpy as np

from saygrasp.core.errors import SaygraspError
from saygrasp.language import parse
from saygrasp.objects.library import ObjectLibrary

THRESHOLDS = (0.5, 0.6, 0.7, 0.8, 0.9)


def parses(text: str, language: str, library: ObjectLibrary) -> bool:
    if not text:
        return False
    try:
        return parse(text, library, language=language) is not None
    except SaygraspError:
        return False


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("json", nargs="+", help="bench_speech.py --json output")
    args = ap.parse_args()
    library = ObjectLibrary.builtin()
    for path in args.json:
        rows = json.load(open(path))["rows"]
        if any("confidence" not in r for r in rows if r.get("status") == "ok"):
            raise SystemExit(f"{path}: rows have no 'confidence' (rerun bench_speech.py with this version)")
        for (lang, cond) in sorted({(r["language"], r["condition"]) for r in rows}):
            rs = [r for r in rows if r["condition"] == cond and r["language"] == lang]
            ok = np.array([bool(r.get("slots_ok")) for r in rs])
            command = np.array([r.get("status") == "ok" and parses(r["hyp"], lang, library) for r in rs])
            conf = np.array([r.get("confidence") or 0.0 for r in rs])
            lat = np.array([r["latency"] for r in rs if r.get("latency") is not None])
            print(f"{path} {lang} {cond}: n={len(rs)}, slot accuracy {ok.mean():.1%}, "
                  f"mean latency {lat.mean():.2f} s, no command {int((~command).sum())}")
            for c in THRESHOLDS:
                fires = ~command | (conf < c)
                print(f"  confidence < {c}: fires {fires.mean():4.0%}, catches {int((fires & ~ok).sum())}/{int((~ok).sum())} "
                      f"misses, re-decodes {int((fires & ok).sum())} right, ceiling {(ok | fires).mean():.1%}")


if __name__ == "__main__":
    main()
