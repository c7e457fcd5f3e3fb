"""Scene files: read YAML into a ``Scene``, every problem mapped back to its line.

``parse_scene`` checks the structure (types, ranges, unknown fields; pydantic
locations mapped to YAML lines through the node marks of ``yaml.compose``),
``check_scene_file`` also the meaning (``scene_checks.py``) and, for packed
layouts, that the objects fit. Built-in scenes live in ``sim/scenes/``.
"""

from __future__ import annotations

import difflib
from pathlib import Path

import yaml
from pydantic import ValidationError

from saygrasp.core.errors import SceneError
from saygrasp.core.safe_yaml import MAX_YAML_BYTES, YamlInputError, load_yaml, read_text_capped
from saygrasp.objects.library import ObjectLibrary
from saygrasp.sim.clutter import place_scene_objects
from saygrasp.sim.scene import (FIX_SEP, CameraSpec, LightSpec, ObjectSpec, PlacementSpec, RobotSpec, Scene, SceneIssue,
                                TableSpec, short_repr, issues_error)
from saygrasp.sim.scene_checks import semantic_issues
from saygrasp.sim.yaml_lines import key_line, value_line

_FIXES = {
    "extra_forbidden": "remove it or check its spelling against docs/scene_format.md",
    "missing": "add this field",
    "literal_error": "use one of the allowed values",
    "finite_number": "write a finite number (not .nan or .inf)",
    "float_type": "write a plain number (no quotes, not true/false)",
    "int_type": "write a whole number without a decimal point (no quotes, not true/false)",
    "bool_type": "write true or false",
    "string_type": "write text (a name), not a number or list",
    "string_pattern_mismatch": "use one line of printable text",
    "greater_than": "use a larger value (see docs/scene_format.md for the range)",
    "greater_than_equal": "use a larger value (see docs/scene_format.md for the range)",
    "less_than": "use a smaller value (see docs/scene_format.md for the range)",
    "less_than_equal": "use a smaller value (see docs/scene_format.md for the range)",
    "too_long": "use fewer entries",
    "too_short": "add the missing entries",
    "tuple_type": "write a list like [0.5, 0.0, 0.1]",
    "list_type": "write a list like [0.5, 0.0, 0.1]",
    "model_type": "write a mapping (key: value lines)",
    "dict_type": "write a mapping (key: value lines)",
}
# Types whose message is clearer with the value that was given.
_ECHO_INPUT = {"finite_number", "float_type", "int_type", "bool_type", "string_type", "greater_than", "greater_than_equal",
               "less_than", "less_than_equal", "float_parsing", "int_parsing", "int_from_float"}


def _pydantic_issues(err: ValidationError, root: yaml.Node | None, file: str) -> list[SceneIssue]:
    issues = []
    for e in err.errors():
        loc = tuple(p for p in e["loc"] if not (isinstance(p, str) and p.startswith(("function-", "tagged-"))))
        # Union branches (e.g. "str" / "list[float]") add type names to loc; drop them.
        clean = tuple(p for i, p in enumerate(loc) if isinstance(p, int) or p in _known_fields() or (i == len(loc) - 1 and e["type"] == "extra_forbidden"))
        line = key_line(root, clean) if e["type"] == "extra_forbidden" else value_line(root, clean)
        msg = e["msg"].removeprefix("Value error, ")
        if e["type"] in _ECHO_INPUT:
            msg = f"{msg}, got {short_repr(e['input'])}"
        own_fix = None
        if FIX_SEP in msg:
            msg, own_fix = msg.split(FIX_SEP, 1)
        if e["type"] == "extra_forbidden":
            msg = f"unknown field {clean[-1]!r}" if clean else "unknown field"
            close = difflib.get_close_matches(str(clean[-1]), sorted(_known_fields()), n=1) if clean else []
            fix = f"did you mean {close[0]!r}? Otherwise remove it" if close else _FIXES["extra_forbidden"]
        else:
            fix = own_fix or _FIXES.get(e["type"], "see docs/scene_format.md for the field's type and range")
        issues.append(SceneIssue(file, line, ".".join(str(p) for p in clean), msg, fix))
    return issues


