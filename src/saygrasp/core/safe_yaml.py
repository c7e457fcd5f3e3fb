"""Reading a user's YAML file without surprises: capped size, no duplicate keys, no alias bombs.

PyYAML on its own takes the last of two equal keys without a word, expands an
"exponential laughs" document of a few hundred bytes into millions of nodes once
anything walks it, recurses until Python's stack runs out on deeply nested
brackets, and reads a file of any size. Scene files and object.yaml are small
hand-written files, so every such case is refused here, with the line, as a
``YamlInputError`` (a ``SaygraspError``); callers re-raise it as their own class.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml

from saygrasp.core.errors import SaygraspError

# Generous for hand-written files: the built-in scenes are under 2 kB, object.yaml under 1 kB.
MAX_YAML_BYTES = 1_000_000
# Nodes after expanding aliases (a 100-object scene has a few thousand).
MAX_YAML_NODES = 100_000
# Nesting depth: scene files nest about 5 deep.
MAX_YAML_DEPTH = 64

_Loader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)  # the C parser when PyYAML has it: 10x faster


class YamlInputError(SaygraspError):
    """A YAML file that cannot be used as it is; ``line`` is 1-based or None."""

    def __init__(self, problem: str, fix: str, line: int | None = None) -> None:
        super().__init__(problem, fix)
        self.line = line


def read_text_capped(path: Path, max_bytes: int = MAX_YAML_BYTES, what: str = "file") -> str:
    """UTF-8 text of ``path``, refusing folders, special files, unreadable and oversized files."""
    path = Path(path)
    if path.is_dir():
        raise YamlInputError(f"{path} is a folder, not a {what}", f"give the path of the {what} itself")
    if not path.exists():
        raise YamlInputError(f"{what} {path} does not exist", "check the path (relative paths start from the current folder)")
    if not path.is_file():
        raise YamlInputError(f"{path} is not a regular file", f"give the path of a {what} on disk")
    try:
        with path.open("rb") as fh:
            raw = fh.read(max_bytes + 1)  # never more than the cap, whatever the file's size
    except OSError as err:
        raise YamlInputError(f"cannot read {path}: {err.strerror or err}", "check the file's permissions") from None
    if len(raw) > max_bytes:
        raise YamlInputError(f"{path} is larger than {max_bytes // 1000} kB", f"a {what} is a short text file; check that this is the right file")
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError as err:
        raise YamlInputError(f"{path} is not UTF-8 text (byte {err.start})", "save it as UTF-8 text") from None


def load_yaml(text: str) -> tuple[Any, Any]:
    """(node tree, data) of one YAML document; ``YamlInputError`` for anything that is not plain YAML data."""
    try:
        loader = _Loader(text)
        try:
            root = loader.get_single_node()
            if root is not None:
                _check_tree(root)
                data = loader.construct_document(root)
            else:
                data = None
        finally:
            loader.dispose()
    except yaml.YAMLError as err:
        mark = getattr(err, "problem_mark", None)
        problem = getattr(err, "problem", None) or str(err).splitlines()[0]
        ctx = getattr(err, "context_mark", None)
        if ctx is not None and mark is not None and ctx.line != mark.line:
            problem += f" ({getattr(err, 'context', '') or 'started'} at line {ctx.line + 1})"
        fix = ("use plain values: no tags like !!python/..., no lists or mappings as keys"
               if isinstance(err, yaml.constructor.ConstructorError) else "check indentation, colons and brackets on this line")
        raise YamlInputError(f"malformed YAML: {problem}", fix, mark.line + 1 if mark else None) from None
    except RecursionError:
        raise YamlInputError(f"YAML nested too deeply (over {MAX_YAML_DEPTH} levels)", "flatten the file") from None
    return root, data


def _check_tree(root: yaml.Node) -> None:
    """Refuse duplicate keys, cycles, alias bombs and deep nesting (one pass, memoised per node)."""
    sizes: dict[int, int] = {}
    active: set[int] = set()

    def walk(node: yaml.Node, depth: int) -> int:
        key = id(node)
        if key in sizes:
            return sizes[key]
        line = node.start_mark.line + 1
        if key in active:
            raise YamlInputError("YAML alias refers to itself", "remove the recursive anchor/alias", line)
        if depth > MAX_YAML_DEPTH:
            raise YamlInputError(f"YAML nested too deeply (over {MAX_YAML_DEPTH} levels)", "flatten the file", line)
        active.add(key)
        n = 1
        if isinstance(node, yaml.MappingNode):
            seen: dict[Any, int] = {}
            for k, v in node.value:
                if isinstance(k, yaml.ScalarNode):
                    if k.value in seen and k.value != "<<":
                        raise YamlInputError(
                            f"key {k.value!r} appears twice in one mapping (first at line {seen[k.value]})",
                            "keep one of them: YAML would silently use the last", k.start_mark.line + 1)
                    seen[k.value] = k.start_mark.line + 1
                n += walk(k, depth + 1) + walk(v, depth + 1)
        elif isinstance(node, yaml.SequenceNode):
            n += sum(walk(v, depth + 1) for v in node.value)
        active.discard(key)
        if n > MAX_YAML_NODES:
            raise YamlInputError(f"YAML expands to more than {MAX_YAML_NODES} values (anchors and aliases)",
                                 "write the values out; a scene or object file needs no deep aliasing", line)
        sizes[key] = n
        return n

    walk(root, 0)
