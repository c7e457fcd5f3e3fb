"""Count the hand-written rules of the speech recogniser: what issue 19 asks to bring down to a quarter.

    python scripts/speech_rules.py            # a table per module and the totals
    python scripts/speech_rules.py --list     # every counted name, with its line

Counted by reading the code (ast), per module of src/saygrasp/speech/ and the modules that judge what
speech heard from above it (app/plausibility.py, app/interpret.py: a rule moved there still counts):
- tuned constants: module-level UPPER_CASE names bound to a number (or a tuple of numbers);
- word and sound tables: module-level UPPER_CASE (or _UPPER) names bound to a literal dict, set,
  frozenset, list or tuple holding strings;
- regexes: calls of re.compile / re.sub / re.search / re.match / re.fullmatch / re.findall / re.split.
Special rules (an if that names a word) are not counted: no reading of the code tells them apart.
"""

from __future__ import annotations

import argparse
import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SRC = ROOT / "src" / "saygrasp"
MODULES = sorted((SRC / "speech").glob("*.py")) + [SRC / "app" / "plausibility.py", SRC / "app" / "interpret.py"]
REGEX_CALLS = {"compile", "sub", "search", "match", "fullmatch", "findall", "split", "finditer", "subn"}


def _is_upper(name: str) -> bool:
    core = name.lstrip("_")
    return bool(core) and core.upper() == core and any(c.isalpha() for c in core)


def _numbers(node: ast.AST) -> bool:
    if isinstance(node, ast.Constant):
        return isinstance(node.value, (int, float)) and not isinstance(node.value, bool)
    if isinstance(node, ast.UnaryOp):
        return _numbers(node.operand)
    if isinstance(node, (ast.Tuple, ast.List)):
        return bool(node.elts) and all(_numbers(e) for e in node.elts)
    return False


def _has_strings(node: ast.AST) -> bool:
    return any(isinstance(n, ast.Constant) and isinstance(n.value, str) for n in ast.walk(node))


def _table(node: ast.AST) -> bool:
    if isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.func.id in ("frozenset", "set", "dict", "tuple"):
        return any(_has_strings(a) for a in node.args)
    return isinstance(node, (ast.Dict, ast.Set, ast.List, ast.Tuple)) and _has_strings(node)


def count(path: Path) -> dict[str, list[tuple[str, int]]]:
    tree = ast.parse(path.read_text(encoding="utf-8"))
    found: dict[str, list[tuple[str, int]]] = {"constants": [], "tables": [], "regexes": []}
    for stmt in tree.body:
        targets = stmt.targets if isinstance(stmt, ast.Assign) else [stmt.target] if isinstance(stmt, ast.AnnAssign) else []
        value = getattr(stmt, "value", None)
        for t in targets:
            if isinstance(t, ast.Name) and _is_upper(t.id) and value is not None:
                if _numbers(value):
                    found["constants"].append((t.id, stmt.lineno))
                elif _table(value):
                    found["tables"].append((t.id, stmt.lineno))
    for node in ast.walk(tree):
        if (isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute) and node.func.attr in REGEX_CALLS
                and isinstance(node.func.value, ast.Name) and node.func.value.id == "re"):
            found["regexes"].append((f"re.{node.func.attr}", node.lineno))
    return found


BASELINE = {"constants": 89, "tables": 30, "regexes": 47}  # when issue 19 asked for a quarter (session 13, 189d825)


def report(listed: bool) -> str:
    totals = {"constants": 0, "tables": 0, "regexes": 0}
    lines = ["| module | tuned constants | word/sound tables | regexes |", "|---|---:|---:|---:|"]
    for path in MODULES:
        found = count(path)
        if not any(found.values()):
            continue
        for k in totals:
            totals[k] += len(found[k])
        lines.append(f"| {path.relative_to(SRC)} | {len(found['constants'])} | {len(found['tables'])} | {len(found['regexes'])} |")
        if listed:
            for k, items in found.items():
                lines += [f"| &nbsp;&nbsp;{k}: `{name}` (line {line}) | | | |" for name, line in items]
    lines.append(f"| **total** | {totals['constants']} | {totals['tables']} | {totals['regexes']} |")
    lines.append(f"| baseline (a quarter of it is the aim) | {BASELINE['constants']} | {BASELINE['tables']} | "
                 f"{BASELINE['regexes']} |")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--list", action="store_true", help="every counted name, with its line")
    p.add_argument("--write", type=Path, help="write the listing as a page (docs/speech_rules.md)")
    args = p.parse_args(argv)
    if args.write:
        import subprocess

        commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True, text=True,
                                check=False).stdout.strip()
        intro = __doc__.split("\n\n", 1)[1].split("\nSpecial rules")[0]
        args.write.write_text(f"# Hand-written rules of speech recognition\n\nMade by `python scripts/speech_rules.py "
                              f"--write docs/speech_rules.md` at `{commit}` (the code, read; no CPU involved).\n\n"
                              f"{intro}\n\n{report(True)}\n", encoding="utf-8")
        return
    print(report(args.list))


if __name__ == "__main__":
    main()
