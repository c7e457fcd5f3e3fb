"""One picture of many object folders: each object's three-quarter view with its name, noun, colour
and size under it (``python -m saygrasp.objects.unseen --out DIR`` writes ``DIR/unseen_preview.png``)."""

from __future__ import annotations

import os
import tempfile
from collections.abc import Sequence
from pathlib import Path

from PIL import Image, ImageDraw, ImageFont, PngImagePlugin

from saygrasp.core.errors import ObjectLibraryError
from saygrasp.objects.library import load_object_folder
from saygrasp.objects.preview import _font, render_views

TILE = 240
CAPTION = 46
COLUMNS = 6
# Written into the PNG, so that only a picture saygrasp made is ever overwritten.
MARK = ("Software", "saygrasp.objects.unseen preview")


def _ours(path: Path) -> bool:
    try:
        with Image.open(path) as img:
            return img.info.get(MARK[0]) == MARK[1]
    except OSError:
        return False


def write_grid(folders: Sequence[Path], out: Path, columns: int = COLUMNS) -> Path:
    """Render each object folder's 3/4 view into one grid picture at ``out`` (PNG). A file at ``out``
    that this function did not write is never overwritten."""
    out = Path(out)
    if out.exists() and not _ours(out):
        raise ObjectLibraryError(f"{out} exists and saygrasp did not write it", "remove it or pick another --out")
    rows = (len(folders) + columns - 1) // columns
    canvas = Image.new("RGB", (columns * TILE, rows * (TILE + CAPTION)), (255, 255, 255))
    draw = ImageDraw.Draw(canvas)
    font = _font(ImageFont, 14)
    for i, folder in enumerate(folders):
        entry, _ = load_object_folder(Path(folder))
        view = render_views(entry, size=TILE)[1]
        x, y = (i % columns) * TILE, (i // columns) * (TILE + CAPTION)
        canvas.paste(Image.fromarray(view), (x, y))
        ext = " x ".join(f"{e * 100:.1f}" for e in (entry.extents or (0, 0, 0)))
        draw.text((x + 6, y + TILE + 3), f"{entry.name}: {entry.colours[0]} {entry.synonyms_en[0]}", fill=(0, 0, 0),
                  font=font)
        draw.text((x + 6, y + TILE + 22), f"{ext} cm, {entry.mass * 1000:.0f} g", fill=(70, 70, 70), font=font)
    info = PngImagePlugin.PngInfo()
    info.add_text(*MARK)
    out.parent.mkdir(parents=True, exist_ok=True)
    handle, name = tempfile.mkstemp(prefix=f".{out.name}.", suffix=".tmp", dir=out.parent)
    os.close(handle)
    canvas.save(name, format="PNG", pnginfo=info)
    os.replace(name, out)
    return out
