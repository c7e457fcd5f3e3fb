"""The English correction: sound-alike words of a transcript replaced by the command vocabulary's.

Whisper base hears synthetic or accented commands as other real words that sound alike: "pick up"
-> "big cup", "red" -> "read". A word the command vocabulary does not know is replaced by the
vocabulary phrase it sounds most like (sounds.py), when it sounds close enough; words the
vocabulary knows are kept. A heard word that is a real word (dictionaries.py) is replaced only by a
phrase with the *same* sound key ("read" -> "red"); near misses are allowed only for non-words
("banaba", "yelow").

Grammar rules use where words stand instead of "unknown word" (``EnglishCorrector._rule_spans_en``):
a command starts with an action, so when the first words (after fillers) are not one but sound like
one and a noun phrase follows ("big cup the apple"), they are replaced by that action; likewise a
distance superlative before "from me", a side superlative after "is", a participle between an
object and a relation, "could" before "you" and an action, "of" after an object's side.
"""

from __future__ import annotations

import re

from saygrasp.core import lexicon as L
from saygrasp.speech.command_words import Vocabulary, words_of_phrases
from saygrasp.speech.cover import (
    MAX_DISTANCE, REPLACE_COST, UNKNOWN_COST, Correction, Cover, Span, relax,
)
from saygrasp.speech.dictionaries import english_words
from saygrasp.speech.sounds import en_sub, key_distance_en, levenshtein, phonetic_key

# Keys this short ("bit", "yet") must match exactly: one changed sound in three
# turns any short word into some vocabulary word.
MIN_FUZZY_KEY = 4
# The sentence-start action rule changes words the vocabulary knows ("big"),
# so it demands a closer match.
MAX_ACTION_DISTANCE = 0.2
# An unknown word between an object and a relation becomes a participle this far away ("line" ~ "lying").
PARTICIPLE_DISTANCE = 0.4
PARTICIPLES_EN = ("lying", "sitting", "standing", "resting", "located", "placed")
_RELATION_STARTS_EN = frozenset({"next", "on", "in", "near", "beside", "behind", "by", "under", "at", "between",
                                  "inside", "close", "left", "right"})
KNOWN_WORD_TIE = 0.01
MAX_SPAN = 3  # words replaced at once

_EN_TOKEN = re.compile(r"[A-Za-z]+(?:'[a-z]+)?|[0-9]+(?:st|nd|rd|th)?|[^\sA-Za-z0-9]")


