"""When the recogniser doubts its own reading: ask the user to say it again rather than act on it.

Whisper reports its doubt in numbers faster-whisper already uses to retry a decode (at a higher
temperature) or to drop a segment; after the retries a reading that still fails them is a guess.
The thresholds are faster-whisper's own defaults (``log_prob_threshold``, ``no_speech_threshold``,
``compression_ratio_threshold``), checked on the recorded voices (dev half, clean):

    .venv/bin/python benchmarks/speech_doubt_fit.py --out out/doubt_fit.jsonl --every-narrow 3 --every-forced 4

en-joe (233 dev recordings): mean token log-probability -0.85 at the lowest (5 % below -0.24),
no-speech probability at most 0.05, compression ratio at most 1.27, lowest language p 0.73;
zh-baker (107): -0.50 at the lowest, no-speech at most 0.002, compression at most 0.96. Bandwidth
of all 695 recordings: 7.1 kHz at the lowest. Replaying these rules on that run's readings doubts
0 of the 233 + 107 clean ones; English forced to Mandarin is refused in 58 of 59, Mandarin forced
to English (Whisper then translates: "Pick up the red apple." at -0.28) in 26 of 27; of 78 + 36
band-limited ones, 2 + 2 weak readings are doubted ("List the pot, can.", 拿铁本子). None of
the clean readings is near a bar. The forced and band-limited readings showed low_logprob, repetition,
narrow_band and language_mismatch; object_list and no_speech came from espeak audio and tones
(tests/test_speech_doubt.py):

- ``low_logprob``: the token-weighted mean log-probability is below -1.0 (faster-whisper's
  ``log_prob_threshold``): Whisper's decoder would retry such a decode; after the retries it is a guess.
- ``no_speech``: Whisper's no-speech probability is above 0.6 (``no_speech_threshold``): it thinks
  the window holds no speech, so any words it wrote are likely its prompt's.
- ``repetition``: the text compresses like a loop (zlib ratio above 2.4, ``compression_ratio_threshold``),
  or, since zlib says little about short texts, a unit of words or characters repeats back to back
  (three times, or twice when it is a clause of three or more tokens): 拼拼拼拼, 名字名字名字,
  把桌子拿出来,把桌子拿出来 (English forced to Mandarin), "the the the".
- ``object_list``: the reading is only names from the vocabulary prompt's lists, two or more of them,
  and nothing else ("Apple, banana, mug.", or without the commas, as Whisper writes it on some CPUs): Whisper primed by the prompt copies its list back when
  it cannot make the words out (a narrow-band telephone recording). The parser would take the first
  name as a pick; nobody said that.
- ``narrow_band`` (with a weak reading): the audio stops at ~4 kHz (``Audio.narrow_band``) and the
  reading is no command or Whisper was unsure of it (mean log-probability below ``UNSURE_LOGPROB``,
  the recogniser's ``CLOSED_SURE``: right transcripts measured -0.08 to -0.56, misread ones -0.77 to
  -2.2). On the fit run's band-limited en-joe recordings the two so doubted were misreadings
  ("List the pot, can.").
- ``language_mismatch``: the language was forced (``--language``) but detection gives another one
  at least ``MISMATCH_PROB`` (or gives another one at all and the reading is not in the forced
  language's script: "3-4-4-5-5-5-..." for English forced to Mandarin, or is doubted by a rule above:
  the question then names the flag), and the forced reading is weak: written in the other language's script,
  doubted by a rule above, or less sure than ``FORCED_SURE_LOGPROB``. On the fit run English forced
  to Mandarin read 把桌子拿出来 ("take the table out", from the prompt's example) at -0.55 to -0.94,
  English sentences at -0.29 to -0.85, 谢谢 at -0.31; clean readings in their own language had a
  median of -0.04, and none had another language on top (lowest own-language p 0.73 en, 0.17 zh).
- ``negation``: a reading that differs from the heard one only by an exclusion marker ("..., not the
  red one" for a heard "..., red one", or the heard "not" left out) asks for another target or
  exclusion set and fits the audio about as well (speech/polarity.py): which was said is asked.
"""

from __future__ import annotations

import math
import re
from collections.abc import Sequence
from dataclasses import dataclass
from functools import lru_cache

from saygrasp.core.colours import COLOURS
from saygrasp.speech.transcript import Segment, compression_ratio

