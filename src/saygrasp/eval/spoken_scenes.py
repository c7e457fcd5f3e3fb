"""A scene for each corpus command, so that a spoken command is scored where it was said (issue 19, section 3).

``build_scene(entry, library, rng)`` turns one corpus entry (``tests/data/commands_*.yaml``, slots in
``eval/slots.py``) into a seeded table that holds

- the intended target (the said colour, where the library object has it),
- what makes the command's words matter: a second instance of the target's class in another colour
  (half the time, when a colour is said), on the other side of the relation's anchor (relations), or a
  row of the class (ordinals and side / distance superlatives),
- the relation's anchor(s) placed on the right side in the speaker's frame (``core/spatial.py``:
  left = world -y, in front of = +x toward the speaker),
- 2-4 distractors from the library; with probability 0.5 one of them is the library object whose name
  sounds most like the target's (``sound_alike``: English phonetic keys, Mandarin toneless pinyin), so a
  misheard noun lands on an object that is really there.

A command that names an object the library lacks ("pick up the teapot") gets a table holding the
object whose name sounds most like it (``unknown_name_scene``): nothing there is meant, so moving
anything is wrong. Other kinds without an intended object (wildcards "the one ...", other rejected
and ambiguous commands), size
superlatives, "on" relations (stacking) and multi-colour objects are skipped with a reason
(``Skip``), which the benchmark counts as coverage.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import yaml

from saygrasp.objects.library import ObjectLibrary
from saygrasp.sim.scene import Scene
from saygrasp.sim.scene_file import parse_scene
from saygrasp.speech.sounds import (
    key_distance_en,
    phonetic_key,
    pinyin,
    sound_distance_zh,
)

# The table area the front camera sees whole (x toward the speaker, y = the speaker's right).
REGION = (0.30, -0.30, 0.72, 0.30)
GAP_M = 0.02  # free space between bounding circles (wider than most footprints), so proposals stay apart
CAMERA = {"name": "front", "position": [1.2, 0.0, 0.75], "look_at": [0.5, 0.0, 0.0], "fovy_deg": 45,
          "width": 640, "height": 480}
BIG_WORDS = frozenset({"big", "large", "huge", "tall", "long"})
SIDE_RANKS = {"leftmost": ("left", 1), "rightmost": ("right", 1), "frontmost": ("front", 1),
              "backmost": ("back", 1), "nearest": ("front", 1), "farthest": ("back", 1)}
# Unit direction (x, y) of "toward that side" in the speaker's frame.
SIDES = {"left": (0.0, -1.0), "right": (0.0, 1.0), "front": (1.0, 0.0), "back": (-1.0, 0.0)}
RELATION_SIDES = {"left_of": "left", "right_of": "right", "in_front_of": "front", "behind": "back"}


@dataclass(frozen=True)
class Placed:
    """One object on the table and why it is there."""

    instance: str
    name: str
    colour: str | None
    x: float
    y: float
    yaw_deg: float
    role: str  # target / decoy (same class) / anchor / distractor / sound_alike


@dataclass(frozen=True)
class SpokenScene:
    """A corpus command with the table it is said at; ``target`` is the instance it means."""

    text: str
    language: str
    index: int  # position in the corpus (even = dev, odd = held-out)
    kind: str  # plain / colour / relation / selector
    objects: tuple[Placed, ...]
    target: str
    sound_alike: str | None  # the library name placed because it sounds like the target's, if any
    robot: str = "panda"

    def scene_yaml(self) -> str:
        objects = [{"name": p.name, "instance": p.instance, "position": [round(p.x, 4), round(p.y, 4)],
                    "yaw_deg": round(p.yaw_deg, 1), **({"colour": p.colour} if p.colour else {})}
                   for p in self.objects]
        return yaml.safe_dump({"robot": {"name": self.robot}, "table": {"height": 0.0}, "cameras": [CAMERA],
                               "objects": objects}, sort_keys=False)

    def scene(self) -> Scene:
        return parse_scene(self.scene_yaml(), file=f"<spoken scene {self.index}>")


@dataclass(frozen=True)
class Skip:
    """A corpus command no scene was built for, and why."""

    text: str
    language: str
    index: int
    reason: str


def spoken_name(library: ObjectLibrary, name: str, language: str) -> str:
    entry = library.get(name)
    names = entry.synonyms_zh if language == "zh" else entry.synonyms_en
    return names[0] if names else name.replace("_", " ")


def _family(library: ObjectLibrary, name: str) -> str:
    """The base object a size variant belongs to (``cup_large`` -> ``cup``)."""
    return library.get(name).variant_of or name


def sound_alike(library: ObjectLibrary, name: str, language: str, exclude: frozenset[str] = frozenset()) -> str | None:
    """The library object (not ``name``'s own family, not in ``exclude``) whose name sounds most like
    ``name``'s: English phonetic-key distance, Mandarin toneless-pinyin distance (``speech/sounds.py``)."""
    return closest_sounding(library, spoken_name(library, name, language), language, exclude | {_family(library, name)})


def closest_sounding(library: ObjectLibrary, said: str, language: str, exclude: frozenset[str] = frozenset()) -> str | None:
    """The library object (no size variant, no family in ``exclude``) whose name sounds most like ``said``."""
    best: tuple[float, str] | None = None
    for other in sorted(library.names()):
        if _family(library, other) in exclude or other in exclude or library.get(other).variant_of:
            continue
        heard = spoken_name(library, other, language)
        if language == "zh":
            d = sound_distance_zh(pinyin(said), pinyin(heard))
        else:
            d = key_distance_en(phonetic_key(said), phonetic_key(heard))
        if best is None or d < best[0]:
            best = (d, other)
    return None if best is None else best[1]


def unknown_name_scene(text: str, language: str, index: int, unknown: str, library: ObjectLibrary,
                       rng: np.random.Generator, robot: str = "panda") -> SpokenScene:
    """A table for a command naming ``unknown``, an object the library lacks ("pick up the teapot"):
    the object whose name sounds most like it and 1-3 others, none of them meant (``target`` is "");
    the right answer is to refuse or ask, never to move one."""
    table = _Table(library, rng)
    alike = closest_sounding(library, unknown, language)
    if alike is not None:
        table.put_free(alike, table.colour(alike), "sound_alike")
    pool = [n for n in sorted(library.names()) if not library.get(n).variant_of and n != alike]
    for other in rng.permutation(pool)[: int(rng.integers(1, 4))]:
        table.put_free(str(other), table.colour(str(other)), "distractor")
    return SpokenScene(text, language, index, "unknown", tuple(table.placed), "", alike, robot)


def _names(spec: str) -> list[str]:
    return [s for s in str(spec).split("|") if s]


def _intended_name(entry: dict, library: ObjectLibrary) -> str | None:
    names = [n for n in _names(entry["target"]) if n in library.names()]
    if not names:
        return None
    if BIG_WORDS & set(entry.get("sizes") or []):
        large = [n for n in names if library.get(n).variant_of]
        return (large or names)[0]
    small = [n for n in names if not library.get(n).variant_of]
    return (small or names)[0]


def _radius(library: ObjectLibrary, name: str) -> float:
    e = library.get(name).extents
    return 0.5 * float(np.hypot(e[0], e[1]))


class _Table:
    """Footprint circles placed so far; places new ones clear of them inside ``REGION``."""

    def __init__(self, library: ObjectLibrary, rng: np.random.Generator) -> None:
        self.library, self.rng, self.placed = library, rng, []

    def fits(self, name: str, x: float, y: float) -> bool:
        r = _radius(self.library, name)
        x0, y0, x1, y1 = REGION
        if not (x0 + r <= x <= x1 - r and y0 + r <= y <= y1 - r):
            return False
        return all(np.hypot(x - p.x, y - p.y) >= r + _radius(self.library, p.name) + GAP_M for p in self.placed)

    def put(self, name: str, colour: str | None, x: float, y: float, role: str) -> Placed:
        p = Placed(f"{role}_{len(self.placed)}", name, colour, float(x), float(y),
                   float(self.rng.uniform(0, 180)), role)
        self.placed.append(p)
        return p

    def put_free(self, name: str, colour: str | None, role: str, tries: int = 200) -> Placed | None:
        x0, y0, x1, y1 = REGION
        for _ in range(tries):
            x, y = self.rng.uniform(x0, x1), self.rng.uniform(y0, y1)
            if self.fits(name, x, y):
                return self.put(name, colour, x, y, role)
        return None

    def colour(self, name: str, avoid: str | None = None) -> str | None:
        options = [c for c in self.library.get(name).colours if c != avoid]
        return str(self.rng.choice(options)) if options else None


def _place_row(table: _Table, name: str, colour: str | None, side: str, rank: int, count: int) -> bool:
    """``count`` instances in a row toward ``side``; the ``rank``-th from that side is the target."""
    dx, dy = SIDES[side]
    step = 2 * _radius(table.library, name) + GAP_M + 0.01
    cx, cy = 0.52, float(table.rng.uniform(-0.05, 0.05))
    offsets = (np.arange(count) - (count - 1) / 2) * step
    # Sorted from the named side inward: the first is furthest toward it.
    points = [(cx + dx * o, cy + dy * o) for o in sorted(offsets, reverse=True)]
    if not all(table.fits(name, x, y) for x, y in points):
        return False
    for k, (x, y) in enumerate(points, start=1):
        table.put(name, colour, x, y, "target" if k == rank else "decoy")
    return True


def _place_relation(table: _Table, name: str, colour: str | None, relation: str, library: ObjectLibrary,
                    anchor_colours: tuple[str | None, ...] = ()) -> str | None:
    """Target, anchor(s) (in ``anchor_colours`` where said) and a same-class decoy placed so that only the
    relation picks the target. Returns why it cannot be built, or None."""
    kind, *refs = relation.split()
    anchors = [_names(r)[0] for r in refs]
    said = dict(enumerate(anchor_colours))
    if any(c and anchors[k] in library.names() and c not in library.get(anchors[k]).colours for k, c in said.items()
           if k < len(anchors)):
        return "the library's anchor has not the said colour"
    if any(a not in library.names() or a == "*" for a in anchors):
        return f"relation anchor {refs} is not one library object"
    if any(_family(library, a) == _family(library, name) for a in anchors):
        return "relation anchor of the target's own class"
    rng = table.rng
    if kind in RELATION_SIDES:
        dx, dy = SIDES[RELATION_SIDES[kind]]
        d = _radius(library, anchors[0]) + _radius(library, name) + GAP_M + 0.002  # clear of the fit test's edge
        # The anchor in the middle with room on both sides; where the table is too short for that (front /
        # behind), the anchor and the target centred together and the decoy beside the anchor.
        shift = 0.0 if all(table.fits(name, 0.51 + sign * dx * d, sign * dy * d) for sign in (1, -1)) else d / 2
        ax, ay = 0.51 - dx * shift + rng.uniform(-0.01, 0.01), -dy * shift + rng.uniform(-0.01, 0.01)
        table.put(anchors[0], said.get(0) or table.colour(anchors[0]), ax, ay, "anchor")
        if _put_all(table, name, colour, ((ax + dx * d, ay + dy * d, "target"),), kind):
            return f"no room for {kind} on this table"
        for ex, ey in ((-dx, -dy), (dy, dx), (-dy, -dx)):  # anywhere but the said side
            if not _put_all(table, name, colour, ((ax + ex * d, ay + ey * d, "decoy"),), kind):
                return None
        return f"no room for a decoy off the {kind} side"
    if kind == "near":
        ay = 0.14 * float(rng.choice((-1, 1)))
        table.put(anchors[0], said.get(0) or table.colour(anchors[0]), 0.46, ay, "anchor")
        d = _radius(library, anchors[0]) + _radius(library, name) + GAP_M + 0.002  # clear of the fit test's edge
        spots = [(0.46 + d * dx, ay - d * dy * np.sign(ay), "target") for dx, dy in ((1, 0), (0, 1), (-1, 0))]
        if all(_put_all(table, name, colour, (spot,), kind) for spot in spots):  # the first that fits
            return f"no room for {kind} on this table"
        for _ in range(200):  # the decoy clearly further from the anchor than the target
            x, y = rng.uniform(REGION[0], REGION[2]), rng.uniform(REGION[1], REGION[3])
            if np.hypot(x - 0.46, y - ay) > d + 0.12 and table.fits(name, x, y):
                table.put(name, colour, x, y, "decoy")
                return None
        return "no room for a far decoy"
    if kind == "between" and len(anchors) == 2:
        y = _radius(library, name) + max(_radius(library, a) for a in anchors) + GAP_M
        table.put(anchors[0], said.get(0) or table.colour(anchors[0]), 0.50, -y, "anchor")
        table.put(anchors[1], said.get(1) or table.colour(anchors[1]), 0.50, y, "anchor")
        table.put(name, colour, 0.50, 0.0, "target")
        return None if table.put_free(name, colour, "decoy") else "no room for a decoy"
    return f"relation {kind!r} not built (needs stacking or is unknown)"


def _put_all(table: _Table, name: str, colour: str | None, spots, kind: str) -> str | None:
    """Instances of ``name`` at (x, y, role) ``spots``, all or none."""
    if not all(table.fits(name, x, y) for x, y, _ in spots):
        return f"no room for {kind} on this table"
    for x, y, role in spots:
        table.put(name, colour, x, y, role)
    return None


def _place_selector(table: _Table, name: str, colour: str | None, selector: str) -> str | None:
    parts = selector.split()
    if parts[0] == "ordinal":
        rank, side = int(parts[1]), (parts[2] if len(parts) > 2 else "left")
    elif parts[1] in SIDE_RANKS:
        side, rank = SIDE_RANKS[parts[1]]
    else:
        return f"superlative {parts[1]!r} needs objects of different sizes"
    if rank > 4:
        return f"ordinal {rank} needs more than 4 in a row"
    return None if _place_row(table, name, colour, side, rank, max(3, rank + 1)) else "the row does not fit"


def _skip_reason(entry: dict, library: ObjectLibrary) -> str | None:
    if entry.get("status", "ok") != "ok":
        return f"status {entry.get('status')}: no intended object"
    if "target" not in entry or entry["target"] == "*":
        return "no single target class (wildcard)"
    if _intended_name(entry, library) is None:
        return "target not in the library"
    colours = entry.get("colours") or []
    if len(colours) > 1:
        return "several colours on one object"
    if colours and colours[0] not in library.get(_intended_name(entry, library)).colours:
        return f"the library's {entry['target']} has no {colours[0]} colour"
    sizes = set(entry.get("sizes") or [])
    if sizes and (entry.get("relation") or entry.get("selector")):
        return "size with a relation or selector"
    return None


def build_scene(entry: dict, index: int, library: ObjectLibrary, rng: np.random.Generator,
                robot: str = "panda", anchor_colours: tuple[str | None, ...] = ()) -> SpokenScene | Skip:
    """The table for corpus entry ``entry`` (at corpus position ``index``), or why there is none.

    ``anchor_colours``: the colour said for each relation anchor (the corpus slots do not hold it;
    the benchmark reads it from the parsed text), None where none was said."""
    language = entry.get("language", "en")
    reason = _skip_reason(entry, library)
    if reason:
        return Skip(entry["text"], language, index, reason)
    name = _intended_name(entry, library)
    assert name is not None
    said = (entry.get("colours") or [None])[0]
    table = _Table(library, rng)
    colour = said or table.colour(name)
    if entry.get("relation"):
        kind, reason = "relation", _place_relation(table, name, colour, str(entry["relation"]), library,
                                                    anchor_colours)
    elif entry.get("selector"):
        kind, reason = "selector", _place_selector(table, name, colour, str(entry["selector"]))
    else:
        kind = "colour" if said else "plain"
        table.put_free(name, colour, "target")
        other = table.colour(name, avoid=colour)
        if said and other and rng.random() < 0.5:  # the colour word decides
            table.put_free(name, other, "decoy")
    if reason:
        return Skip(entry["text"], language, index, reason)
    alike = _add_distractors(table, entry, name, language)
    target = next(p.instance for p in table.placed if p.role == "target")
    return SpokenScene(entry["text"], language, index, kind, tuple(table.placed), target, alike, robot)


def _words(library: ObjectLibrary, name: str) -> set[str]:
    e = library.get(name)
    return {w.lower() for w in (*e.synonyms_en, *e.synonyms_zh)}


def _add_distractors(table: _Table, entry: dict, name: str, language: str) -> str | None:
    """2-4 objects of other classes than the target and anchors; half the time the target's sound-alike.
    Returns the sound-alike's name when one was placed."""
    library, rng = table.library, table.rng
    # Not the target's other names ("cup|cup_large") nor an object sharing a word with it (杯子: cup, mug):
    # the command would rightly mean either.
    taken = {_family(library, p.name) for p in table.placed} | {_family(library, n) for n in _names(entry["target"])
                                                                  if n in library.names()}
    words = _words(library, name)
    taken |= {_family(library, n) for n in library.names() if _words(library, n) & words}
    dest = str(entry.get("destination") or "").split()
    if len(dest) > 1 and dest[1] != "me":  # the place's reference is on the table too
        ref = _names(dest[1])[0]
        if ref in library.names() and _family(library, ref) not in taken and table.put_free(ref, table.colour(ref), "anchor"):
            taken.add(_family(library, ref))
    alike = None
    if rng.random() < 0.5:
        candidate = sound_alike(library, name, language, exclude=frozenset(
            n for n in library.names() if _family(library, n) in taken))
        if candidate and table.put_free(candidate, table.colour(candidate), "sound_alike"):
            alike = candidate
            taken.add(_family(library, candidate))
    want = int(rng.integers(2, 5)) - (alike is not None)
    pool = [n for n in sorted(library.names()) if _family(library, n) not in taken and not library.get(n).variant_of]
    for other in rng.permutation(pool):
        if want <= 0:
            break
        if _family(library, str(other)) in taken:
            continue
        if table.put_free(str(other), table.colour(str(other)), "distractor"):
            taken.add(_family(library, str(other)))
            want -= 1
    return alike
