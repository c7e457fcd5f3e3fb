"""Objects the project did not design, generated from a seed (docs/unseen_objects.md).

``unseen_object(seed)`` draws one (``unseen_design.py``, shapes in ``unseen_shapes.py``);
``unseen_library(seeds)`` returns the built-in library plus those objects, written once as object
folders in the cache (``unseen_cache.py``). ``DEV_SEEDS`` are for development; ``TEST_SEEDS`` are
reserved for the final check: development never looks at them.

    python -m saygrasp.objects.unseen --seeds 0:12 --out DIR    # the folders and DIR/unseen_preview.png
"""

from __future__ import annotations

import argparse
import logging
from collections.abc import Iterable
from pathlib import Path

from saygrasp.objects.library import ObjectLibrary
from saygrasp.objects.unseen_cache import cached_folder, generator_key, write_unseen
from saygrasp.objects.unseen_design import (DEV_SEEDS, NOUNS, SIZE_LIMITS, TEST_SEEDS, Look, UnseenObject, look_of,
                                            object_name, seed_of, sizes, unseen_object)
from saygrasp.objects.unseen_preview import write_grid

__all__ = ["DEV_SEEDS", "NOUNS", "SIZE_LIMITS", "TEST_SEEDS", "Look", "UnseenObject", "look_of", "object_name",
           "seed_of", "sizes", "unseen_folders", "unseen_library", "unseen_object"]

log = logging.getLogger(__name__)


def unseen_folders(seeds: Iterable[int], cache_dir: Path | None = None) -> list[Path]:
    """The seeds' object folders, generated and written to the cache where they are not there yet."""
    return [cached_folder(int(seed), cache_dir) for seed in seeds]


def unseen_library(seeds: Iterable[int], cache_dir: Path | None = None,
                   base: ObjectLibrary | None = None) -> ObjectLibrary:
    """``base`` (default: the built-ins) plus the seeds' generated objects (``unseen_<seed>``)."""
    seeds = list(dict.fromkeys(int(s) for s in seeds))
    base = base if base is not None else ObjectLibrary.builtin()
    if not seeds:
        return base
    return base.plus(ObjectLibrary.from_folders(*unseen_folders(seeds, cache_dir), include_builtin=False))


def parse_seeds(text: str) -> list[int]:
    """``"0:12"`` (start:end, end excluded), ``"3,5,8"`` or ``"7"`` -> seeds."""
    if ":" in text:
        a, b = text.split(":", 1)
        return list(range(int(a), int(b)))
    return [int(s) for s in text.split(",") if s.strip()]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description="Write generated objects as object folders, with a picture.")
    parser.add_argument("--seeds", default="0:12", help="start:end (end excluded), or a comma list; default 0:12")
    parser.add_argument("--out", type=Path, required=True, help="folder to write the unseen_<seed>/ folders into")
    parser.add_argument("--no-preview", action="store_true", help="no picture (it needs OpenGL)")
    args = parser.parse_args(argv)
    logging.basicConfig(level=logging.INFO, format="%(message)s")
    try:
        seeds = parse_seeds(args.seeds)
    except ValueError:
        parser.error(f"--seeds {args.seeds!r}: give start:end or a comma list of whole numbers")
    if any(s < 0 for s in seeds):
        parser.error("seeds are whole numbers >= 0")
    if any(s in TEST_SEEDS for s in seeds):
        log.warning("some seeds are TEST_SEEDS (%d-%d), reserved for the final check: development does not look "
                    "at them", TEST_SEEDS.start, TEST_SEEDS.stop - 1)
    key, folders = generator_key(), []
    for seed in seeds:
        obj = unseen_object(seed)
        folders.append(write_unseen(obj, args.out, key))
        ext = obj.built.mesh.extents * 1000
        log.info("%-13s %-12s %-8s %-7s %-15s %3.0f x %3.0f x %3.0f mm %5d faces %d parts %4.2f s  %s", obj.name,
                 obj.look.family, obj.look.colour, obj.painted, obj.look.noun, *ext, len(obj.built.mesh.faces),
                 len(obj.built.parts), obj.seconds, obj.detail)
    if folders and not args.no_preview:
        log.info("picture: %s", write_grid(folders, args.out / "unseen_preview.png"))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