LOG_PROB_THRESHOLD = -1.0  # faster-whisper's log_prob_threshold
NO_SPEECH_THRESHOLD = 0.6  # faster-whisper's no_speech_threshold
COMPRESSION_RATIO_THRESHOLD = 2.4  # faster-whisper's compression_ratio_threshold
UNSURE_LOGPROB = -0.45  # recognizer.CLOSED_SURE: below it Whisper itself was unsure of its words
MISMATCH_PROB = 0.8
FORCED_SURE_LOGPROB = -0.2  # recognizer.CLOSED_FREE_SURE: Whisper sure of its words
REPEATS = 3  # a unit said three times back to back is a loop ...
CLAUSE_TOKENS = 3  # ... and so is a clause of at least this many tokens said twice
LANGUAGE_NAMES = {"en": "English", "zh": "Mandarin", "fr": "French", "de": "German", "es": "Spanish",
                  "ja": "Japanese", "ko": "Korean", "ru": "Russian", "it": "Italian", "pt": "Portuguese"}

_HAN = re.compile(r"[\u3400-\u9fff]")
_TOKEN = re.compile(r"[\u3400-\u9fff]|[^\W\d_\u3400-\u9fff]+|\d+", re.UNICODE)
_LIST_SPLIT = re.compile(r"[,，、;；.。!！?？:：]+|\band\b|\bor\b|[和与跟或]")
_PROMPT_LIST_END = re.compile(r"[.。]")
_PROMPT_ITEM_SPLIT = re.compile(r"[,，、;；]+")
_DETERMINERS_EN = frozenset({"the", "a", "an", "some"})
_COLOUR_WORDS = frozenset(COLOURS)
_DETERMINERS_ZH = ("一个", "那个", "这个", "一只", "那只", "这只", "个", "的")


@dataclass(frozen=True)
class ReadingDoubt:
    """Why a transcript is not acted on: ``reason`` (one of the rule names above) and
    ``why`` (a clause for the user: what was heard and why it is not believed)."""

    reason: str
    why: str

    def message(self) -> str:
        if self.reason in ("language_mismatch", "negation"):  # the why already says what to do
            return self.why
        return f"I am not sure I heard you: {self.why}; please say it again"


def mean_logprob(segments: Sequence[Segment]) -> float:
    """Token-weighted mean log-probability of Whisper's segments (``-inf`` without tokens)."""
    tokens = sum(s.tokens for s in segments)
    if tokens == 0:
        return -math.inf
    return sum(s.avg_logprob * s.tokens for s in segments) / tokens


def tokens_of(text: str) -> list[str]:
    """Words (lower-cased), numbers and single Han characters, in order; punctuation dropped."""
    return [t.lower() for t in _TOKEN.findall(text)]


