"""Other texts the audio may have said: sound-alike swaps of command words.

Whisper base often writes a *valid* command that is not the one spoken: "wide
box" as "white box", "tall" as "toy", "bowl" as "boat". The transcript
correction (``correction.py``) only touches words the vocabulary does not know,
so it cannot help there. This module proposes the alternatives; which one was
said is left to the audio and the table (``hearing.py`` scores each text with Whisper
itself, ``app/interpret.py`` decides against what is in view).

An alternative replaces one word of the transcript by a *slot word* of the
command vocabulary (colours, sizes, object nouns, ordinals, directions,
superlatives, "the") that sounds alike (``sounds.phonetic_key`` distance
<= ``SWAP_DISTANCE``), keeping the transcript's case and punctuation. Numerals
Whisper writes for a spoken word ("2nd") also get their spelled form and
"the". Two grammar swaps (``GRAMMAR_SWAPS``) add the readings Whisper confuses
with the words it wrote: "put" for a leading "pick (up)", "in" for "and" before
a noun phrase. Everything comes from the lexicon and the object library,
nothing from a test corpus.
"""

from __future__ import annotations

import itertools
import re
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

from saygrasp.core import lexicon as L
from saygrasp.speech.command_words import Vocabulary
from saygrasp.speech.sounds import key_distance_en, phonetic_key, pinyin, sound_distance_zh

if TYPE_CHECKING:
    from saygrasp.objects.library import ObjectLibrary

# Alternatives may sound this different (normalised key distance): "toy" ~ "tall"
# (0.5), "boat" ~ "bowl" (0.33); "one" ~ "book" (1.0) is out of reach.
SWAP_DISTANCE = 0.5
MAX_PER_WORD = 4  # alternatives per transcript word, closest first
MAX_SINGLE = 6  # one-word swaps scored per transcript, closest first
MAX_PAIRS = 2  # two-word swaps (of the closest singles at different words)

_TOKEN = re.compile(r"[A-Za-z]+(?:'[a-z]+)?|[0-9]+(?:st|nd|rd|th)?|\s+|[^\sA-Za-z0-9]")
_DIGIT_ORDINAL = re.compile(r"^[0-9]+(?:st|nd|rd|th)$")
_SPELLED = {v: k for k, v in L.ORDINALS_EN.items() if k.isalpha()}


# unsure(start, end): Whisper was unsure of the characters text[start:end] (``acoustic.TextScore.min_prob``).
Unsure = Callable[[int, int], bool]


@dataclass(frozen=True)
class Swap:
    """Word ``index`` (in the token list) becomes ``word``; ``distance`` is how unlike they sound."""

    index: int
    word: str
    distance: float


# Function words Whisper swaps for one another ("get me apple" for "get the apple"):
# they are swapped only within this group, never into content words.
FUNCTION_GROUP = ("the", "a", "me")


# Grammar words Whisper confuses, each a pattern and the reading it may have been: "Put the pen
# beside the phone" heard as "Pick up the pen ..." (the free decode's prompt examples start with
# "Pick up"), "drop the ball in the bowl" as "... ball and the bowl". Proposed only where
# Whisper was unsure of the words, as every swap; the audio decides.
GRAMMAR_SWAPS = (
    (re.compile(r"^\W*(pick(?: up)?)\b", re.I), "put"),
    (re.compile(r"\b(and)(?= (?:the|a)\b)", re.I), "in"),
)


def _slot_words(library: ObjectLibrary | None) -> list[str]:
    entries = list(library) if library is not None else []
    # Object nouns: the names' words and the last word of each synonym ("tea" of "tea mug" is no noun).
    nouns = {w for e in entries for w in e.name.replace("_", " ").split()}
    nouns |= {s.lower().split()[-1] for e in entries for s in e.synonyms_en if s.strip()}
    nouns -= {"large", "of", "a", "with", "the"} | set(L.COLOURS_EN) | set(L.SIZES_EN)
    colours = {c for c, canonical in L.COLOURS_EN.items() if c == canonical} | {c for e in entries for c in e.colours}
    ordinals = {w for w in L.ORDINALS_EN if w.isalpha() and L.ORDINALS_EN[w] <= 5}
    words = (nouns | colours | set(L.SIZES_EN) | ordinals | set(L.DIRECTIONS_EN)
             | {w for w in L.SUPERLATIVES_EN if w.isalpha()} | {"one"})
    return sorted(w for w in words if w.isalpha())


