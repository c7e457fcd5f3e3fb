"""``saygrasp objects list`` and ``saygrasp objects show NAME --out img.png``."""

from __future__ import annotations

import argparse
import io
import logging
from pathlib import Path

from PIL import Image
from PIL.PngImagePlugin import PngInfo

from saygrasp.app.outputs import claim_file
from saygrasp.cli import argtypes as cli_types
from saygrasp.cli.commands import help_of
from saygrasp.core.colours import colour_rgba
from saygrasp.core.errors import ObjectLibraryError
from saygrasp.core.io import atomic_write_bytes
from saygrasp.objects.library import ObjectLibrary
from saygrasp.objects.preview import compose, render_views

PNG_MARKER = "saygrasp"  # a PNG text chunk: this file was written by saygrasp

log = logging.getLogger(__name__)


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser("objects", help=help_of("objects"))
    sub = parser.add_subparsers(dest="objects_command", metavar="ACTION", required=True)

    p_list = sub.add_parser("list", help="table of all objects: size, mass, colours, symmetry, Chinese name")
    _library_args(p_list)
    p_list.set_defaults(func=cmd_list)

    p_show = sub.add_parser("show", help="render an object from three views into a PNG")
    p_show.add_argument("name", help="object name, e.g. mug")
    p_show.add_argument("--out", type=Path, required=True, help="PNG file to write")
    p_show.add_argument("--colour", help="colour name to paint it (default: its own)")
    p_show.add_argument("--collision", action="store_true", help="show the convex collision parts instead")
    _library_args(p_show)
    p_show.set_defaults(func=cmd_show)


def _library_args(parser: argparse.ArgumentParser) -> None:
    cli_types.add_library_option(parser)
    parser.add_argument("--no-builtin", action="store_true", help="leave out the built-in objects")


def _library(args: argparse.Namespace) -> ObjectLibrary:
    return ObjectLibrary.from_folders(*args.library, include_builtin=not args.no_builtin)


def format_table(library: ObjectLibrary) -> str:
    """The ``objects list`` table (Chinese names last: their double width breaks alignment)."""
    header = ("name", "category", "size mm (x y z)", "mass kg", "colours", "symmetry", "中文")
    rows = [header]
    for e in library:
        size = " x ".join(f"{v * 1000:.0f}" for v in (e.extents or (0, 0, 0)))
        rows.append((e.name, e.category, size, f"{e.mass:.3f}", ",".join(e.colours), e.symmetry,
                     " ".join(e.synonyms_zh[:2])))
    widths = [max(len(r[i]) for r in rows) for i in range(len(header) - 1)]
    lines = ["  ".join(c.ljust(w) for c, w in zip(r[:-1], widths)) + "  " + r[-1] for r in rows]
    lines.insert(1, "-" * len(lines[0]))
    return "\n".join(lines)


def cmd_list(args: argparse.Namespace) -> int:
    library = _library(args)
    print(format_table(library))
    print(f"{len(library)} objects")
    return 0


def cmd_show(args: argparse.Namespace) -> int:
    library = _library(args)
    entry = library.get(args.name)
    rgba = None
    if args.colour:
        try:
            rgba = colour_rgba(args.colour)
        except Exception as err:  # SceneError from the shared colour table: re-word for this command
            raise ObjectLibraryError(f"unknown colour {args.colour!r}", getattr(err, "fix", "")) from None
    out = claim_file(args.out, ".png", _written_by_us)
    images = render_views(entry, rgba=rgba, collision=args.collision)
    marker = PngInfo()
    marker.add_text(PNG_MARKER, "objects show")  # lets a later `objects show` replace this file, and only this kind
    png = io.BytesIO()
    compose(entry, images, collision=args.collision).save(png, format="PNG", pnginfo=marker)
    atomic_write_bytes(out, png.getvalue())
    print(f"wrote {args.out}")
    return 0


def _written_by_us(path: Path) -> bool:
    """Whether ``path`` is a PNG that ``objects show`` wrote (it carries our text chunk)."""
    try:
        with Image.open(path) as img:
            return img.format == "PNG" and PNG_MARKER in getattr(img, "text", {})
    except Exception:  # not an image, unreadable: not ours, so never overwritten
        return False
