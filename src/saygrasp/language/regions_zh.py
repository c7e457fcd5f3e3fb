"""Mandarin regions: a stretch of jieba tokens read left to right into noun phrases and relations.

Mandarin puts every modifier before the noun ("马克杯左边的那个红色的苹果"): colours, sizes,
shapes, ordinals and superlatives wait for the next object noun (a shape word with no noun after
it is the noun: "拿起圆柱"); a direction word after a noun
("马克杯左边") turns that noun into the reference of a relation. Characters no rule reads are
kept as a run, so that an unknown reference ("放在茶湖旁边") is reported, not skipped.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

from saygrasp.core import lexicon as L
from saygrasp.core.command import Selector
from saygrasp.language.grounding import Grounder
from saygrasp.language.shapes import SHAPE_NOUNS_ZH, shape_zh

_ORDINAL = re.compile(r"^第([一二三四五六七八九十两\d]+)(个|只|根|支|瓶|本|把|块|件|部|颗|张)?$")
_PRONOUNS = frozenset({"它", "它们", "这个东西"})
_ORD_SKIP = frozenset({"数", "起", "开始", "往", "向", "的", "往右", "往左", "向右", "向左", "数起", "算", "算起", "边数", "从"})
_HAN = re.compile(r"^[\u4e00-\u9fff]+$")
# Function words and verb complements that say nothing about which object.
_QUIET = frozenset({"的", "了", "着", "过", "来", "去", "上", "下", "里", "在", "到", "个", "把", "是", "也", "都", "还",
                    "很", "又", "起来", "过来", "出来", "下来", "好", "这", "那", "一", "和", "或", "给", "让", "被",
                    "将", "从", "向", "往", "对", "用", "拿", "放", "要", "想", "能", "会", "得", "地", "之", "中"})
# Wildcard heads that are determiners before a noun ("那个苹果"), not a head of their own.
_WILDCARD_HEADS = L.WILDCARD_HEADS_ZH - {"那个", "这个", "一个", "那一个", "这一个"}


@dataclass
class ZNP:
    word: str
    kind: str = "noun"  # noun | unknown | speaker | location | wildcard | pronoun
    colours: list[str] = field(default_factory=list)
    sizes: list[str] = field(default_factory=list)
    selector: Selector | None = None
    used: bool = False  # consumed as a reference
    words: str = ""
    shapes: list[tuple[str, ...]] = field(default_factory=list)  # the classes of each shape word said
    shape_noun: bool = False  # the noun is a shape the library has no word for ("圆柱"): not grounded


@dataclass
class ZRel:
    kind: str
    ref: ZNP
    ref2: ZNP | None = None
    words: str = ""


@dataclass
class Region:
    """A parsed stretch of tokens: its noun phrases, relations and selector."""

    nps: list[ZNP] = field(default_factory=list)
    relations: list[ZRel] = field(default_factory=list)
    ors: int = 0
    ands: int = 0
    middle: bool = False  # "中间的" with no two objects to be between
    dangling: str | None = None  # "或者" / "和" with no object read after it ("拿起盘子或者外")


class RegionReader:
    """Reads regions against one library's Mandarin names (``grounder``)."""

    def __init__(self, grounder: Grounder) -> None:
        self.g = grounder

    def read(self, toks: list[tuple[str, str]]) -> Region:
        """The region of ``toks`` ((word, part-of-speech flag) pairs)."""
        scan = _Scan(self, toks)
        while scan.i < scan.n:
            if scan.step():
                scan.i += 1
        return scan.finish()

    def attribute(self, words: list[str], i: int) -> bool:
        """An unknown noun before 的 and an object noun describes that object ("那个颜色的易拉罐"),
        it is not a second object."""
        return (i + 1 < len(words) and words[i + 1] == "的"
                and any(self.g.is_object_zh(w) for w in words[i + 2 :]))


