"""Where a value sits in a YAML file: pydantic locations mapped back to lines.

``yaml.compose`` keeps a mark (line, column) on every node; a pydantic error's
location (``("objects", 2, "position")``) is walked down the node tree to the
deepest node found.
"""

from __future__ import annotations

import yaml

Location = tuple[str | int, ...]


def value_line(node: yaml.Node | None, loc: Location) -> int | None:
    """1-based line of the YAML node at pydantic location ``loc`` (deepest node found)."""
    if node is None:
        return None
    line = node.start_mark.line + 1
    for key in loc:
        if isinstance(node, yaml.MappingNode):
            for k, v in node.value:
                if k.value == key:
                    # An unknown key points at the key itself; values at their value.
                    node, line = v, v.start_mark.line + 1
                    break
            else:
                return line
        elif isinstance(node, yaml.SequenceNode) and isinstance(key, int) and key < len(node.value):
            node = node.value[key]
            line = node.start_mark.line + 1
        else:
            return line
    return line


def key_line(node: yaml.Node | None, loc: Location) -> int | None:
    """Line of the key (not the value) for the last element of ``loc``."""
    parent = loc[:-1]
    n = node
    for key in parent:
        if isinstance(n, yaml.MappingNode):
            n = next((v for k, v in n.value if k.value == key), None)
        elif isinstance(n, yaml.SequenceNode) and isinstance(key, int) and key < len(n.value):
            n = n.value[key]
        else:
            n = None
        if n is None:
            return value_line(node, loc)
    if isinstance(n, yaml.MappingNode):
        for k, _ in n.value:
            if k.value == loc[-1]:
                return k.start_mark.line + 1
    return value_line(node, loc)

