"""``parse(text, library)``: English or Mandarin text to a ``Command``.

The language is taken from the script (Han characters -> Mandarin, Latin ->
English); Latin text that reads as French, German, Spanish or Italian, and any
other script, is rejected with a message instead of being guessed at.
"""

from __future__ import annotations

import logging
import re
import weakref

from saygrasp.core import lexicon as L
from saygrasp.core.command import Command
from saygrasp.language.assemble import Issue, Pieces, finish
from saygrasp.language.english import EnglishParser
from saygrasp.language.grounding import Grounder
from saygrasp.language.mandarin import MandarinParser
from saygrasp.language.tokens_en import tokenize

log = logging.getLogger(__name__)

_HAN = re.compile(r"[\u4e00-\u9fff]")
_LATIN = re.compile(r"[A-Za-z]")
_OTHER_SCRIPTS = {
    "Japanese": re.compile(r"[\u3040-\u30ff]"),
    "Korean": re.compile(r"[\uac00-\ud7af]"),
    "Russian": re.compile(r"[\u0400-\u04ff]"),
    "Arabic": re.compile(r"[\u0600-\u06ff]"),
    "Greek": re.compile(r"[\u0370-\u03ff]"),
    "Hindi": re.compile(r"[\u0900-\u097f]"),
    "Thai": re.compile(r"[\u0e00-\u0e7f]"),
    "Hebrew": re.compile(r"[\u0590-\u05ff]"),
}
_ACCENTED = re.compile(r"[àâçéèêëîïôûùüÿœæäößñ¿¡]")


_LANGUAGE_NAMES = {"en": "English", "zh": "Mandarin"}


def declared_language_mismatch(text: str, declared: str | None) -> str:
    """For typed text with a language the user declared (``--language``): a sentence saying the text
    is written in the other one, or "" where they agree. A declared language is honoured or refused,
    never silently replaced by what the script says."""
    if declared is None or not text.strip():
        return ""
    detected, _ = detect_language(text)
    if detected is None or detected == declared:
        return ""
    return (f"the command is written in {_LANGUAGE_NAMES[detected]} but --language {declared} says "
            f"{_LANGUAGE_NAMES.get(declared, declared)}; drop --language or give the command in that language")


def detect_language(text: str) -> tuple[str | None, str]:
    """("en" | "zh" | None, why). None means: not a language this parser reads."""
    for name, pat in _OTHER_SCRIPTS.items():
        if pat.search(text):
            return None, name
    han = len(_HAN.findall(text))
    latin = len(_LATIN.findall(text))
    if han and han * 3 >= latin:
        return "zh", ""
    if not latin:
        return None, "no words"
    tokens = [t for t in tokenize(text) if t.isalpha()]
    foreign = {name: sum(t in words for t in tokens) for name, words in L.FOREIGN_MARKERS.items()}
    name, count = max(foreign.items(), key=lambda kv: kv[1])
    english = sum(t in L.STOPWORDS_EN or t in L.COLOURS_EN or any(t in p for p in L.ACTIONS_EN) for t in tokens)
    if (count >= 2 and count >= english) or (_ACCENTED.search(text.lower()) and count >= 1):
        return None, name
    return "en", ""


class Parser:
    """Holds the grounder (embedding model + library index) and both language parsers."""

    def __init__(self, library, model=None) -> None:
        self.grounder = Grounder(library, model=model)
        self.english = EnglishParser(self.grounder)
        self._mandarin: MandarinParser | None = None  # built on first Mandarin command (jieba dictionary ~1 s)

    @property
    def mandarin(self) -> MandarinParser:
        if self._mandarin is None:
            self._mandarin = MandarinParser(self.grounder)
        return self._mandarin

    def prepare(self) -> None:
        """Everything a first command could load (the embedding model and index, the Mandarin
        dictionary), loaded now: a session's turns then all take the same time and memory."""
        self.grounder.prepare()
        self.mandarin

    def parse(self, text: str, language: str | None = None) -> Command:
        if not isinstance(text, str):
            text = "" if text is None else str(text)
        stripped = text.strip()
        if not stripped:
            return finish(Pieces(issues=[Issue("rejected", "the command is empty; say e.g. 'pick up the red apple'")]), language or "en", text)
        if language not in (None, "en", "zh"):
            return finish(Pieces(issues=[Issue("rejected", f"language '{language}' is not supported; use 'en' or 'zh'")]), "en", text)
        # The script decides even when a language is given (a recogniser's guess can be wrong).
        detected, why = detect_language(stripped)
        if detected is None:
            msg = (f"this looks like {why}; I understand English and Mandarin commands" if why != "no words"
                   else "the command has no words; say e.g. 'pick up the red apple'")
            return finish(Pieces(issues=[Issue("rejected", msg)]), language or "en", text)
        if language is not None and detected != language:
            log.debug("language %s given, but the text reads as %s", language, detected)
        language = detected
        if language == "zh":
            return self.mandarin.parse(stripped)
        return self.english.parse(stripped)


# One Parser per library object, so that the embedding index is built once;
# weak keys let a library (and its parser) be garbage-collected.
_PARSERS: "weakref.WeakKeyDictionary" = weakref.WeakKeyDictionary()


def get_parser(library) -> Parser:
    try:
        parser = _PARSERS.get(library)
    except TypeError:  # not weak-referenceable: no caching
        return Parser(library)
    if parser is None:
        parser = Parser(library)
        _PARSERS[library] = parser
    return parser


def prepare(library) -> None:
    """Load the parser's models for ``library`` now (``Parser.prepare``)."""
    get_parser(library).prepare()


def parse(text: str, library, language: str | None = None) -> Command:
    """Parse an English or Mandarin command against ``library`` (an ``ObjectLibrary``)."""
    return get_parser(library).parse(text, language)