class _Scan:
    """One left-to-right scan of a region: the modifiers said so far wait for the next noun."""

    def __init__(self, reader: RegionReader, toks: list[tuple[str, str]]) -> None:
        self.reader = reader
        self.toks = toks
        self.words = [t for t, _ in toks]
        self.n = len(self.words)
        self.i = 0
        self.r = Region()
        self.colours: list[str] = []
        self.sizes: list[str] = []
        self.shapes: list[tuple[str, ...]] = []
        self.selector: Selector | None = None
        self.ord_dir: str | None = None
        self.conj_pending: str | None = None
        self.start = 0  # first token of the noun phrase being read (for NounPhrase.words)
        self.unread: list[str] = []  # the last run of tokens no rule read, ending at token unread_end
        self.unread_end = -2

    def add(self, np_: ZNP) -> None:
        """A noun phrase ends here: it takes the modifiers said before it."""
        np_.colours, np_.sizes, np_.selector = self.colours, self.sizes, self.selector
        np_.shapes = self.shapes
        if self.colours or self.sizes or self.shapes or self.selector is not None:
            said = self.words[self.start : self.i + 1] if np_.kind != "wildcard" else self.words[self.start :]
            np_.words = "".join(said).lstrip("的")
        self.colours, self.sizes, self.shapes, self.selector = [], [], [], None
        self.start = self.i + 1
        if self.conj_pending == "or":
            self.r.ors += 1
        elif self.conj_pending == "and":
            self.r.ands += 1
        self.conj_pending = None
        self.r.nps.append(np_)

    def last_free(self) -> ZNP | None:
        for np_ in reversed(self.r.nps):
            if not np_.used:
                return np_
        return None

    def step(self) -> bool:
        """Read the token at ``i``; False when the step moved ``i`` past what it read itself."""
        w, flag = self.toks[self.i]
        i, n, words = self.i, self.n, self.words
        if w in L.COLOURS_ZH:
            self.colours.append(L.COLOURS_ZH[w])
        elif w in L.SIZES_ZH and not (i + 1 < n and words[i + 1] in L.RELATIONS_ZH):
            self.sizes.append(L.SIZES_ZH[w])
        elif _ORDINAL.match(w) or (w == "第" and i + 1 < n and _ORDINAL.match("第" + words[i + 1])):
            self._ordinal(w)
        elif w.startswith("最") and (w[1:] in L.SUPERLATIVES_ZH or (w == "最" and i + 1 < n and words[i + 1] in L.SUPERLATIVES_ZH)):
            self._superlative(w)
        elif w in L.COUNT_FROM_ZH:
            self.ord_dir = L.COUNT_FROM_ZH[w]
        elif w in L.RELATIONS_ZH or (w in L.DIRECTIONS_ZH):
            return self._direction(w)
        elif w in L.SPEAKER_ZH:
            self.add(ZNP(w, "speaker", words=w))
        elif w in L.LOCATIONS_ZH:
            self.add(ZNP(w, "location", words=w))
        elif w in _PRONOUNS:
            self.add(ZNP(w, "pronoun", words=w))
        elif w in L.CONJ_AND_ZH:
            self.conj_pending = "and"
        elif w in L.CONJ_OR_ZH:
            self.conj_pending = "or"
        elif shape_zh(words, i)[0] and not self.reader.g.is_object_zh(w):
            self._shape()
        elif self.reader.g.is_object_zh(w):
            self.add(ZNP(w, "noun", words=w))
        elif w in _WILDCARD_HEADS:
            self.add(ZNP(w, "wildcard", words=w))
        elif (flag.startswith("n") and len(w) >= 2 and w not in L.FILLERS_ZH and w not in L.DETERMINER_ZH
              and not self.reader.attribute(words, i)):
            self.add(ZNP(w, "unknown", words=w))
        elif _HAN.match(w) and w not in _QUIET and w not in L.FILLERS_ZH and w not in L.DETERMINER_ZH:
            # Characters no rule reads (jieba splits an unknown word into them: 茶湖 -> 茶, 湖).
            if self.unread_end != i - 1:
                self.unread = []
            self.unread.append(w)
            self.unread_end = i
        return True

    def _shape(self) -> None:
        """A shape word ("圆柱形", "圆", "方的"): a modifier, but a shape noun with no noun or 的 after it is the noun."""
        words, w = self.words, self.words[self.i]
        classes, k = shape_zh(words, self.i)
        self.shapes.append(classes)
        j = self.i + k
        nxt = words[j] if j < self.n else ""
        modifies = w not in SHAPE_NOUNS_ZH or k > 1 or nxt == "的" or nxt in L.COLOURS_ZH or nxt in L.SIZES_ZH or nxt in L.WILDCARD_HEADS_ZH or (
            bool(nxt) and (shape_zh(words, j)[0] or self.reader.g.is_object_zh(nxt) or self.toks[j][1].startswith("n")))
        if not modifies:
            self.add(ZNP(w, "noun", words=w, shape_noun=True))
        self.i = j - 1

    def _ordinal(self, w: str) -> None:
        """"第二个" (or "第" then "二个"): an ordinal counting from the side said before it, if any."""
        if w == "第":
            w = "第" + self.words[self.i + 1]
            self.i += 1
        num = _ORDINAL.match(w).group(1)
        index = int(num) if num.isdigit() else L.ZH_NUMBERS.get(num, 0)
        self.selector = Selector(kind="ordinal", index=index, direction=self.ord_dir, words=w)  # type: ignore[arg-type]
        self.ord_dir = None

    def _superlative(self, w: str) -> None:
        """"最大", "离我最近" (nearest the speaker), "离马克杯最近的" (a relation: near the mug)."""
        words = self.words
        key = w[1:] if len(w) > 1 else words[self.i + 1]
        self.i += 0 if len(w) > 1 else 1
        sup = L.SUPERLATIVES_ZH[key]
        prev = self.last_free()
        said = "最" + key
        if sup in ("nearest", "farthest") and prev is not None and self.i >= 1 and prev.kind == "speaker":
            prev.used = True
            said = "离" + prev.word + said
        elif sup == "nearest" and prev is not None and prev.kind in ("noun", "unknown") and "离" in words[: self.i]:
            prev.used = True
            self.r.relations.append(ZRel("near", prev, words=f"离{prev.word}最近"))
            return
        self.selector = Selector(kind="superlative", superlative=sup, words=said)  # type: ignore[arg-type]

    def _direction(self, w: str) -> bool:
        """A direction or relation word: where counting starts ("左边第二个"), a relation to the noun
        before it ("马克杯左边"), between the two nouns before it, or a side ("左边的苹果")."""
        i, n, words = self.i, self.n, self.words
        j = i + 1
        while j < n and (words[j] in _ORD_SKIP or words[j] in L.DIRECTIONS_ZH):
            j += 1
        if w in L.DIRECTIONS_ZH and j < n and (_ORDINAL.match(words[j]) or words[j] == "第"):
            self.ord_dir = L.DIRECTIONS_ZH[w]
            self.i = j
            return False
        kind = L.RELATIONS_ZH.get(w, "near")
        prev = self.last_free()
        prev_is_adjacent = prev is not None and any(t == prev.word for t in words[max(0, i - 2) : i])
        if not prev_is_adjacent and self.unread and self.unread_end == i - 1:
            # "放在茶湖旁边": the reference was said but not understood: an unknown object.
            self.add(ZNP("".join(self.unread), "unknown", words="".join(self.unread)))
            prev, prev_is_adjacent, self.unread = self.r.nps[-1], True, []
        free = [p for p in self.r.nps if not p.used]
        if kind == "between" and len(free) >= 2:
            a, b = free[-2:]
            a.used = b.used = True
            self.r.ands = max(0, self.r.ands - 1)
            self.r.relations.append(ZRel("between", a, b, words=f"{a.word}和{b.word}{w}"))
        elif prev is not None and prev_is_adjacent:
            prev.used = True
            self.r.relations.append(ZRel(kind, prev, words=f"{prev.word}{w}"))
            self.start = i + 1
        elif kind == "between":
            self.r.middle = True
        elif w in L.DIRECTIONS_ZH and kind in ("left_of", "right_of", "in_front_of", "behind"):
            # "左边的苹果": the apple on the left.
            self.selector = self.selector or Selector(kind="superlative", superlative=L.SUPERLATIVES_ZH[w], words=w)  # type: ignore[arg-type]
        return True

    def finish(self) -> Region:
        r, words = self.r, self.words
        r.dangling = self.conj_pending
        # "最大的", "红色的那个", "马克杯和碗之间的": modifiers with no noun after them mean "that one".
        # (Not "桌子上的": everything is on the table, that picks out no object.)
        trailing_rel = any(rel.ref.kind != "location" for rel in r.relations) and words[-1:] == ["的"] and not any(
            not np_.used and np_.kind in ("noun", "unknown", "wildcard") for np_ in r.nps)
        if self.selector is not None or self.colours or self.sizes or self.shapes or trailing_rel:
            # (Characters left after the modifiers are no reason to refuse: "红色的那页",
            # "最左边等" are Whisper's words for 那个 / 的 far more often than a noun.)
            self.add(ZNP("那个", "wildcard", words="那个"))
        return r
