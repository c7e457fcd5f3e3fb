"""Architecture numbers of the source tree: import circles, imports that run against the layers,
imports deferred into function bodies, uses of ``Any``, long modules and functions, docs sizes.

    python scripts/architecture_metrics.py            # the summary
    python scripts/architecture_metrics.py --details  # every offending import, module and function
    python scripts/architecture_metrics.py --json     # the numbers as JSON

Layers (an import may only point to the same package or to a layer below):
core < descriptions (objects, arms) < stages (speech, language, sim, sensors, perception, grasp, robot)
< app < eval < web (the browser front end) < cli. A package importing another package of its own layer
is "sideways".
"""
from __future__ import annotations

import argparse
import ast
import json
import sys
from collections import defaultdict
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SRC = ROOT / "src" / "saygrasp"
DESCRIPTIONS = ("objects", "arms")
STAGES = ("speech", "language", "sim", "sensors", "perception", "grasp", "robot")
LAYER = {"core": 0, "assets": 0, **{d: 1 for d in DESCRIPTIONS}, **{s: 2 for s in STAGES}, "app": 3, "eval": 4, "web": 5, "cli": 6}
MAX_MODULE_LINES = 400
MAX_FUNCTION_LINES = 80


def module_name(path: Path) -> str:
    parts = list(path.relative_to(SRC.parent).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def package_of(module: str) -> str:
    """The top-level package under saygrasp ('saygrasp.robot.ik' -> 'robot'); top-level modules
    (``saygrasp/__init__.py``, ``__main__.py``) count as the command line."""
    parts = module.split(".")
    if len(parts) == 1 or parts[1] not in LAYER:
        return "cli"
    return parts[1]


def imports_of(tree: ast.AST, module: str, is_package: bool) -> list[tuple[str, bool, int]]:
    """(imported saygrasp module, deferred into a function, line) for each import."""
    found: list[tuple[str, bool, int]] = []

    def visit(node: ast.AST, deferred: bool) -> None:
        for child in ast.iter_child_nodes(node):
            inner = deferred or isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef))
            if isinstance(child, ast.Import):
                for alias in child.names:
                    if alias.name.startswith("saygrasp"):
                        found.append((alias.name, deferred, child.lineno))
            elif isinstance(child, ast.ImportFrom):
                if child.level:
                    base = module.split(".")
                    if not is_package:
                        base = base[:-1]
                    base = base[: len(base) - (child.level - 1)]
                    name = ".".join(base + ([child.module] if child.module else []))
                else:
                    name = child.module or ""
                if name.startswith("saygrasp"):
                    found.append((name, deferred, child.lineno))
            elif isinstance(child, ast.If) and _is_type_checking(child.test):
                continue  # typing-only imports are no run-time edges
            visit(child, inner)

    visit(tree, False)
    return found


def _is_type_checking(test: ast.AST) -> bool:
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING")


def resolve(name: str, modules: set[str]) -> str | None:
    while name and name not in modules:
        name = name.rpartition(".")[0]
    return name or None


