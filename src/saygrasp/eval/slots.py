"""The text corpus of commands and the slot check used by the language and speech benchmarks.

A corpus file (``tests/data/commands_en.yaml``) is a mapping with a default
``language`` and a list ``commands``; each entry has ``text`` and the expected
slots, all optional except ``text``:

    action: pick | place | give            (default pick)
    target: apple | "cup|cup_large" | "*"  (acceptable best object(s); "*" = any object, "the one ...")
    colours: [red], sizes: [big]           (default none)
    relation: "left_of mug" | "between mug bowl"
    selector: "ordinal 2 left" | "superlative biggest"
    destination: "on plate" | "in_front_of me" | "near me"
    status: ok | ambiguous | rejected      (default ok)
    message: words the message must contain (non-ok statuses)

For ``ok`` every slot must match; for ``ambiguous`` / ``rejected`` the status
(and the message words, if given).
"""

from __future__ import annotations

from pathlib import Path

import yaml

from saygrasp.core.command import Command, NounPhrase
from saygrasp.core.errors import SaygraspError
from saygrasp.core.lexicon import (
    SIDE_SUPERLATIVES,
    WILDCARD_HEADS_EN,
    WILDCARD_HEADS_ZH,
)

SLOT_KEYS = frozenset({"text", "language", "action", "target", "colours", "sizes", "relation", "selector",
                       "destination", "status", "message", "note"})


class CorpusError(SaygraspError):
    """A corpus file is missing or malformed."""


def load_corpus(path: str | Path) -> list[dict]:
    """Entries of a corpus file, each with ``language`` filled in."""
    path = Path(path)
    try:
        data = yaml.safe_load(path.read_text(encoding="utf-8"))
    except (OSError, yaml.YAMLError) as err:
        raise CorpusError(f"cannot read corpus {path}: {err}", "check the path and the YAML syntax") from err
    if isinstance(data, list):
        data = {"commands": data}
    if not isinstance(data, dict) or not isinstance(data.get("commands"), list):
        raise CorpusError(f"corpus {path} has no 'commands' list", "write a mapping with 'language' and 'commands'")
    language = data.get("language", "en")
    entries = []
    for k, row in enumerate(data["commands"]):
        if not isinstance(row, dict) or not isinstance(row.get("text"), str):
            raise CorpusError(f"corpus {path} entry {k} has no 'text'", "give every entry a text: field")
        unknown = set(row) - SLOT_KEYS
        if unknown:
            raise CorpusError(f"corpus {path} entry {k} ({row['text']!r}) has unknown keys {sorted(unknown)}",
                              f"use only {sorted(SLOT_KEYS)}")
        entries.append({"language": language, **row})
    return entries


def _names(spec) -> set[str]:
    if isinstance(spec, (list, tuple)):
        return {str(s) for s in spec}
    return set(str(spec).split("|"))


def _np_matches(spec, np_: NounPhrase | None) -> bool:
    if np_ is None:
        return False
    if spec == "*":
        return np_.head in WILDCARD_HEADS_EN | WILDCARD_HEADS_ZH and len(np_.object_names) > 1
    return np_.object_name in _names(spec)


def slot_mismatches(expected: dict, command: Command) -> list[str]:
    """Which expected slots the command gets wrong (empty list = all right)."""
    bad: list[str] = []
    status = expected.get("status", "ok")
    if command.status != status:
        bad.append(f"status {command.status!r} ({command.message}) != {status!r}")
        return bad
    if status != "ok":
        for word in str(expected.get("message", "")).split():
            if word.lower() not in command.message.lower():
                bad.append(f"message {command.message!r} lacks {word!r}")
        return bad
    if command.action != expected.get("action", "pick"):
        bad.append(f"action {command.action} != {expected.get('action', 'pick')}")
    if "target" in expected and not _np_matches(expected["target"], command.target):
        bad.append(f"target {command.target.object_names[:3]} ({command.target.head!r}) not in {expected['target']}")
    for key in ("colours", "sizes"):
        want = sorted(expected.get(key) or [])
        got = sorted(getattr(command.target, key))
        if want != got:
            bad.append(f"{key} {got} != {want}")
    rel = expected.get("relation")
    r = command.relation
    if rel is None and r is not None:
        bad.append(f"unexpected relation {r.kind} {r.reference.object_name}")
    elif rel is not None:
        parts = str(rel).split()
        if r is None:
            bad.append(f"missing relation {rel}")
        elif r.kind != parts[0] or not _np_matches(parts[1], r.reference) or (
                len(parts) > 2 and not _np_matches(parts[2], r.reference2)):
            got = f"{r.kind} {r.reference.object_name} {r.reference2.object_name if r.reference2 else ''}"
            bad.append(f"relation {got.strip()} != {rel}")
    sel = expected.get("selector")
    s = command.selector
    if sel is None and s is not None:
        bad.append(f"unexpected selector {s}")
    elif sel is not None:
        parts = str(sel).split()
        if s is None:
            bad.append(f"missing selector {sel}")
        elif _selector_key(parts) != _selector_key([s.kind, s.index, s.direction] if s.kind == "ordinal"
                                                   else [s.kind, s.superlative]):
            got = f"{s.kind} {s.index} {s.direction}" if s.kind == "ordinal" else f"{s.kind} {s.superlative}"
            bad.append(f"selector {got} != {sel}")
    dest = expected.get("destination")
    d = command.destination
    if dest is None and d is not None:
        bad.append(f"unexpected destination {d.kind} {d.reference.object_name if d.reference else 'me'}")
    elif dest is not None:
        kind, ref, *ref2 = str(dest).split()
        if d is None:
            bad.append(f"missing destination {dest}")
        elif d.kind != kind or (ref == "me") != (d.reference is None) or (ref != "me" and not _np_matches(ref, d.reference)) \
                or (ref2 and not _np_matches(ref2[0], d.reference2)):
            bad.append(f"destination {d.kind} {d.reference.object_name if d.reference else 'me'} != {dest}")
    return bad


def _selector_key(parts: list) -> tuple:
    """(kind, ...) of a selector, the first from a side as that side's superlative: "the first apple
    from the right" selects what "the rightmost apple" does (``lexicon.SIDE_SUPERLATIVES``; perception
    counts from the left when no side is said)."""
    if parts[0] == "ordinal":
        index, direction = int(parts[1]), (parts[2] if len(parts) > 2 and parts[2] else None)
        if index == 1:
            return ("superlative", SIDE_SUPERLATIVES[direction or "left"])
        return ("ordinal", index, direction)
    return ("superlative", parts[1])


def slots_match(expected: dict, command: Command) -> bool:
    """True when ``command`` has every slot of the corpus entry ``expected`` right."""
    return not slot_mismatches(expected, command)

