"""What a command may say: the words the parsers understand, and the phrases a misheard span may become.

Built from the shared lexicon (``core.lexicon``: actions, relations, ordinals, colours, sizes) and the
object library's names and synonyms; nothing here comes from the test corpus. The correction
(correction.py) and the sound-alike readings (candidates.py) draw on it.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from typing import TYPE_CHECKING

from saygrasp.core import lexicon as L

if TYPE_CHECKING:
    from saygrasp.objects.library import ObjectLibrary


def words_of_phrases(phrases: Iterable[str]) -> set[str]:
    """The lower-case words of ``phrases`` ("dry-erase marker" -> dry, erase, marker)."""
    return {w for p in phrases for w in p.lower().replace("-", " ").replace("_", " ").split()}


@dataclass(frozen=True)
class Vocabulary:
    """What a command may say. ``known_*``: every word the parsers understand
    (kept as heard); ``objects_en`` / ``modifiers_en`` / ``spatial_en``: the
    phrases an unknown span may become, by slot; ``actions_en``: only for the
    first words of a command. Function words ("the", "and") are never targets,
    so they are not conjured from noise."""

    known_en: frozenset[str]
    objects_en: tuple[str, ...]
    modifiers_en: tuple[str, ...]
    spatial_en: tuple[str, ...]
    actions_en: tuple[str, ...]
    starters_en: frozenset[str]
    known_zh: tuple[str, ...]
    targets_zh: tuple[str, ...]
    actions_zh: tuple[str, ...]
    singles_zh: tuple[str, ...] = ()

    @classmethod
    def from_library(cls, library: ObjectLibrary | None) -> Vocabulary:
        entries = list(library) if library is not None else []
        objects_en = {e.name.replace("_", " ").removesuffix(" large") for e in entries}
        objects_en |= {s.lower() for e in entries for s in e.synonyms_en}
        colours = set(L.COLOURS_EN) | {c for e in entries for c in e.colours}
        # Words that come before a noun: only replaced when a word follows.
        modifiers = colours | set(L.SIZES_EN) | set(L.SUPERLATIVES_EN) | set(L.ORDINALS_EN)
        spatial = set(L.DIRECTIONS_EN) | {"behind", "between", "beside", "next", "middle", "table"}
        relation_words = words_of_phrases(" ".join(k) for k in L.RELATIONS_EN)
        actions = {" ".join(k) for k in L.ACTIONS_EN} | {"pick up", "put down", "set down"}
        # Starting words that make a sentence a command or a question (no action rule for them).
        starters = (set(L.ACTION_VERBS_EN) | set(L.DETERMINERS_EN) | L.STATEMENT_WORDS_EN | L.CORRECTION_EN
                    | {"i", "can", "could", "may", "let", "would", "will", "you", "please", "and", "then", "put"})
        known = (
            words_of_phrases(objects_en) | modifiers | spatial | relation_words | set(L.LOCATIONS_EN) | words_of_phrases(actions)
            | set(L.STOPWORDS_EN) | words_of_phrases(" ".join(f) for f in L.FILLERS_EN) | set(L.QUANTITY_EN)
            | set(L.CARDINALS_EN) | L.STATEMENT_WORDS_EN | L.CORRECTION_EN | set(L.WILDCARD_HEADS_EN)
            | set(L.SPEAKER_EN) | set(L.DETERMINERS_EN) | set(L.PRONOUNS_EN) | set(L.NP_BOUNDARY_EN)
            | {"telephone", "cellphone"}
        )
        objects_zh = {s for e in entries for s in e.synonyms_zh}
        colours_zh = set(L.COLOURS_ZH)
        actions_zh = set(L.GIVE_ZH) | set(L.PLACE_ZH) | set(L.PICK_ZH)
        words_zh = (
            objects_zh | colours_zh | actions_zh | set(L.SIZES_ZH) | set(L.SUPERLATIVES_ZH) | set(L.RELATIONS_ZH)
            | set(L.DIRECTIONS_ZH) | set(L.FILLERS_ZH) | set(L.DETERMINER_ZH) | set(L.SPEAKER_ZH)
            | set(L.LOCATIONS_ZH) | set(L.WILDCARD_HEADS_ZH) | set(L.QUANTITY_ZH) | set(L.STATEMENT_ZH)
            | set(L.CLAUSE_WORDS_ZH) | set(L.CONJ_AND_ZH) | set(L.CONJ_OR_ZH) | set(L.ZH_NUMBERS)
            | {"的", "把", "最", "第", "个", "在", "从", "数", "起", "离", "它", "给", "到", "里", "上", "要", "和",
               "不", "是", "有", "我", "你", "他", "她", "了", "着", "过", "也", "还", "很", "都", "对", "用", "被"}
        )
        # Replacement targets: object names, colours and relation words of two characters
        # or more, so that noise is never turned into a stray one-character word; also the
        # words that say where counting starts (做起 -> 左起) and spelled ordinals (替三个 -> 第三个).
        ordinals_zh = {"第" + d + "个" for d in "一二三四五六七八九十"}
        targets_zh = objects_zh | colours_zh | set(L.RELATIONS_ZH) | set(L.SUPERLATIVES_ZH) | set(L.COUNT_FROM_ZH) | ordinals_zh
        # One-character nouns and 里 (in): only an isolated character of the same sound becomes one.
        singles_zh = {w for w in objects_zh if len(w) == 1} | {"里"}
        return cls(
            known_en=frozenset(known),
            objects_en=tuple(sorted(objects_en)), modifiers_en=tuple(sorted(modifiers)),
            spatial_en=tuple(sorted(spatial)), actions_en=tuple(sorted(actions)),
            starters_en=frozenset(starters),
            known_zh=tuple(sorted(words_zh, key=len, reverse=True)),
            targets_zh=tuple(sorted(w for w in targets_zh if len(w) >= 2)),
            actions_zh=tuple(sorted(w for w in actions_zh if len(w) >= 2)),
            singles_zh=tuple(sorted(singles_zh)),
        )
