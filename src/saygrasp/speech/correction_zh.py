"""The Mandarin correction: spans of a transcript that sound like a command word become it.

Whisper hears 柠檬 (ning meng) as 门 (men). Characters inside an exact vocabulary word are known; a
span with an unknown character may become a vocabulary word of the same syllable count that sounds
alike (toneless pinyin, sounds.py). A real word (jieba's dictionary, dictionaries.py), or a span
over known characters, changes only into a word one near sound off. Rules by position: the first
characters of a command that sound like an action, an action after 把, 数 between a side and an
ordinal, and a non-word where a noun stands that reads exactly as a real noun the library lacks.
"""

from __future__ import annotations

import re

from saygrasp.core import lexicon as L
from saygrasp.speech.command_words import Vocabulary
from saygrasp.speech.cover import (
    MAX_DISTANCE, REPLACE_COST, UNKNOWN_COST, Correction, Cover, Span, relax,
)
from saygrasp.speech.dictionaries import mandarin_words, real_noun_homophone
from saygrasp.speech.sounds import pinyin, sound_distance_zh

MAX_SPAN_ZH = 4  # characters replaced at once
# A real Mandarin word, or a span over known characters, changes only into a word this
# close: one near initial or final in two syllables (小子 xiao zi -> 勺子 shao zi, 0.125);
# 锤子 (chui zi) is 0.5 from 勺子 and stays the unknown object it is.
MAX_NEAR_DISTANCE = 0.125
# An action after 把 that is none (地过来, 替过来): one near sound in three syllables.
MAX_ACTION_DISTANCE_ZH = 0.1
# A non-word where a noun stands that reads exactly as a common real noun the library lacks
# (场景录 -> 长颈鹿) becomes it, so the refusal names what was said; it costs as much as a
# vocabulary word 0.3 away, so any vocabulary word close enough wins.
REAL_NOUN_DISTANCE = 0.3

# Mandarin counting words (左起, 从左数: ``core.lexicon.COUNT_FROM_ZH``) lead to an ordinal (第二个, 2个).
_ORDINAL_AHEAD_ZH = re.compile(r"第|[0-9]")
_SIDE_SHU_ORDINAL_ZH = re.compile(r"(?:左边|右边|前面|后面|左|右)([书树输])(?=第)")
_HAN_CHAR = re.compile(r"[\u4e00-\u9fff]")
# A Mandarin command may start with these without an action word (把 ... 放在, 最大的, 那个红色的).
_ZH_STARTERS = frozenset("把将给拿我请帮从在最第这那一离桌")
_ZH_ACTIONS = tuple(L.GIVE_ZH + L.PLACE_ZH + L.PICK_ZH)


