"""Is a spoken command's parse something the user said, or something the recogniser made up?

It judges the parser's ``Command`` with the recogniser's ``Transcript``, so it lives in ``app/``,
above both stages: speech hands on what it heard, language what it read, and neither calls back.

The recogniser corrects Whisper's words against the command vocabulary and rescores the beam's
n best (correction.py, nbest.py); the interpreter may take a sound-alike the table holds
(app/interpret.py). Each step is right on its own terms,
but on a command the library cannot serve (a French sentence, "wash it", 给我一个茶壶) or on
noise they can end in a valid command nobody said. This module looks at the final
parse together with Whisper's own words and raises a doubt when the command rests on
guesses alone; a doubted command is asked back (status "ambiguous"), not executed.

Rules (tuned on the dev half of the recorded corpora with benchmarks/bench_speech.py; it and
the pipeline both call ``review``, ``--no-plausibility`` turns it off there):

- ``nothing_heard``: no word that makes it a command (an action, an object, a colour, a size,
  a superlative, a relation) is Whisper's own; every one came from a correction or a swap.
  "wash it" heard as 刷瓶 became 水瓶 (bottle); 你好几去人 (你好机器人) became 你好积木人.
- ``stacked_superlatives``: two superlatives ("tallest largest", "tiniest littlest") of which at
  least one was guessed: "ramasse la tasse bleue" heard as "RANNEST LIGHT TAST BLUE" became
  "tiniest littlest BLUE", an ok pick of a blue object; people name one superlative at a time.
- ``unread_wildcard`` (Mandarin): the target is "that one" (那个) and a one-character modifier in
  it starts a word no list knows: 给我一个长胡 (Whisper, for 茶壶) is "a long one" only by
  dropping 胡. Whisper's own words, but the parse guesses.
"""

from __future__ import annotations

import dataclasses
import re
from collections.abc import Collection
from dataclasses import dataclass
from difflib import SequenceMatcher
from functools import lru_cache
from typing import TYPE_CHECKING

from saygrasp.core import lexicon as L
from saygrasp.core.command import Command
from saygrasp.core.text import words_en
from saygrasp.speech.transcript import Transcript

if TYPE_CHECKING:
    from saygrasp.objects.library import ObjectLibrary

_HAN = re.compile(r"[\u4e00-\u9fff]")
# Direction words are superlatives only in some readings ("on the left" is a relation).
_EN_DIRECTIONS = frozenset({"left", "right", "front", "back", "rear"})
# Characters of a Mandarin noun phrase that carry no noun: determiners, 的, 最, ordinals, counters.
_ZH_NO_NOUN = frozenset("的最第个只根支瓶本块把颗部那这一二三四五六七八九十两")


@dataclass(frozen=True)
class Doubt:
    """Why a parsed spoken command is not believed: ``rule`` (a short name) and ``message``
    (what the user is told: what was heard and what to do)."""

    rule: str
    message: str


@dataclass(frozen=True)
class _Words:
    """The command-making words of one language: each a tuple of tokens (English words,
    Mandarin characters)."""

    command: frozenset[tuple[str, ...]]
    superlatives: dict[tuple[str, ...], str]


def _tokens(text: str, zh: bool) -> list[str]:
    return _HAN.findall(text) if zh else words_en(text)


@lru_cache(maxsize=8)
def _words(library: ObjectLibrary | None, zh: bool) -> _Words:
    """The library's command words, built once per library and language."""
    entries = list(library) if library is not None else []
    if zh:
        phrases = ({s for e in entries for s in e.synonyms_zh} | set(L.COLOURS_ZH) | set(L.SIZES_ZH)
                   | set(L.GIVE_ZH) | set(L.PLACE_ZH) | set(L.PICK_ZH) | set(L.RELATIONS_ZH) | set(L.DIRECTIONS_ZH))
        superlatives = {tuple("最" + w): p for w, p in L.SUPERLATIVES_ZH.items()}
        command = {tuple(p) for p in phrases} | set(superlatives)
        return _Words(frozenset(command), superlatives)
    nouns = {w for e in entries for label in (e.name.replace("_", " "), *e.synonyms_en) for w in label.lower().split()}
    verbs = {w for phrase in L.ACTIONS_EN for w in phrase} - L.FUNCTION_WORDS_EN
    relations = {w for phrase in L.RELATIONS_EN for w in phrase} - L.FUNCTION_WORDS_EN
    single = (nouns | set(L.COLOURS_EN) | set(L.SIZES_EN) | set(L.SUPERLATIVES_EN) | set(L.ORDINALS_EN)
              | verbs | relations)
    superlatives = {(w,): p for w, p in L.SUPERLATIVES_EN.items() if w not in _EN_DIRECTIONS}
    return _Words(frozenset((w,) for w in single), superlatives)


