"""Parse a spoken-style command (English or Mandarin) into a typed ``Command`` and print it as JSON.

    python examples/parse_command.py "pick up the red apple left of the mug"

Shows the language stage on its own: no audio, no camera. The library only gives the words
(object names, synonyms, colours) the parser may match.
"""

from __future__ import annotations

import json
import sys

from saygrasp.language.parse import parse
from saygrasp.objects.library import ObjectLibrary


def main(text: str) -> int:
    command = parse(text, ObjectLibrary.builtin())
    print(json.dumps(command.to_dict(), ensure_ascii=False, indent=2))
    if command.status != "ok":  # ambiguous or rejected: the parser says why instead of guessing
        print(f"{command.status}: {command.message}", file=sys.stderr)
    return 0 if command.status == "ok" else 1


if __name__ == "__main__":
    sys.exit(main(" ".join(sys.argv[1:]) or "pick up the red apple left of the mug"))
