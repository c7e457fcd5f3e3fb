"""What counts as one typed utterance, for every front end (``saygrasp session``'s stdin lines, the
browser's text box): one sentence of printable text."""

from __future__ import annotations

import unicodedata

MAX_UTTERANCE_CHARS = 500  # a spoken command is a sentence; a longer line is not one


def text_refusal(text: str) -> str:
    """Why ``text`` is not a typed command we will read (a sentence for the user), or "" when it is."""
    if len(text) > MAX_UTTERANCE_CHARS:
        return f"the text has {len(text)} characters; a command is one sentence (at most {MAX_UTTERANCE_CHARS})"
    # Control and invisible format characters (terminal escapes, a right-to-left override) can make
    # the text read one way on screen and parse another.
    if any(unicodedata.category(ch) in ("Cc", "Cf", "Co", "Cs") and ch != "\t" for ch in text):
        return "the text holds control or invisible characters; type a command, e.g. 'pick up the red apple'"
    return ""