def repeated_unit(tokens: Sequence[str]) -> str | None:
    """The first unit of tokens that repeats back to back ``REPEATS`` times, or twice when it has
    ``CLAUSE_TOKENS`` or more tokens; None when there is none."""
    n = len(tokens)
    for size in range(1, n // 2 + 1):
        need = 2 if size >= CLAUSE_TOKENS else REPEATS
        if size * need > n:
            continue
        for start in range(0, n - size * need + 1):
            unit = tokens[start:start + size]
            if all(tokens[start + k * size:start + (k + 1) * size] == unit for k in range(1, need)):
                return ("" if _HAN.match(unit[0]) else " ").join(unit)
    return None


@lru_cache(maxsize=16)
def prompt_names(prompt: str) -> tuple[frozenset[str], frozenset[str]]:
    """(items, words) of a vocabulary prompt's lists (everything before its first sentence end):
    whole items normalised ("red apple", 苹果) and the words of English items."""
    head = _PROMPT_LIST_END.split(prompt, maxsplit=1)[0]
    items = {" ".join(tokens_of(item)) if not _HAN.search(item) else "".join(tokens_of(item))
             for item in _PROMPT_ITEM_SPLIT.split(head)}
    items.discard("")
    words = {w for item in items if not _HAN.search(item) for w in item.split()}
    return frozenset(items), frozenset(words)


def _segments_zh(part: str, items: frozenset[str]) -> bool:
    """Whether ``part`` (Han characters only) is a concatenation of prompt items (colour + name: 红色苹果)."""
    ok = [True] + [False] * len(part)
    for end in range(1, len(part) + 1):
        ok[end] = any(ok[start] and part[start:end] in items for start in range(max(0, end - 8), end))
    return ok[-1]


def object_list(text: str, prompt: str | None) -> list[str] | None:
    """The parts of ``text`` when it is only a list of two or more names from the prompt's lists, else None."""
    if not prompt or not text.strip():
        return None
    items, words = prompt_names(prompt)
    parts = [p.strip() for p in _LIST_SPLIT.split(text) if p and p.strip() and tokens_of(p)]
    if len(parts) == 1 and not _HAN.search(parts[0]):
        parts = _unpunctuated_names(parts[0], items)  # "Apple banana mug.": Whisper's commas vary by CPU
    if len(parts) < 2:
        return None
    for part in parts:
        tokens = tokens_of(part)
        if _HAN.search(part):
            han = "".join(tokens)
            for det in _DETERMINERS_ZH:
                han = han.replace(det, "")
            if not all(_HAN.match(t) for t in tokens) or not han or not _segments_zh(han, items):
                return None
        else:
            content = [w for w in tokens if w not in _DETERMINERS_EN]
            if not content or not all(w in words for w in content):
                return None
    return parts


def _unpunctuated_names(part: str, items: frozenset[str]) -> list[str]:
    """The fewest prompt items whose words make up ``part`` in order (a colour item joins the name after
    it: "red apple banana" is two names), or [part] when its words are not such a run."""
    words = [w for w in tokens_of(part) if w not in _DETERMINERS_EN]
    best: list[list[str] | None] = [[]] + [None] * len(words)  # best[k]: the fewest items covering words[:k]
    for end in range(1, len(words) + 1):
        for start in range(max(0, end - 3), end):
            item = " ".join(words[start:end])
            prev = best[start]
            if prev is not None and item in items and (best[end] is None or len(prev) + 1 < len(best[end])):
                best[end] = prev + [item]
    found = best[len(words)]
    if not found:
        return [part]
    names: list[str] = []
    for item in found:  # a colour said before a name belongs to that name
        if names and names[-1] in _COLOUR_WORDS:
            names[-1] = f"{names[-1]} {item}"
        else:
            names.append(item)
    return names


def script_matches(text: str, language: str) -> bool:
    """Mandarin readings are written in Han characters, English ones without them."""
    has_han = bool(_HAN.search(text))
    return has_han if language == "zh" else not has_han


def language_name(code: str) -> str:
    return LANGUAGE_NAMES.get(code, f"language '{code}'")


def doubt_reading(
    text: str,
    segments: Sequence[Segment],
    prompt: str | None = None,
    narrow_band: bool = False,
    bandwidth_hz: float | None = None,
    is_command: bool = True,
) -> ReadingDoubt | None:
    """The first rule (module docstring) that doubts this reading, or None when it stands.

    ``is_command``: whether the reading parses as a command (False: rejected or unparsed)."""
    logprob = mean_logprob(segments)
    quoted = text if len(text) <= 60 else text[:57] + "..."
    if segments and logprob < LOG_PROB_THRESHOLD:
        return ReadingDoubt("low_logprob", f"the recogniser was unsure of what it heard, '{quoted}' "
                                           f"(mean log-probability {logprob:.2f}, below {LOG_PROB_THRESHOLD})")
    no_speech = max((s.no_speech_prob for s in segments), default=0.0)
    if no_speech > NO_SPEECH_THRESHOLD:
        return ReadingDoubt("no_speech", f"the recogniser thinks the recording may hold no speech "
                                         f"(no-speech probability {no_speech:.2f}) and yet wrote '{quoted}'")
    unit = repeated_unit(tokens_of(text))
    if compression_ratio(text) > COMPRESSION_RATIO_THRESHOLD or unit is not None:
        loop = f"'{unit}' over and over" if unit else f"'{quoted}'"
        return ReadingDoubt("repetition", f"what I heard repeats itself ({loop}), a recogniser loop, not a command")
    names = object_list(text, prompt)
    band = (f"the recording sounds like a telephone line (no sound above {bandwidth_hz / 1000:.1f} kHz)"
            if bandwidth_hz is not None else "the recording sounds like a telephone line")
    if names is not None:
        heard = f"I heard only object names ('{', '.join(names)}') and no command"
        return ReadingDoubt("object_list", f"{band} and {heard}" if narrow_band else heard)
    if narrow_band and (not is_command or logprob < UNSURE_LOGPROB):
        weak = (f"what I heard, '{quoted}', is no command" if not is_command
                else f"the recogniser was unsure of '{quoted}' (mean log-probability {logprob:.2f})")
        return ReadingDoubt("narrow_band", f"{band} and {weak}")
    return None


def doubt_language(
    forced: str,
    detected: str,
    detected_probability: float,
    text: str,
    segments: Sequence[Segment],
    reading_doubt: ReadingDoubt | None,
) -> ReadingDoubt | None:
    """A forced language (``--language``) that the speech does not seem to be in (module docstring)."""
    if detected == forced or (detected_probability < MISMATCH_PROB and script_matches(text, forced)
                              and reading_doubt is None):
        # Detection agrees, or is unsure and Whisper wrote the forced language's script. When the reading is
        # doubted anyway, the flag the speech may contradict is the likelier cause, and the question names it.
        return None
    logprob = mean_logprob(segments)
    if script_matches(text, forced) and reading_doubt is None and logprob >= FORCED_SURE_LOGPROB:
        return None  # sure words in the forced language: the user knows their language
    asked, heard = language_name(forced), language_name(detected)
    return ReadingDoubt(
        "language_mismatch",
        f"you asked for {asked} (--language {forced}) but this sounds like {heard} (p={detected_probability:.2f}); "
        f"drop --language or say it in {asked}",
    )