class EnglishCorrector:
    """Sound-alike correction of English transcripts against one command vocabulary."""

    def __init__(self, vocabulary: Vocabulary) -> None:
        self.vocabulary = v = vocabulary
        self._objects_en = [(t, phonetic_key(t)) for t in v.objects_en]
        self._spatial_en = [(t, phonetic_key(t)) for t in v.spatial_en]
        self._modifiers_en = [(t, phonetic_key(t)) for t in v.modifiers_en]
        self._actions_en = [(t, phonetic_key(t)) for t in v.actions_en]
        self._distance_en = [(t, phonetic_key(t)) for t in ("nearest", "closest", "farthest", "furthest")]
        self._participles_en = [(t, phonetic_key(t)) for t in PARTICIPLES_EN]
        self._side_superlatives_en = [(f"{far} {side}", phonetic_key(f"{far} {side}"))
                                      for far in ("farthest", "furthest") for side in ("left", "right")]
        self._object_words = frozenset(words_of_phrases(v.objects_en) - L.STOPWORDS_EN)
        # Objects' names and their runs of two words or more ("dry erase" of "dry erase marker").
        runs = {" ".join(w[a:b]) for w in (o.split() for o in v.objects_en)
                for a in range(len(w)) for b in range(a + 2, len(w) + 1)}
        self._object_runs_en = [(t, phonetic_key(t)) for t in sorted(runs | set(v.objects_en))]

    def known(self, word: str) -> bool:
        """The parsers know the word, or its singular / stem ("bananas", "drinking")."""
        known = self.vocabulary.known_en
        if word in known or not word.isalpha():
            return True
        for suffix, repl in (("ies", "y"), ("es", ""), ("s", ""), ("ing", ""), ("ing", "e"), ("ed", ""), ("ed", "e")):
            if word.endswith(suffix) and len(word) > len(suffix) + 2 and word[: -len(suffix)] + repl in known:
                return True
        return False

    def _best_en(self, heard: str, max_distance: float, pool: list[tuple[str, str]]) -> tuple[str, float] | None:
        key = phonetic_key(heard)
        if len(key) < 2:
            return None
        best: tuple[str, float] | None = None
        for phrase, pkey in pool:
            if abs(len(pkey) - len(key)) > max(1, int(max_distance * len(key))):
                continue
            d = levenshtein(key, pkey, en_sub) / max(len(key), len(pkey))
            if d > 0 and min(len(key), len(pkey)) < MIN_FUZZY_KEY or d > max_distance:
                continue
            # Ties go to the phrase whose spelling is closer (ball / bowl).
            d += 0.01 * levenshtein(heard.replace(" ", ""), phrase.replace(" ", "")) / max(len(heard), len(phrase))
            if best is None or d < best[1]:
                best = (phrase, d)
        return best

    def correct(self, text: str) -> Correction:
        tokens = _EN_TOKEN.findall(text)
        if not tokens:
            return Correction(text)
        is_word = [t[0].isalpha() for t in tokens]
        low = [t.lower() for t in tokens]
        known = [not w or self.known(w) for w in low]
        real = english_words()
        n = len(tokens)
        # best[i] = (cost, output tokens, changes) for tokens[:i]
        best: list[Cover | None] = [None] * (n + 1)
        best[0] = (0.0, [], [])
        rule_spans = self._rule_spans_en(low, is_word, known)
        for i in range(n):
            if best[i] is None:
                continue
            cost, out, changes = best[i]
            keep = 0.0 if (not is_word[i] or known[i]) else UNKNOWN_COST
            relax(best, i + 1, (cost + keep, out + [tokens[i]], changes))
            for _, j, phrase, d in (span for span in rule_spans if span[0] == i):
                # A command without its action (a distance without its superlative) is worse than
                # a changed word: what is missing costs as much as an unknown word.
                relax(best, j, (cost + REPLACE_COST * d - UNKNOWN_COST, out + [phrase],
                                      changes + [(" ".join(tokens[i:j]), phrase)]))
            if not is_word[i]:
                continue
            for j in range(i + 1, min(n, i + MAX_SPAN) + 1):
                if not is_word[j - 1]:
                    break
                if all(known[i:j]):
                    continue  # known words stay as heard ...
                heard = " ".join(low[i:j])
                if any(known[i:j]):
                    # ... unless, with an unknown word, they sound the same as an object's name:
                    # Whisper splits a name it does not expect into words it does ("dry race pen").
                    pool, limit = self._object_runs_en, 0.0
                else:
                    # Colours, sizes, ordinals come before a noun: only where a word follows.
                    followed = j < n and is_word[j]
                    pool = self._objects_en + self._spatial_en + (self._modifiers_en if followed else [])
                    # Real words only change into a phrase that sounds the same.
                    limit = 0.0 if all(w in real for w in low[i:j]) else MAX_DISTANCE
                found = self._best_en(heard, limit, pool)
                if found is None or found[0] == heard:
                    continue
                phrase, d = found
                # Of two equal readings the one that changes fewer known words is kept ("read" -> "red"
                # rather than "read apple" -> "red apple").
                d += KNOWN_WORD_TIE * sum(known[i:j])
                relax(best, j, (cost + REPLACE_COST * d, out + [phrase], changes + [(" ".join(tokens[i:j]), phrase)]))
        _, out, changes = best[n]
        if not changes:
            return Correction(text)
        return Correction(_join_en(out), tuple(changes))

    def _rule_spans_en(self, low: list[str], is_word: list[bool], known: list[bool]) -> list[Span]:
        """(start, end, phrase, distance) of the grammar rules, which may change known words, each
        licensed by where the words stand: a command's first words that sound like an action but are
        none, words before "from me" that sound like a distance superlative, the last words after
        "is" that sound like a side superlative, a word between an object and a relation that sounds
        like a participle, an action before "you" and another action, and "on" after an object's side."""
        action = self._action_start(low, is_word)
        return (([action] if action is not None else []) + self._distance_superlatives(low, is_word)
                + self._side_superlatives(low, is_word, known) + self._participles(low, is_word, known)
                + self._polite_start(low, is_word) + self._side_of(low, is_word))

    def _action_start(self, low: list[str], is_word: list[bool]) -> Span | None:
        """(start, end, action, distance) when the command's first words sound like an action but are none."""
        v = self.vocabulary
        i = 0
        while i < len(low):
            if not is_word[i]:
                i += 1
                continue
            filler = next((f for f in L.FILLERS_EN if tuple(low[i : i + len(f)]) == f), None)  # longest first
            if filler is None:
                break
            i += len(filler)
        # "And me the apple" is no sentence: "hand me" with its h lost in noise, not a starter.
        if i >= len(low) or (low[i] in v.starters_en and low[i : i + 2] != ["and", "me"]):
            return None
        pool = self._actions_en
        found = None
        for j in range(i + 1, min(len(low), i + MAX_SPAN) + 1):
            if not all(is_word[i:j]) or j >= len(low):
                break
            # What follows must start a noun phrase: "the", "a", a colour, an object...
            nxt = low[j] if is_word[j] else (low[j + 1] if j + 1 < len(low) else "")
            if not (nxt in L.DETERMINERS_EN or nxt in L.COLOURS_EN or nxt in L.SIZES_EN or nxt in L.SPEAKER_EN):
                continue
            cand = self._best_en(" ".join(low[i:j]), MAX_ACTION_DISTANCE, pool)
            if cand is not None and (found is None or cand[1] < found[3]):
                found = (i, j, cand[0], cand[1])
        return found

    def _distance_superlatives(self, low: list[str], is_word: list[bool]) -> list[Span]:
        """(start, end, superlative, distance) for words before "from me" / "to me" that are no
        superlative but sound like one: "for this from me" -> "farthest from me". Nothing else
        stands between an object and "from me" in a command."""
        out = []
        for j in range(1, len(low) - 1):
            if low[j] not in ("from", "to") or low[j + 1] != "me":
                continue
            best = None
            for i in range(max(0, j - 2), j):
                span = low[i:j]
                if not all(is_word[i:j]) or any(w in L.SUPERLATIVES_EN or w in ("the", "a", "an", "it", "them") for w in span):
                    continue
                found = self._best_en(" ".join(span), MAX_DISTANCE, self._distance_en)
                if found is not None and (best is None or found[1] < best[3]):
                    best = (i, j, found[0], found[1])
            if best is not None:
                out.append(best)
        return out

    def _side_superlatives(self, low: list[str], is_word: list[bool], known: list[bool]) -> list[Span]:
        """(start, end, superlative, distance) for the last two words of a command after "is", one of
        them unknown, that sound like "furthest right" / "farthest left": "the apple that is further
        straight" (en-joe, clean and white noise 10 dB). What ends "that is ..." in a command is a
        superlative or a relation, and a relation has its own words."""
        words = [k for k, w in enumerate(is_word) if w]
        if len(words) < 3:
            return []
        i, j = words[-2], words[-1] + 1
        if words[-3] != i - 1 or low[i - 1] != "is" or j - i != 2 or all(known[i:j]):
            return []
        found = self._best_en(" ".join(low[i:j]), MAX_DISTANCE, self._side_superlatives_en)
        return [] if found is None else [(i, j, found[0], found[1])]

    @staticmethod
    def _polite_start(low: list[str], is_word: list[bool]) -> list[Span]:
        """(0, 1, "could", 0) for an action verb before "you" and another action verb: "Pick you grab
        me the banana" is "could you grab me the banana" with its first word misheard (white noise)."""
        words = [k for k, w in enumerate(is_word) if w][:3]
        if len(words) == 3 and words == list(range(words[0], words[0] + 3)):
            first, you, verb = (low[k] for k in words)
            if first in L.ACTION_VERBS_EN and you == "you" and verb in L.ACTION_VERBS_EN:
                return [(words[0], words[0] + 1, "could", 0.0)]
        return []

    def _side_of(self, low: list[str], is_word: list[bool]) -> list[Span]:
        """(k, k + 1, "of", 0) for "on" between a side word that follows an object and a noun phrase:
        "the red apple left on the mug" is "left of the mug". Whisper writes "on" for the unstressed
        "of" (the bundled demo recording where CTranslate2 runs oneDNN, AMD; docs/decisions/0001-whisper-numerics-per-cpu.md);
        after an object, "left" / "right" starts a relation, and a side relation needs "of"."""
        out = []
        for k in range(2, len(low) - 1):
            if (low[k] == "on" and low[k - 1] in ("left", "right") and low[k - 2] in self._object_words
                    and all(is_word[k - 2 : k + 2]) and low[k + 1] in L.DETERMINERS_EN):
                out.append((k, k + 1, "of", 0.0))
        return out

    def _participles(self, low: list[str], is_word: list[bool], known: list[bool]) -> list[Span]:
        """(start, end, participle, distance) for an unknown word between an object and a relation
        that sounds like "lying", "sitting"...: "the pen line next to the notebook". A participle is
        what stands there in a command; the word is farther from it than ``MAX_DISTANCE`` allows
        elsewhere ("line" ~ "lying" is 0.4), the place licenses it."""
        out = []
        for k in range(1, len(low) - 1):
            if (is_word[k] and not known[k] and low[k - 1] in self._object_words
                    and low[k + 1] in _RELATION_STARTS_EN):
                key = phonetic_key(low[k])
                d, word = min((key_distance_en(key, pkey), word) for word, pkey in self._participles_en)
                if key and d <= PARTICIPLE_DISTANCE:
                    out.append((k, k + 1, word, d))
        return out


def _join_en(tokens: list[str]) -> str:
    text = ""
    for t in tokens:
        if text and (t[0].isalnum()):
            text += " "
        text += t
    return text
