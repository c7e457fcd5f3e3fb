"""``saygrasp objects list``, ``objects show NAME --out img.png`` and ``objects add MESH --name NAME``."""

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
from saygrasp.objects.add import DEFAULT_DENSITY, AddRequest, add_mesh, user_library_dir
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
    _register_add(sub)


def _register_add(sub: argparse._SubParsersAction) -> None:
    p_add = sub.add_parser(
        "add", help="make a library object from your own mesh (OBJ, PLY, STL, GLB/GLTF)",
        description="Check, convert to metres, repair, decompose into convex parts and describe MESH, and write "
                    f"the object folder DIR/NAME (default DIR: {user_library_dir()}, set by $SAYGRASP_OBJECTS). "
                    "Use it with --library DIR. See docs/object_format.md, 'Adding your own mesh'.")
    p_add.add_argument("mesh", type=Path, help="the mesh file")
    p_add.add_argument("--name", required=True, help="object name: lower case, digits, _ or - (e.g. coffee_tin)")
    p_add.add_argument("--synonyms", default="", help="other English names, comma-separated ('tin,coffee can')")
    p_add.add_argument("--zh", default="", help="Chinese names, comma-separated; the first is its Chinese name")
    p_add.add_argument("--colour", "--color", help="its colour name (default: read from the texture or vertex "
                       "colours, else grey)")
    p_add.add_argument("--units", choices=("mm", "cm", "m"), help="the file's unit (default: guessed from the size)")
    p_add.add_argument("--up-axis", choices=("+z", "-z", "+y", "-y", "+x", "-x"),
                       help="which file axis points up (default +y for GLB/GLTF, +z otherwise)")
    p_add.add_argument("--density", type=float, default=DEFAULT_DENSITY,
                       help=f"kg/m^3 of the closed volume, for the mass (default {DEFAULT_DENSITY:g})")
    p_add.add_argument("--mass", type=float, help="the mass in kg (instead of volume x density)")
    p_add.add_argument("--category", help="free text, e.g. toy (default: the name)")
    p_add.add_argument("--to", type=Path, default=None, metavar="DIR", help="library folder to write into")
    p_add.add_argument("--force", action="store_true",
                       help="replace DIR/NAME if `objects add` wrote it (never any other folder)")
    p_add.set_defaults(func=cmd_add)


def cmd_add(args: argparse.Namespace) -> int:
    dest = args.to if args.to is not None else user_library_dir()
    result = add_mesh(AddRequest(
        mesh_file=args.mesh, name=args.name, dest=dest,
        synonyms_en=tuple(s for s in args.synonyms.split(",") if s.strip()),
        synonyms_zh=tuple(s for s in args.zh.split(",") if s.strip()),
        colour=args.colour, units=args.units, up_axis=args.up_axis, density=args.density, mass=args.mass,
        category=args.category, force=args.force))
    e = result.entry
    size = " x ".join(f"{v * 1000:.0f}" for v in (e.extents or (0, 0, 0)))
    print(f"wrote {result.folder}: {size} mm, {e.mass * 1000:.0f} g, {len(e.collision_paths)} convex parts "
          f"({result.decomposition}), symmetry {e.symmetry}, colours {', '.join(e.colours)}, "
          f"{len(e.resting_poses)} resting poses, in {result.seconds['total']:.1f} s")
    for note in result.notes:
        print(f"  {note}")
    print(f"use it with: --library {dest}")
    return 0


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