def _occurrences(tokens: list[str], phrases: Collection[tuple[str, ...]]) -> list[tuple[int, int, tuple[str, ...]]]:
    """(start, end, phrase) for every phrase of ``phrases`` found in ``tokens``."""
    lengths = sorted({len(p) for p in phrases})
    return [(i, i + n, tuple(tokens[i:i + n])) for n in lengths for i in range(len(tokens) - n + 1)
            if tuple(tokens[i:i + n]) in phrases]


def _heard(text: str, raw_text: str, zh: bool) -> tuple[list[str], list[bool]]:
    """The final text's tokens, and for each whether Whisper wrote it (a matching block of its
    own transcript): what corrections and rescoring replaced or added is not heard."""
    tokens, raw = _tokens(text, zh), _tokens(raw_text, zh)
    heard = [False] * len(tokens)
    for block in SequenceMatcher(None, raw, tokens, autojunk=False).get_matching_blocks():
        heard[block.b:block.b + block.size] = [True] * block.size
    return tokens, heard


def doubt(command: Command | None, text: str, raw_text: str, corrections: tuple[tuple[str, str], ...],
          library: ObjectLibrary | None) -> Doubt | None:
    """A reason not to believe ``command`` (the parse of the spoken ``text``, which the
    recogniser made from Whisper's ``raw_text`` through ``corrections``), or None."""
    if command is None or command.status != "ok":
        return None
    zh = bool(_HAN.search(text))
    unread = _unread_wildcard(command) if zh else ""
    if unread:
        return Doubt("unread_wildcard", _message(text, raw_text, f"'{unread}' in it is no word I know"))
    if not corrections or not raw_text or raw_text == text:
        return None  # Whisper's own words, unchanged: nothing was guessed
    words = _words(library, zh)
    tokens, heard = _heard(text, raw_text, zh)
    found = _occurrences(tokens, words.command)
    if found and not any(all(heard[i:j]) for i, j, _ in found):
        return Doubt("nothing_heard", _message(text, raw_text, "none of its command words is what I heard"))
    sup = [(all(heard[i:j]), words.superlatives[p]) for i, j, p in _occurrences(tokens, words.superlatives)]
    if len(sup) >= 2 and not all(h for h, _ in sup):
        return Doubt("stacked_superlatives", _message(text, raw_text, "it names two superlatives at once"))
    return None


def _unread_wildcard(command: Command) -> str:
    """The unread part of a Mandarin "that one" target whose modifier is the first character of
    a word the parser does not know (给我一个长胡: 长 read as "long", 胡 dropped; 一个前前车: 前 read
    as "frontmost"), or "". One-character adjectives bind to the noun they precede, so a known
    character right before an unknown one is part of that noun. An unknown character after
    a determiner or 的 ("红色的那点", Whisper for 那个) is no such case: the parse stands."""
    if command.target.head not in L.WILDCARD_HEADS_ZH:
        return ""
    text = command.target.words
    known, longest = _zh_known()
    i, last = 0, ""
    while i < len(text):  # longest known word first, left to right
        word = next((text[i:i + n] for n in range(min(longest, len(text) - i), 0, -1) if text[i:i + n] in known), "")
        if not word and _HAN.match(text[i]) and text[i] not in _ZH_NO_NOUN and last in _ZH_BOUND_MODIFIERS:
            return last + text[i]
        word = word or text[i]
        last, i = word, i + len(word)
    return ""


_ZH_BOUND_MODIFIERS = frozenset(w for w in (*L.SIZES_ZH, *L.SUPERLATIVES_ZH, *L.COLOURS_ZH) if len(w) == 1)


@lru_cache(maxsize=1)
def _zh_known() -> tuple[frozenset[str], int]:
    """Mandarin words a "that one" phrase may hold besides its head, and the longest one's length."""
    known = frozenset(set(L.WILDCARD_HEADS_ZH) | set(L.DETERMINER_ZH) | set(L.COLOURS_ZH) | set(L.SIZES_ZH)
                      | set(L.SUPERLATIVES_ZH) | set(L.SPEAKER_ZH) | set(L.LOCATIONS_ZH) | set(L.RELATIONS_ZH)
                      | set(L.DIRECTIONS_ZH) | set(_ZH_NO_NOUN))
    return known, max(len(w) for w in known)


def _message(text: str, raw_text: str, why: str) -> str:
    text, raw_text = text.strip(), raw_text.strip()
    heard = f"I heard '{text}'" if raw_text in ("", text) else f"I heard '{raw_text}', which I could only read as '{text}'"
    return f"I am not sure I understood you: {heard}, and {why}. Please say the command again."


def review(command: Command, transcript: Transcript, library: ObjectLibrary | None) -> Command:
    """``command`` (parsed from ``transcript.text``), or, when the transcript gives reason to
    doubt it, the same command as a question: status "ambiguous", the doubt as its message."""
    found = doubt(command, transcript.text, getattr(transcript, "raw_text", "") or "",
                  getattr(transcript, "corrections", ()) or (), library)
    if found is None:
        return command
    return dataclasses.replace(command, status="ambiguous", message=found.message)