def _known_fields() -> set[str]:
    names: set[str] = set()
    for m in (Scene, RobotSpec, TableSpec, CameraSpec, LightSpec, ObjectSpec, PlacementSpec):
        names.update(m.model_fields)
    return names


def parse_scene(text: str, file: str = "<scene>", path: Path | None = None) -> Scene:
    """Parse and structurally validate scene YAML (no library checks)."""
    if len(text) > MAX_YAML_BYTES:
        raise issues_error([SceneIssue(file, None, "", f"scene text is longer than {MAX_YAML_BYTES // 1000} kB",
                                        "a scene file is a short text file; check that this is the right file")])
    try:
        # Duplicate keys, alias bombs, deep nesting and tags are refused here, with their line.
        root, data = load_yaml(text)
    except YamlInputError as err:
        raise issues_error([SceneIssue(file, err.line, "", err.problem, err.fix)]) from None
    if data is None:
        data = {}
    if not isinstance(data, dict):
        raise issues_error([SceneIssue(file, 1, "", "a scene file must be a mapping (key: value lines)", "see docs/scene_format.md for an example")])
    try:
        scene = Scene.model_validate(data)
    except ValidationError as err:
        raise issues_error(_pydantic_issues(err, root, file)) from None
    scene.attach_source(path, root)
    return scene


def load_scene(path: str | Path, library: ObjectLibrary | None = None, check: bool = True) -> Scene:
    """Read a scene file; with ``check`` also validate it against the library and geometry.

    Raises ``SceneError`` naming the first problem (``err.issues`` holds all).
    ``library`` defaults to the built-in object library.
    """
    path = Path(path)
    scene, issues = check_scene_file(path, library) if check else (_read(path), [])
    if issues:
        raise issues_error(issues)
    assert scene is not None
    return scene


BUILTIN_SCENES_DIR = Path(__file__).parent / "scenes"


def builtin_scenes() -> list[str]:
    """Names of the scenes shipped with saygrasp (``tabletop_packed``, ...)."""
    return sorted(p.stem for p in BUILTIN_SCENES_DIR.glob("*.yaml"))


def resolve_scene_path(path: str | Path) -> Path:
    """A file path, or the name of a built-in scene (``tabletop_packed``)."""
    path = Path(path)
    if not path.exists() and path.suffix == "" and (BUILTIN_SCENES_DIR / f"{path.name}.yaml").is_file():
        return BUILTIN_SCENES_DIR / f"{path.name}.yaml"
    return path


def _read(path: Path) -> Scene:
    path = resolve_scene_path(path)
    if not path.exists() and not path.is_symlink():
        raise SceneError(
            f"scene file {path} does not exist",
            f"check the path (relative paths start from the current folder) or use a built-in scene: {', '.join(builtin_scenes())}",
        )
    try:
        # Folders, special files, unreadable, non-UTF-8 and oversized files (capped at 1 MB read) are refused.
        text = read_text_capped(path, what="scene file")
    except YamlInputError as err:
        raise SceneError(err.problem, err.fix) from None
    return parse_scene(text, str(path), path.resolve())


def check_scene_file(path: str | Path, library: ObjectLibrary | None = None) -> tuple[Scene | None, list[SceneIssue]]:
    """All problems of a scene file (empty list = ok). Never raises for bad content."""
    path = Path(path)
    try:
        scene = _read(path)
    except SceneError as err:
        issues = getattr(err, "issues", None)
        return None, issues or [SceneIssue(str(path), None, "", err.problem, err.fix)]
    if library is None:
        library = ObjectLibrary.builtin()
    issues = semantic_issues(scene, library)
    if not issues and scene.placement is not None and scene.placement.layout == "packed":
        # Packing is cheap (~0.1 s): try it, so that "does not fit" shows up here and not at build time.
        try:
            place_scene_objects(scene, library)
        except SceneError as err:
            issues.append(SceneIssue(str(path), scene.line_of(("placement",)), "placement", err.problem, err.fix))
    return scene, issues