def strongly_connected(graph: dict[str, set[str]]) -> list[list[str]]:
    """Tarjan's algorithm (iterative); components of more than one module are circles."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    result: list[list[str]] = []
    counter = 0
    for root in graph:
        if root in index:
            continue
        work = [(root, iter(sorted(graph[root])))]
        index[root] = low[root] = counter
        counter += 1
        stack.append(root)
        on_stack.add(root)
        while work:
            node, children = work[-1]
            advanced = False
            for child in children:
                if child not in index:
                    index[child] = low[child] = counter
                    counter += 1
                    stack.append(child)
                    on_stack.add(child)
                    work.append((child, iter(sorted(graph.get(child, ())))))
                    advanced = True
                    break
                if child in on_stack:
                    low[node] = min(low[node], index[child])
            if advanced:
                continue
            work.pop()
            if work:
                low[work[-1][0]] = min(low[work[-1][0]], low[node])
            if low[node] == index[node]:
                component = []
                while True:
                    member = stack.pop()
                    on_stack.discard(member)
                    component.append(member)
                    if member == node:
                        break
                if len(component) > 1:
                    result.append(sorted(component))
    return result


def measure() -> dict:
    files = sorted(p for p in SRC.rglob("*.py") if "__pycache__" not in p.parts)
    modules = {module_name(p): p for p in files}
    names = set(modules)
    graph: dict[str, set[str]] = defaultdict(set)
    upward, sideways, deferred, any_uses = [], [], [], 0
    long_modules, long_functions = [], []
    total_imports = 0
    for module, path in modules.items():
        text = path.read_text()
        tree = ast.parse(text)
        graph.setdefault(module, set())
        lines = text.count("\n") + 1
        if lines > MAX_MODULE_LINES:
            long_modules.append((module, lines))
        for node in ast.walk(tree):
            if isinstance(node, ast.Name) and node.id == "Any":
                any_uses += 1
            elif isinstance(node, ast.Attribute) and node.attr == "Any" and getattr(node.value, "id", "") == "typing":
                any_uses += 1
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                length = (node.end_lineno or node.lineno) - node.lineno + 1
                if length > MAX_FUNCTION_LINES:
                    long_functions.append((f"{module}.{node.name}", length))
        for name, is_deferred, line in imports_of(tree, module, path.name == "__init__.py"):
            target = resolve(name, names)
            if target is None or target == module:
                continue
            total_imports += 1
            if is_deferred:
                deferred.append((module, target, line))
            graph[module].add(target)
            source_pkg, target_pkg = package_of(module), package_of(target)
            if source_pkg == target_pkg:
                continue
            if LAYER[target_pkg] > LAYER[source_pkg]:
                upward.append((module, target, line))
            elif LAYER[target_pkg] == LAYER[source_pkg] and LAYER[source_pkg] > 0:
                sideways.append((module, target, line))
    circles = strongly_connected(graph)
    docs = {p.name: p.stat().st_size for p in sorted((ROOT / "docs").glob("*.md"))}
    return {
        "modules": len(modules),
        "internal_imports": total_imports,
        "circles": circles,
        "upward_imports": upward,
        "sideways_imports": sideways,
        "deferred_imports": deferred,
        "any_uses": any_uses,
        "modules_over_400_lines": sorted(long_modules, key=lambda m: -m[1]),
        "functions_over_80_lines": sorted(long_functions, key=lambda f: -f[1]),
        "docs_bytes": docs,
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--details", action="store_true", help="list every offending import, module and function")
    parser.add_argument("--json", action="store_true", help="print the numbers as JSON")
    args = parser.parse_args(argv)
    m = measure()
    if args.json:
        print(json.dumps(m, indent=1))
        return 0
    print(f"modules {m['modules']}, internal imports {m['internal_imports']}")
    print(f"import circles: {len(m['circles'])}")
    print(f"imports against the layers (upward): {len(m['upward_imports'])}")
    print(f"stage-to-stage imports (sideways): {len(m['sideways_imports'])}")
    print(f"imports deferred into functions: {len(m['deferred_imports'])}")
    print(f"uses of Any: {m['any_uses']}")
    print(f"modules over {MAX_MODULE_LINES} lines: {len(m['modules_over_400_lines'])}")
    print(f"functions over {MAX_FUNCTION_LINES} lines: {len(m['functions_over_80_lines'])}")
    for name in ("architecture.md", "benchmarks.md"):
        if name in m["docs_bytes"]:
            print(f"docs/{name}: {m['docs_bytes'][name] / 1000:.1f} kB")
    if args.details:
        for circle in m["circles"]:
            print("circle:", " <-> ".join(circle))
        for kind in ("upward_imports", "sideways_imports"):
            for source, target, line in m[kind]:
                print(f"{kind.split('_')[0]}: {source}:{line} -> {target}")
        for module, lines in m["modules_over_400_lines"]:
            print(f"long module: {module} {lines}")
        for function, lines in m["functions_over_80_lines"]:
            print(f"long function: {function} {lines}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
