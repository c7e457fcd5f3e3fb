"""Command understanding: text (English or Mandarin) to a typed ``Command``."""

from saygrasp.core.command import (
    Command,
    Destination,
    NounPhrase,
    Relation,
    Selector,
)
from saygrasp.language.parse import Parser, detect_language, parse

__all__ = ["Command", "Destination", "NounPhrase", "Parser", "Relation", "Selector", "detect_language", "parse"]
