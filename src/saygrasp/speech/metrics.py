"""Recognition error rates: WER over words (English), CER over characters (Mandarin)."""

from __future__ import annotations

import re

from saygrasp.speech.sounds import levenshtein

_PUNCT = re.compile(r"[^\w\s']|_", re.UNICODE)
_ZH_TOKEN = re.compile(r"[\u3400-\u9fff0-9a-zA-Z]")


def words_en(text: str) -> list[str]:
    """Lower-case words without punctuation ("Pick up, the mug." -> pick up the mug)."""
    return _PUNCT.sub(" ", text.lower().replace("-", " ")).split()


def chars_zh(text: str) -> list[str]:
    """Han characters (and digits/latin letters), punctuation and spaces dropped."""
    return [c for c in text if _ZH_TOKEN.match(c)]


def edit_distance(ref: list[str], hyp: list[str]) -> int:
    """Levenshtein distance over tokens (unit costs: the word/character error count)."""
    return int(levenshtein(ref, hyp))


def wer(ref: str, hyp: str) -> float:
    r = words_en(ref)
    return edit_distance(r, words_en(hyp)) / max(1, len(r))


def cer(ref: str, hyp: str) -> float:
    r = chars_zh(ref)
    return edit_distance(r, chars_zh(hyp)) / max(1, len(r))