class CandidateGenerator:
    """Sound-alike alternatives of English transcripts for one library's vocabulary."""

    def __init__(self, library: ObjectLibrary | None = None) -> None:
        words = _slot_words(library)
        self.pool = [(w, phonetic_key(w)) for w in words]
        # Only slot words and words the parsers do not know are swapped: actions,
        # relation words and fillers ("pick", "up", "from") are heard well, and
        # swapping them would spend the scoring on readings nobody says.
        self._slot = frozenset(words)
        self._known = Vocabulary.from_library(library).known_en

    def swappable(self, word: str) -> bool:
        low = word.lower()
        return (low in self._slot or low in FUNCTION_GROUP or low not in self._known
                or bool(_DIGIT_ORDINAL.match(low)))

    def alternatives(self, word: str) -> list[tuple[str, float]]:
        """Slot words that sound like ``word`` (closest first, at most ``MAX_PER_WORD``)."""
        low = word.lower()
        if _DIGIT_ORDINAL.match(low):
            # A numeral may be an ordinal Whisper wrote as digits, or a word it misheard ("2nd" for "the").
            spelled = _SPELLED.get(L.ORDINALS_EN.get(low, 0))
            return [(w, 0.0) for w in (spelled, "") if w is not None]
        if low in FUNCTION_GROUP:
            return [(w, 0.25) for w in FUNCTION_GROUP if w != low]
        key = phonetic_key(low)
        if not key:
            return []
        found = []
        for w, k in self.pool:
            if w == low or abs(len(k) - len(key)) > max(1, len(key) // 2):
                continue
            d = key_distance_en(key, k)
            if d <= SWAP_DISTANCE:
                found.append((w, d))
        found.sort(key=lambda x: (x[1], x[0]))
        return found[:MAX_PER_WORD]

    def swaps(self, text: str, unsure: Unsure | None = None) -> tuple[list[str], list[Swap]]:
        """The text's tokens and every one-word swap, closest first (only of words
        ``unsure(start, end)`` says Whisper was unsure of, when given)."""
        tokens = _TOKEN.findall(text)
        starts = list(itertools.accumulate((len(t) for t in tokens), initial=0))
        out = [Swap(i, w, d) for i, t in enumerate(tokens)
               if t[0].isalnum() and self.swappable(t) and (unsure is None or unsure(starts[i], starts[i + 1]))
               for w, d in self.alternatives(t)]
        out.sort(key=lambda s: s.distance)
        return tokens, out

    def candidates(self, text: str, unsure: Unsure | None = None) -> list[str]:
        """Alternative texts of the transcript (one- and two-word swaps), without the transcript itself."""
        if not text:
            return []
        found: list[str] = []
        tokens, swaps = self.swaps(text, unsure)
        singles = swaps[:MAX_SINGLE]
        pairs = [(a, b) for a, b in itertools.combinations(singles, 2) if a.index != b.index][:MAX_PAIRS]
        for group in [(s,) for s in singles] + pairs:
            new = list(tokens)
            for s in group:
                new[s.index] = _same_case(tokens[s.index], s.word)
            found.append(re.sub(r" {2,}", " ", "".join(new)).strip())
        for pattern, word in GRAMMAR_SWAPS:
            m = pattern.search(text)  # group 1: the words to swap
            if m is not None and (unsure is None or unsure(m.start(1), m.end(1))):
                found.append(text[:m.start(1)] + _same_case(m.group(1), word) + text[m.end(1):])
        return [c for c in dict.fromkeys(found) if c != text]


def _same_case(heard: str, word: str) -> str:
    return word[:1].upper() + word[1:] if heard[:1].isupper() else word


# ---------------------------------------------------------------- Mandarin

# Toneless-pinyin distance (``sounds.sound_distance_zh``, 0..1 per syllable
# averaged) up to which a span of the transcript may become a vocabulary word:
# 灰线面 (hui xian mian) ~ 最前面 (zui qian mian) is 0.17.
ZH_SWAP_DISTANCE = 0.35
_HAN = re.compile(r"[\u4e00-\u9fff]")


@dataclass(frozen=True)
class SpanSwap:
    start: int
    end: int
    word: str
    distance: float


class MandarinCandidateGenerator:
    """Sound-alike alternatives of Mandarin transcripts: spans of characters that sound
    like a vocabulary word (objects, colours, directions, superlatives, actions) become it."""

    def __init__(self, library: ObjectLibrary | None = None) -> None:
        v = Vocabulary.from_library(library)
        entries = list(library) if library is not None else []
        words = (set(v.targets_zh) | set(v.actions_zh) | {s for e in entries for s in e.synonyms_zh}
                 | {d + s for d in ("左", "右", "前", "后") for s in ("边", "面")} | {"旁边", "中间", "里面"}
                 | {"最" + w for w in L.SUPERLATIVES_ZH})
        self.pool = [(w, pinyin(w)) for w in sorted(words) if w and all(_HAN.match(c) for c in w)]
        self._known = tuple(w for w in v.known_zh if len(w) >= 2)

    def _cuts_word(self, text: str) -> list[bool]:
        """cut[k]: a known word of the transcript spans the gap before character k (no swap may start or end there)."""
        cut = [False] * (len(text) + 1)
        for w in self._known:
            start = text.find(w)
            while start >= 0:
                for k in range(start + 1, start + len(w)):
                    cut[k] = True
                start = text.find(w, start + 1)
        return cut

    def swaps(self, text: str, unsure: Unsure | None = None) -> list[SpanSwap]:
        chars = list(text)
        syllables = pinyin(text)
        if len(syllables) != len(chars):
            syllables = [pinyin(c)[0] if _HAN.match(c) else c for c in chars]
        cut = self._cuts_word(text)
        out = []
        for i in range(len(chars)):
            if cut[i]:
                continue
            for j in range(i + 1, min(len(chars), i + 4) + 1):
                if not _HAN.match(chars[j - 1]):
                    break
                if cut[j]:
                    continue  # would split a known word ("放在", "海绵")
                if unsure is not None and not unsure(i, j):
                    continue
                span, heard = text[i:j], syllables[i:j]
                for word, py in self.pool:
                    if len(py) != len(heard) or word == span:
                        continue
                    d = sound_distance_zh(heard, py)
                    if d <= ZH_SWAP_DISTANCE:
                        out.append(SpanSwap(i, j, word, d))
        out.sort(key=lambda s: (s.distance, -(s.end - s.start)))
        return out

    def candidates(self, text: str, unsure: Unsure | None = None) -> list[str]:
        seen = {text}
        out: list[str] = []
        if text:
            singles = self.swaps(text, unsure)[:MAX_SINGLE]
            pairs = [(a, b) for a, b in itertools.combinations(singles, 2)
                     if a.end <= b.start or b.end <= a.start][:MAX_PAIRS]
            for group in [(s,) for s in singles] + pairs:
                new = text
                for s in sorted(group, key=lambda s: -s.start):  # right to left: indices stay valid
                    new = new[:s.start] + s.word + new[s.end:]
                if new not in seen:
                    seen.add(new)
                    out.append(new)
        return out