class MandarinCorrector:
    """Sound-alike correction of Mandarin transcripts against one command vocabulary."""

    def __init__(self, vocabulary: Vocabulary) -> None:
        self.vocabulary = v = vocabulary
        self._pinyin_zh = [(w, pinyin(w)) for w in v.targets_zh]
        self._actions_zh = [(w, pinyin(w)) for w in v.actions_zh]
        self._singles_zh = [(w, pinyin(w)) for w in v.singles_zh]

    def correct(self, text: str) -> Correction:
        chars = list(text)
        n = len(chars)
        if not _HAN_CHAR.search(text):
            return Correction(text)
        # Characters inside an exact vocabulary word are known; cut[k]: the gap before
        # character k lies inside a known word of two or more (no span starts or ends there).
        covered = [not _HAN_CHAR.match(c) for c in chars]
        cut = [False] * (n + 1)
        for w in self.vocabulary.known_zh:
            start = text.find(w)
            while start >= 0:
                for k in range(start, start + len(w)):
                    covered[k] = True
                for k in range(start + 1, start + len(w)):
                    cut[k] = True
                start = text.find(w, start + 1)
        syllables = pinyin(text)
        if len(syllables) != n:  # pypinyin kept a non-Han run together: align by character instead
            syllables = [pinyin(c)[0] if _HAN_CHAR.match(c) else c for c in chars]
        action_spans = [s for s in (self._action_start_zh(text, syllables), self._action_after_ba_zh(text, syllables, cut))
                        if s is not None] + self._count_after_side_zh(text)
        if all(covered) and not action_spans:
            return Correction(text)
        best: list[Cover | None] = [None] * (n + 1)
        best[0] = (0.0, [], [])
        for i in range(n):
            if best[i] is None:
                continue
            cost, out, changes = best[i]
            relax(best, i + 1, (cost + (0.0 if covered[i] else UNKNOWN_COST), out + [chars[i]], changes))
            for start, j, word, d in action_spans:
                if start == i:  # a command without its action is worse than a changed word
                    relax(best, j, (cost + REPLACE_COST * d - UNKNOWN_COST, out + [word], changes + [(text[i:j], word)]))
            if cut[i]:
                continue
            if not covered[i] and self._isolated(covered, chars, i):
                # One unknown character between known words: a one-character noun (or 里) of
                # the same sound ("放到晚和盘子之间" -> 碗, "碗粒的橙子" -> 里).
                found = self._best_zh(syllables[i : i + 1], self._singles_zh, 0.0)
                if found is not None and found[0] != chars[i]:
                    relax(best, i + 1, (cost, out + [found[0]], changes + [(chars[i], found[0])]))
            unknown = 0
            for j in range(i + 1, min(n, i + MAX_SPAN_ZH) + 1):
                if not _HAN_CHAR.match(chars[j - 1]):
                    break
                unknown += not covered[j - 1]
                if not unknown or cut[j]:
                    continue  # only spans with an unknown character, and no known word cut in two
                # A real word, or a span over known characters, only changes into a word that
                # sounds the same or one near sound off (小子 -> 勺子, 一拉罐 -> 易拉罐, 节目 -> 积木).
                near = unknown < j - i or text[i:j] in mandarin_words()
                found = self._best_zh(syllables[i:j], self._pinyin_zh, MAX_NEAR_DISTANCE if near else MAX_DISTANCE)
                if found is None and not near and j - i >= 2 and self._noun_slot(text, covered, i, j):
                    noun = real_noun_homophone(tuple(syllables[i:j]))
                    found = (noun, REAL_NOUN_DISTANCE) if noun else None
                if found is None or found[0] == text[i:j]:
                    continue
                word, d = found
                if word in L.COUNT_FROM_ZH and not _ORDINAL_AHEAD_ZH.search(text, j):
                    continue  # "counting from the left" counts to an ordinal: 桌器剪刀 (抓起) is no 左起剪刀
                relax(best, j, (cost + REPLACE_COST * d + 0.01 * (j - i), out + [word], changes + [(text[i:j], word)]))
        _, out, changes = best[n]
        if not changes:
            return Correction(text)
        return Correction("".join(out), tuple(changes))

    @staticmethod
    def _count_after_side_zh(text: str) -> list[Span]:
        """(start, end, "数", 0) for 书 / 树 / 输 (shu) between a side and an ordinal: "左边书第二个碗"
        is "左边数第二个碗" (counting from the left), a homophone the sound-alike search cannot
        see, since 书 (book) is a word of its own."""
        return [(m.start(1), m.end(1), "数", 0.0) for m in _SIDE_SHU_ORDINAL_ZH.finditer(text)]

    @staticmethod
    def _noun_slot(text: str, covered: list[bool], i: int, j: int) -> bool:
        """text[i:j] follows a known word and ends the command or comes before 的 or a relation word."""
        if i == 0 or not covered[i - 1] or not _HAN_CHAR.match(text[i - 1]):
            return False
        rest = text[j:]
        return not rest or not _HAN_CHAR.match(rest[0]) or rest.startswith(("的", *L.RELATIONS_ZH))

    @staticmethod
    def _isolated(covered: list[bool], chars: list[str], i: int) -> bool:
        """Character i is unknown and its neighbours are known words or punctuation."""
        return ((i == 0 or covered[i - 1]) and (i + 1 == len(chars) or covered[i + 1])
                and bool(_HAN_CHAR.match(chars[i])))

    @staticmethod
    def _best_zh(heard: list[str], pool: list[tuple[str, list[str]]], max_distance: float = MAX_DISTANCE) -> tuple[str, float] | None:
        found = None
        for word, py in pool:
            if len(py) != len(heard):  # syllable counts differ: too loose a match for Mandarin
                continue
            d = sound_distance_zh(heard, py)
            if d <= max_distance and (found is None or d < found[1]):
                found = (word, d)
        return found

    def _action_start_zh(self, text: str, syllables: list[str]) -> Span | None:
        """(start, end, action, distance) when the command's first characters sound like an action but are none."""
        i = 0
        while i < len(text) and not _HAN_CHAR.match(text[i]):
            i += 1
        for f in sorted(L.FILLERS_ZH, key=len, reverse=True):
            if text.startswith(f, i):
                i += len(f)
                break
        rest = text[i:]
        if not rest or rest.startswith(_ZH_ACTIONS) or rest[0] in _ZH_STARTERS:
            return None
        found = None
        for j in range(i + 2, min(len(text), i + 3) + 1):
            if j >= len(text) or not all(_HAN_CHAR.match(c) for c in text[i:j]):
                break
            cand = self._best_zh(syllables[i:j], self._actions_zh)
            if cand is not None and (found is None or cand[1] < found[3]):
                found = (i, j, cand[0], cand[1])
        return found

    def _action_after_ba_zh(self, text: str, syllables: list[str], cut: list[bool]) -> Span | None:
        """(start, end, action, distance) for "把 <object> <sound-alike of an action>" with no action
        after 把 ("把手机地过来" -> 递过来): 把 announces its verb, so a span that sounds like one is it."""
        ba = text.find("把")
        if ba < 0 or any(a in text[ba + 1 :] for a in _ZH_ACTIONS):
            return None
        found = None
        for i in range(ba + 2, len(text)):
            if cut[i]:
                continue
            for j in range(i + 2, min(len(text), i + 3) + 1):
                if cut[j] or not all(_HAN_CHAR.match(c) for c in text[i:j]):
                    continue
                cand = self._best_zh(syllables[i:j], self._actions_zh, MAX_ACTION_DISTANCE_ZH)
                if cand is not None and (found is None or cand[1] < found[3]):
                    found = (i, j, cand[0], cand[1])
        return found
