"""Text slot accuracy and parse latency of the language stage on the corpus.

    python benchmarks/bench_language.py            # both corpora
    python benchmarks/bench_language.py --json out.json

Loads the object library and the embedding model once (timed separately),
parses every corpus command, and reports slot accuracy (share of commands
whose action, target, colours, sizes, relation, selector, destination and
status all match) and per-command parse latency (mean, p50, p90, max).
The first Mandarin command also builds jieba's dictionary; that one-off cost
is reported as "Mandarin parser init" and excluded from per-command times.
"""

from __future__ import annotations

import argparse
import json
import logging
import os
import sys
import time
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np  # noqa: E402
from tqdm import tqdm  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", help="write the numbers to this file")
    ap.add_argument("--repeat", type=int, default=3, help="timed passes over the corpus (best pass reported per command)")
    args = ap.parse_args(argv)
    logging.basicConfig(level=logging.WARNING)

    import torch

    torch.set_num_threads(1)
    from saygrasp.eval.slots import load_corpus, slot_mismatches
    from saygrasp.language.grounding import load_embedding_model
    from saygrasp.language.parse import Parser
    from saygrasp.objects.library import ObjectLibrary

    t = time.perf_counter()
    library = ObjectLibrary.builtin()
    t_library = time.perf_counter() - t
    t = time.perf_counter()
    load_embedding_model()
    parser = Parser(library)
    parser.grounder.embedding_scores("warm up")
    t_model = time.perf_counter() - t
    t = time.perf_counter()
    parser.mandarin  # noqa: B018 - builds the jieba dictionary
    t_jieba = time.perf_counter() - t

    results = {"library": type(library).__name__, "library_load_s": round(t_library, 3),
               "embedding_model_load_s": round(t_model, 3), "mandarin_parser_init_s": round(t_jieba, 3), "corpora": {}}
    for lang in ("en", "zh"):
        entries = load_corpus(ROOT / "tests" / "data" / f"commands_{lang}.yaml")
        times = np.full((args.repeat, len(entries)), np.inf)
        wrong = []
        for r in range(args.repeat):
            for k, e in enumerate(tqdm(entries, desc=f"{lang} pass {r + 1}", leave=False, disable=not sys.stderr.isatty())):
                t = time.perf_counter()
                command = parser.parse(e["text"], e["language"])
                times[r, k] = time.perf_counter() - t
                if r == 0:
                    bad = slot_mismatches(e, command)
                    if bad:
                        wrong.append((e["text"], bad))
        ms = 1000 * times.min(axis=0)
        n_ok = sum(e.get("status", "ok") == "ok" for e in entries)
        results["corpora"][lang] = {
            "commands": len(entries), "expected_ok": n_ok, "expected_not_ok": len(entries) - n_ok,
            "slot_accuracy": round(1 - len(wrong) / len(entries), 4),
            "latency_ms": {"mean": round(float(ms.mean()), 2), "p50": round(float(np.percentile(ms, 50)), 2),
                           "p90": round(float(np.percentile(ms, 90)), 2), "max": round(float(ms.max()), 2)},
            "wrong": wrong,
        }
    print(f"library: {results['library']} (load {t_library:.2f} s); embedding model + index: {t_model:.2f} s; "
          f"Mandarin parser init: {t_jieba:.2f} s")
    print("| corpus | commands | of which reject/ambiguous | text slot accuracy | parse latency mean / p50 / p90 / max (ms) |")
    print("| --- | --- | --- | --- | --- |")
    for lang, r in results["corpora"].items():
        lat = r["latency_ms"]
        print(f"| {lang} | {r['commands']} | {r['expected_not_ok']} | {100 * r['slot_accuracy']:.1f} % | "
              f"{lat['mean']:.1f} / {lat['p50']:.1f} / {lat['p90']:.1f} / {lat['max']:.1f} |")
        for text, bad in r["wrong"]:
            print(f"  wrong: {text!r}: {bad}")
    if args.json:
        Path(args.json).write_text(json.dumps(results, ensure_ascii=False, indent=2), encoding="utf-8")
    return 0 if all(r["slot_accuracy"] == 1.0 for r in results["corpora"].values()) else 1


if __name__ == "__main__":
    raise SystemExit(main())
