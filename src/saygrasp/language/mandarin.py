"""Mandarin command parser on jieba tokens.

Mandarin puts every modifier before the noun ("马克杯左边的那个红色的苹果"), so
the target region is scanned left to right: colours, sizes, ordinals and
superlatives wait for the next object noun; a direction word after a noun
("马克杯左边") turns that noun into the reference of a relation. The
ba-construction "把 X 放在 Y" splits target X from destination Y.

Rambling text (several clauses) is parsed clause by clause and the clause to
act on is chosen with jieba's TextRank keywords, as in the second paper.
"""

from __future__ import annotations

import logging
import re
from dataclasses import dataclass, field

from saygrasp.core import lexicon as L
from saygrasp.core.lexicon import COUNT_FROM_ZH
from saygrasp.language.accounting import ContentWord
from saygrasp.language.assemble import Issue, Pieces, finish, inside_nothing, noun_phrase
from saygrasp.core.command import Command, Destination, Relation, Selector
from saygrasp.language.grounding import Grounder, Grounding
from saygrasp.language.textrank import make_zh_ranker, textrank_zh

log = logging.getLogger(__name__)

# 、 (the list comma) joins nouns rather than clauses, and Whisper writes it between a
# colour and its noun ("黄色、香蕉"): it is no clause boundary.
_CLAUSE_SPLIT = re.compile(r"[，,。.！!？?；;\s]+|" + "|".join(L.CLAUSE_WORDS_ZH))
# Corrections that are a clause of their own even without a comma around them ("拿起苹果不对香蕉").
_INLINE_CORRECTION = re.compile("(不对不对|不对|说错了|我是说|等一下)")
_ORDINAL = re.compile(r"^第([一二三四五六七八九十两\d]+)(个|只|根|支|瓶|本|把|块|件|部|颗|张)?$")
_GIVE_EXTRA = ("帮我拿", "帮我取", "帮我递", "帮我拿来", "给我拿来")
_ACTIONS = sorted(
    [(w, "give") for w in (*L.GIVE_ZH, *_GIVE_EXTRA)] + [(w, "place") for w in L.PLACE_ZH] + [(w, "pick") for w in L.PICK_ZH],
    key=lambda kv: -len(kv[0]),
)
_PRONOUNS = frozenset({"它", "它们", "这个东西"})
_ORD_SKIP = frozenset({"数", "起", "开始", "往", "向", "的", "往右", "往左", "向右", "向左", "数起", "算", "算起", "边数", "从"})
_NEGATION = ("不要", "别", "不用", "不许", "禁止", "不准")
# Markers of an exclusion: what follows (up to the next verb) must not be taken. 除了 runs to 以外 / 之外.
_EXCLUDE = frozenset({*_NEGATION, "不是", "不拿", "别拿"})
_EXCEPT_END = frozenset({"以外", "之外", "外"})
# "随便拿一个", "任何东西": any object will do.
_ANY_ZH = frozenset({"随便", "任何", "任意", "随意"})
_CORRECTIONS = frozenset({"不对", "不是", "错了", "等等", "我是说", "不对不对", "不", "说错了", "哦不", "等一下"})
_NUM_BEFORE_BA = frozenset({"一", "那", "这", "哪", "两", "几"})
_HAN = re.compile(r"^[\u4e00-\u9fff]+$")
# Function words and verb complements that say nothing about which object.
_QUIET = frozenset({"的", "了", "着", "过", "来", "去", "上", "下", "里", "在", "到", "个", "把", "是", "也", "都", "还",
                    "很", "又", "起来", "过来", "出来", "下来", "好", "这", "那", "一", "和", "或", "给", "让", "被",
                    "将", "从", "向", "往", "对", "用", "拿", "放", "要", "想", "能", "会", "得", "地", "之", "中"})


@dataclass
class ZNP:
    word: str
    kind: str = "noun"  # noun | unknown | speaker | location | wildcard | pronoun
    colours: list[str] = field(default_factory=list)
    sizes: list[str] = field(default_factory=list)
    selector: Selector | None = None
    used: bool = False  # consumed as a reference
    words: str = ""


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


class MandarinParser:
    def __init__(self, grounder: Grounder) -> None:
        import jieba
        import jieba.posseg

        logging.getLogger("jieba").setLevel(logging.WARNING)
        self.g = grounder
        self.tokenizer = jieba.Tokenizer()
        self.tokenizer.initialize()
        words = {**{w: "n" for w in grounder.zh_index}, **{w: "a" for w in L.COLOURS_ZH if len(w) > 1},
                 **{w: "f" for w in L.RELATIONS_ZH if len(w) > 1}, **{w: "v" for w, _ in _ACTIONS if len(w) > 1},
                 "最大": "a", "最小": "a", "最高": "a", "最矮": "a", "最长": "a", "最近": "a", "最远": "a",
                 "最左边": "f", "最右边": "f", "最前面": "f", "最后面": "f"}
        for w, tag in words.items():
            self.tokenizer.add_word(w, 200000, tag)
        self.postok = jieba.posseg.POSTokenizer(self.tokenizer)
        # Typed (or recognised) Traditional characters are read as Simplified.
        try:
            import opencc

            self._t2s = opencc.OpenCC("t2s").convert
        except ImportError:  # pragma: no cover - opencc is a pinned dependency
            self._t2s = lambda text: text
        self.ranker = make_zh_ranker(self.postok)

    def tokens(self, text: str) -> list[tuple[str, str]]:
        return [(p.word, p.flag) for p in self.postok.cut(text, HMM=False) if p.word.strip()]

    # ------------------------------------------------------------ actions
    def _find_action(self, toks: list[str]) -> list[tuple[int, int, str, str]]:
        """All action phrases as (start, end, action, phrase), left to right."""
        found = []
        i = 0
        while i < len(toks):
            for n in (4, 3, 2, 1):
                phrase = "".join(toks[i : i + n])
                if i + n > len(toks):
                    continue
                act = next((a for w, a in _ACTIONS if w == phrase), None)
                if act:
                    found.append((i, i + n, act, phrase))
                    i += n
                    break
            else:
                i += 1
        return found

    # ------------------------------------------------------------ regions
    def _region(self, toks: list[tuple[str, str]]) -> Region:
        r = Region()
        colours: list[str] = []
        sizes: list[str] = []
        selector: Selector | None = None
        ord_dir: str | None = None
        conj_pending: str | None = None
        words = [t for t, _ in toks]
        i = 0
        n = len(words)

        start = 0  # first token of the noun phrase being read (for NounPhrase.words)
        unread: list[str] = []  # the last run of tokens no rule read, ending at token unread_end
        unread_end = -2

        def add(np_: ZNP) -> None:
            nonlocal colours, sizes, selector, conj_pending, start
            np_.colours, np_.sizes, np_.selector = colours, sizes, selector
            if colours or sizes or selector is not None:
                said = words[start : i + 1] if np_.kind != "wildcard" else words[start:]
                np_.words = "".join(said).lstrip("的")
            colours, sizes, selector = [], [], None
            start = i + 1
            if conj_pending == "or":
                r.ors += 1
            elif conj_pending == "and":
                r.ands += 1
            conj_pending = None
            r.nps.append(np_)

        def last_free() -> ZNP | None:
            for np_ in reversed(r.nps):
                if not np_.used:
                    return np_
            return None

        while i < n:
            w, flag = toks[i]
            if w in L.COLOURS_ZH:
                colours.append(L.COLOURS_ZH[w])
            elif w in L.SIZES_ZH and not (i + 1 < n and words[i + 1] in L.RELATIONS_ZH):
                sizes.append(L.SIZES_ZH[w])
            elif _ORDINAL.match(w) or (w == "第" and i + 1 < n and _ORDINAL.match("第" + words[i + 1])):
                if w == "第":
                    w = "第" + words[i + 1]
                    i += 1
                num = _ORDINAL.match(w).group(1)
                index = int(num) if num.isdigit() else L.ZH_NUMBERS.get(num, 0)
                selector = Selector(kind="ordinal", index=index, direction=ord_dir, words=w)  # type: ignore[arg-type]
                ord_dir = None
            elif w.startswith("最") and (w[1:] in L.SUPERLATIVES_ZH or (w == "最" and i + 1 < n and words[i + 1] in L.SUPERLATIVES_ZH)):
                key = w[1:] if len(w) > 1 else words[i + 1]
                i += 0 if len(w) > 1 else 1
                sup = L.SUPERLATIVES_ZH[key]
                prev = last_free()
                said = "最" + key
                if sup in ("nearest", "farthest") and prev is not None and i >= 1 and prev.kind == "speaker":
                    prev.used = True
                    said = "离" + prev.word + said
                elif sup == "nearest" and prev is not None and prev.kind in ("noun", "unknown") and "离" in words[:i]:
                    prev.used = True
                    r.relations.append(ZRel("near", prev, words=f"离{prev.word}最近"))
                    i += 1
                    continue
                selector = Selector(kind="superlative", superlative=sup, words=said)  # type: ignore[arg-type]
            elif w in COUNT_FROM_ZH:
                ord_dir = COUNT_FROM_ZH[w]
            elif w in L.RELATIONS_ZH or (w in L.DIRECTIONS_ZH):
                # A direction before an ordinal says where counting starts ("左边第二个").
                j = i + 1
                while j < n and (words[j] in _ORD_SKIP or words[j] in L.DIRECTIONS_ZH):
                    j += 1
                if w in L.DIRECTIONS_ZH and j < n and (_ORDINAL.match(words[j]) or words[j] == "第"):
                    ord_dir = L.DIRECTIONS_ZH[w]
                    i = j
                    continue
                kind = L.RELATIONS_ZH.get(w, "near")
                prev = last_free()
                prev_is_adjacent = prev is not None and any(t == prev.word for t in words[max(0, i - 2) : i])
                if not prev_is_adjacent and unread and unread_end == i - 1:
                    # "放在茶湖旁边": the reference was said but not understood: an unknown object.
                    add(ZNP("".join(unread), "unknown", words="".join(unread)))
                    prev, prev_is_adjacent, unread = r.nps[-1], True, []
                if kind == "between" and len([p for p in r.nps if not p.used]) >= 2:
                    a, b = [p for p in r.nps if not p.used][-2:]
                    a.used = b.used = True
                    r.ands = max(0, r.ands - 1)
                    r.relations.append(ZRel("between", a, b, words=f"{a.word}和{b.word}{w}"))
                elif prev is not None and prev_is_adjacent:
                    prev.used = True
                    r.relations.append(ZRel(kind, prev, words=f"{prev.word}{w}"))
                    start = i + 1
                elif kind == "between":
                    r.middle = True
                elif w in L.DIRECTIONS_ZH and kind in ("left_of", "right_of", "in_front_of", "behind"):
                    # "左边的苹果": the apple on the left.
                    selector = selector or Selector(kind="superlative", superlative=L.SUPERLATIVES_ZH[w], words=w)  # type: ignore[arg-type]
            elif w in L.SPEAKER_ZH:
                add(ZNP(w, "speaker", words=w))
            elif w in L.LOCATIONS_ZH:
                add(ZNP(w, "location", words=w))
            elif w in _PRONOUNS:
                add(ZNP(w, "pronoun", words=w))
            elif w in L.CONJ_AND_ZH:
                conj_pending = "and"
            elif w in L.CONJ_OR_ZH:
                conj_pending = "or"
            elif self.g.is_object_zh(w):
                add(ZNP(w, "noun", words=w))
            elif w in L.WILDCARD_HEADS_ZH - {"那个", "这个", "一个", "那一个", "这一个"}:
                add(ZNP(w, "wildcard", words=w))
            elif (flag.startswith("n") and len(w) >= 2 and w not in L.FILLERS_ZH and w not in L.DETERMINER_ZH
                  and not self._attribute(words, i)):
                add(ZNP(w, "unknown", words=w))
            elif _HAN.match(w) and w not in _QUIET and w not in L.FILLERS_ZH and w not in L.DETERMINER_ZH:
                # Characters no rule reads (jieba splits an unknown word into them: 茶湖 -> 茶, 湖).
                if unread_end != i - 1:
                    unread = []
                unread.append(w)
                unread_end = i
            i += 1
        r.dangling = conj_pending
        # "最大的", "红色的那个", "马克杯和碗之间的": modifiers with no noun after them mean "that one".
        # (Not "桌子上的": everything is on the table, that picks out no object.)
        trailing_rel = any(rel.ref.kind != "location" for rel in r.relations) and words[-1:] == ["的"] and not any(
            not np_.used and np_.kind in ("noun", "unknown", "wildcard") for np_ in r.nps)
        if selector is not None or colours or sizes or trailing_rel:
            # (Characters left after the modifiers are no reason to refuse: "红色的那页",
            # "最左边等" are Whisper's words for 那个 / 的 far more often than a noun.)
            add(ZNP("那个", "wildcard", words="那个"))
        return r

    def _attribute(self, words: list[str], i: int) -> bool:
        """An unknown noun before 的 and an object noun describes that object ("那个颜色的易拉罐"),
        it is not a second object."""
        return (i + 1 < len(words) and words[i + 1] == "的"
                and any(self.g.is_object_zh(w) for w in words[i + 2 :]))

    # ------------------------------------------------------------ clause
    def _parse_clause(self, toks: list[tuple[str, str]]) -> tuple[Pieces, Region, Region | None]:
        words = [t for t, _ in toks]
        p = Pieces()
        joined = "".join(words)
        if joined.startswith(_NEGATION):
            p.issues.append(Issue("rejected", "I only act on positive commands; say what to pick up instead"))
        acts = self._find_action(words)
        p.has_verb = bool(acts)
        if not acts and any(m in joined for m in L.STATEMENT_ZH):
            p.issues.append(Issue("rejected", "that sounds like a question or a remark, not a command; say e.g. '给我一个红色的苹果'"))
        ba = next((k for k, w in enumerate(words) if w == "把" and (k == 0 or words[k - 1] not in _NUM_BEFORE_BA)), None)
        target_toks, dest_toks = toks, None
        if ba is not None:
            after = [a for a in acts if a[0] > ba]
            if after:
                s, e, act, _ = after[0]
                p.action = act
                target_toks = toks[ba + 1 : s]
                dest_toks = toks[e:] if act == "place" else None
                if act != "place" and any(a[2] == "place" for a in after[1:]):
                    pl = next(a for a in after[1:] if a[2] == "place")
                    p.action, dest_toks = "place", toks[pl[1] :]
                elif act == "pick" and any(a[2] == "give" for a in after[1:]):
                    p.action = "give"  # "把杯子拿出来给我": picked up to be handed over
            else:
                target_toks = toks[ba + 1 :]
        elif acts:
            s, e, act, _ = acts[0]
            p.action = act
            later_place = next((a for a in acts[1:] if a[2] == "place"), None)
            later_give = next((a for a in acts[1:] if a[2] == "give"), None)
            if act == "place":
                # "放苹果到盘子上" (rare): target up to 到/在.
                stop = next((k for k in range(e, len(words)) if words[k] in ("到", "在")), len(words))
                target_toks, dest_toks = toks[e:stop], toks[stop + 1 :]
            elif later_place:
                target_toks, dest_toks = toks[e : later_place[0]], toks[later_place[1] :]
                p.action = "place"
            else:
                end = later_give[0] if later_give else len(words)
                target_toks = toks[e:end]
                if later_give:
                    p.action = "give"
        target_toks = [(w, f) for w, f in target_toks if w not in L.FILLERS_ZH]
        quantity = next((w for w, _ in target_toks if w.startswith(L.QUANTITY_ZH) and not w.startswith("第")), None)
        if quantity:
            p.issues.append(Issue("ambiguous", f"I can take one object at a time ('{quantity}'): which one first?"))
        region = self._region(target_toks)
        if any(w in _ANY_ZH for w in words) and not any(
                not n.used and n.kind in ("noun", "unknown", "wildcard", "pronoun") for n in region.nps):
            # "随便拿一个": any object will do (as English "anything").
            region.nps.append(ZNP("东西", "wildcard", words="".join(w for w in words if w in _ANY_ZH)))
        dest = self._region([(w, f) for w, f in dest_toks if w not in L.FILLERS_ZH]) if dest_toks else None
        return p, region, dest

    def _ground(self, np_: ZNP) -> Grounding | None:
        if np_.kind == "wildcard":
            return self.g.wildcard(np_.word)
        if np_.kind in ("noun", "unknown"):
            return self.g.ground_zh(np_.word)
        return None

    def _np(self, np_: ZNP, g: Grounding | None):
        return noun_phrase(np_.word if np_.kind != "speaker" else "我", np_.colours, np_.sizes, g, np_.words)

    def _assemble(self, p: Pieces, region: Region, dest: Region | None, keywords=()) -> Pieces:
        p.keywords = tuple(keywords)
        free = [np_ for np_ in region.nps if not np_.used and np_.kind not in ("location", "speaker")]
        objects = [np_ for np_ in free if np_.kind in ("noun", "unknown", "pronoun")]
        if not objects:
            objects = [np_ for np_ in free if np_.kind == "wildcard"]
        if not objects:
            if not p.issues and any(np_.kind == "location" for np_ in region.nps):
                p.issues.append(Issue("rejected", "the table is where objects stand, not an object to pick; name an object, e.g. '红色的苹果'"))
            elif not p.issues:
                p.issues.append(Issue("rejected", "I could not find an object in the command; say e.g. '给我一个红色的苹果'"))
            return p
        target = objects[-1]
        if target.kind == "pronoun":
            p.issues.append(Issue("ambiguous", f"which object do you mean by '{target.word}'?"))
            return p
        if len(objects) > 1:
            if region.ors:
                p.issues.append(Issue("ambiguous", f"did you mean {' or '.join(o.word for o in objects)}?"))
            else:
                p.issues.append(Issue("ambiguous", f"I can take one object at a time: {' or '.join(o.word for o in objects)} first?"))
        if region.middle:
            p.issues.append(Issue("ambiguous", "in the middle of what: between which two objects?"))
        if region.dangling and len(objects) == 1:
            # A second object was offered but not understood: ask rather than take the first.
            p.issues.append(Issue("ambiguous", f"{target.word} or what else? I can take one object at a time"
                                  if region.dangling == "or" else f"{target.word} and what else? I can take one object at a time"))
        p.target_grounding = self._ground(target)
        p.target = self._np(target, p.target_grounding)
        selector = target.selector
        if selector is not None and selector.kind == "ordinal" and selector.direction is None:
            p.issues.append(Issue("ambiguous", f"'{selector.words}' counting from which side: left, right, front or back?"))
        rels = [r for r in region.relations if r.ref.kind != "location"]
        for r in [r for r in rels if r.ref.kind == "speaker"]:
            if selector is None:
                sup = {"in_front_of": "nearest", "near": "nearest", "left_of": "leftmost", "right_of": "rightmost", "behind": "farthest"}.get(r.kind)
                selector = Selector(kind="superlative", superlative=sup, words=r.words) if sup else None  # type: ignore[arg-type]
        rels = [r for r in rels if r.ref.kind != "speaker"]
        p.selector = selector
        if rels:
            r = rels[0]
            g1 = self._ground(r.ref)
            if g1:
                p.relation_groundings.append(g1)
            ref2 = None
            if r.ref2 is not None:
                g2 = self._ground(r.ref2)
                if g2:
                    p.relation_groundings.append(g2)
                ref2 = self._np(r.ref2, g2)
            p.relation = Relation(kind=r.kind, reference=self._np(r.ref, g1), reference2=ref2, words=r.words)  # type: ignore[arg-type]
        if p.action == "give":
            p.destination = Destination(kind="near", reference=None, words="给我")
        elif p.action == "place" and dest is not None:
            drels = [r for r in dest.relations if r.ref.kind != "location"]
            dnps = [d for d in dest.nps if not d.used and d.kind in ("noun", "unknown", "wildcard")]
            if drels:
                r = drels[-1]
                if r.ref.kind == "speaker":
                    p.destination = Destination(kind=r.kind if r.kind != "on" else "near", reference=None, words=r.words)  # type: ignore[arg-type]
                else:
                    g = self._ground(r.ref)
                    p.destination_grounding = g
                    ref2 = None
                    if r.ref2 is not None:
                        g2 = self._ground(r.ref2)
                        if g2:
                            p.relation_groundings.append(g2)
                        ref2 = self._np(r.ref2, g2)
                    p.destination = Destination(kind=r.kind, reference=self._np(r.ref, g), words=r.words, reference2=ref2)  # type: ignore[arg-type]
            elif dnps:
                g = self._ground(dnps[-1])
                p.destination_grounding = g
                p.destination = Destination(kind="on", reference=self._np(dnps[-1], g), words=dnps[-1].words)
            elif any(d.kind == "speaker" for d in dest.nps):
                p.destination = Destination(kind="near", reference=None, words="我")
        found = inside_nothing(p, self.g.category_of, lambda words: words.endswith(("里", "里面", "里边", "内", "中")))
        if found is not None:
            part, where = found
            head, target = part.reference.head, p.target.head
            question = f"你是说{target}和{head}吗？" if where == "find" else f"要把{target}放在哪里？"
            p.issues.append(Issue("ambiguous", f"“{part.words}”：{head}里放不了东西；{question}"))
        return p

    # ------------------------------------------------------------ exclusions
    def _starts_action(self, words: list[str], i: int) -> int:
        """Length of an action phrase starting at ``i`` (0 if none)."""
        for n in (4, 3, 2, 1):
            if i + n <= len(words) and any(w == "".join(words[i : i + n]) for w, _ in _ACTIONS):
                return n
        return 0

    def _cut(self, toks: list[tuple[str, str]]) -> tuple[list[tuple[str, str]], list[list[tuple[str, str]]], bool]:
        """(the tokens left, the excluded spans, whether a verb was negated): "除了积木以外", "不要红色的",
        "不是红色的那个", "别拿红色的苹果" are cut out before the clause is read, so that they are never its
        object (the English parser's cut_exclusions, for Mandarin)."""
        words = [w for w, _ in toks]
        out: list[tuple[str, str]] = []
        spans: list[list[tuple[str, str]]] = []
        negated = False
        i = 0
        while i < len(toks):
            w = words[i]
            if w == "除了":
                end = next((k for k in range(i + 1, len(toks)) if words[k] in _EXCEPT_END), len(toks))
                if end > i + 1:
                    spans.append(toks[i + 1 : end])
                    i = end + 1 + (end + 1 < len(toks) and words[end + 1] == "的")
                    continue
            if w in _EXCLUDE and i + 1 < len(toks):
                j = i + 1
                verb = self._starts_action(words, j)
                j += verb
                end = next((k for k in range(j + 1, len(toks)) if self._starts_action(words, k)), len(toks))
                span = [t for t in toks[j:end] if t[0] not in L.FILLERS_ZH]
                if span:
                    spans.append(span)
                    negated = negated or bool(verb) or w in ("不拿", "别拿")
                    if w == "不是" and any(self._starts_action([x for x, _ in out], k) for k in range(len(out))) \
                            and span[-1][0] not in L.WILDCARD_HEADS_ZH and self.g.is_object_zh(span[-1][0]):
                        # "拿起不是红色的苹果": the apple that is not red; the apple stays the object.
                        out.append(span[-1])
                    i = end
                    continue
            out.append(toks[i])
            i += 1
        return out, spans, negated

    def _add_exclusions(self, p: Pieces, spans: list[list[tuple[str, str]]], negated: bool) -> Pieces:
        for span in spans:
            region = self._region(span)
            for np_ in region.nps:
                if np_.used or np_.kind not in ("noun", "unknown", "wildcard"):
                    continue
                g = self._ground(np_)
                if g is not None and np_.kind != "wildcard":
                    p.exclusion_groundings.append(g)
                p.exclusions.append(self._np(np_, g))
            if region.relations or any(n.selector is not None for n in region.nps):
                p.issues.append(Issue("ambiguous", "我只能按名称、颜色或大小排除物体，不能按位置或顺序：你要哪一个？"))
        p.negated = negated
        if p.target is None and p.exclusions:
            # The "could not find an object" refusal gives way to the question about the exclusion.
            p.issues = [i for i in p.issues if "could not find an object" not in i.message]
        return p

    @staticmethod
    def _content(toks: list[tuple[str, str]]) -> tuple[ContentWord, ...]:
        """Colour and size words of the clause the command was read from (accounting.py)."""
        out = []
        for w, _ in toks:
            if w in L.COLOURS_ZH:
                out.append(ContentWord(w, "colour", L.COLOURS_ZH[w]))
        return tuple(out)

    # ------------------------------------------------------------ command
    def parse(self, text: str) -> Command:
        original, text = text, self._t2s(text)
        clauses = [part for c in _CLAUSE_SPLIT.split(text) if c and c.strip()
                   for part in _INLINE_CORRECTION.split(c) if part and part.strip()]
        if not clauses:
            return finish(Pieces(issues=[Issue("rejected", "the command is empty; say e.g. '给我一个红色的苹果'")]), "zh", text)
        # "拿起苹果，不对，香蕉": the clause after a correction replaces the one before it.
        kept: list[str] = []
        correcting = False
        for c in clauses:
            if c.strip() in _CORRECTIONS:
                correcting = bool(kept)
                continue
            if correcting:
                before = kept.pop()
                verb = next((w for w, _ in _ACTIONS if before.startswith(w)), "")
                if not any(c.startswith(w) for w, _ in _ACTIONS) and not c.startswith("把"):
                    c = verb + c
            kept.append(c)
            correcting = False
        clauses = kept or clauses
        spans: list[list[tuple[str, str]]] = []
        negated = False
        kept_toks = []
        for c in clauses:
            toks, cut, neg = self._cut(self.tokens(c))
            spans += cut
            negated = negated or neg
            if toks:
                kept_toks.append(toks)
        if not kept_toks:  # only what not to take was said
            return finish(self._add_exclusions(Pieces(), spans, negated), "zh", original)
        parsed = [self._parse_clause(t) for t in kept_toks]
        parsed = self._merge_appositives(parsed)
        if len(parsed) == 1:
            p, region, dest = parsed[0]
            p = self._add_exclusions(self._assemble(p, region, dest), spans, negated)
            p.content = self._content(kept_toks[0]) if len(kept_toks) == 1 else ()
            return finish(p, "zh", original)
        return self._rambling(text, parsed, original, spans, negated)

    @staticmethod
    def _merge_appositives(parsed):
        """"拿起马克杯，蓝色的那个": a clause of modifiers only describes the object before it."""
        out = []
        for p, region, dest in parsed:
            free = [n for n in region.nps if not n.used and n.kind not in ("location", "speaker")]
            if out and p.has_verb and not free and p.action in ("give", "place") and not p.issues:
                # "拿起苹果然后递给我": a verb-only clause says what to do with the object before.
                prev_p, prev_region, prev_dest = out[-1]
                prev_p.action = p.action
                out[-1] = (prev_p, prev_region, dest if p.action == "place" else prev_dest)
                continue
            if out and not p.has_verb and not p.issues and len(free) == 1 and free[0].kind == "wildcard":
                prev_region = out[-1][1]
                prev_obj = [n for n in prev_region.nps if not n.used and n.kind in ("noun", "unknown")]
                if prev_obj:
                    w = free[0]
                    prev_obj[-1].colours = prev_obj[-1].colours + w.colours
                    prev_obj[-1].sizes = prev_obj[-1].sizes + w.sizes
                    prev_obj[-1].selector = prev_obj[-1].selector or w.selector
                    prev_region.relations += region.relations
                    continue
            out.append((p, region, dest))
        return out

    def _rambling(self, text: str, parsed, original: str, spans=(), negated: bool = False) -> Command:
        ranked = textrank_zh(text, self.ranker)
        rank = dict(ranked)
        keywords = tuple(w for w, _ in ranked[:8])
        # "拿起苹果然后把它放到盘子上": "它" is the object of the clause before.
        for k in range(1, len(parsed)):
            p, region, dest = parsed[k]
            free = [n for n in region.nps if not n.used and n.kind not in ("location", "speaker")]
            if free and free[-1].kind == "pronoun":
                prev_region = parsed[k - 1][1]
                prev_obj = [n for n in prev_region.nps if not n.used and n.kind in ("noun", "unknown")]
                if prev_obj:
                    region.nps = [n for n in region.nps if n.kind != "pronoun"] + prev_obj[-1:]
                    region.relations = prev_region.relations + region.relations
                    parsed[k - 1] = (Pieces(), Region(), None)

        def target_of(region: Region) -> ZNP | None:
            free = [n for n in region.nps if not n.used and n.kind in ("noun", "unknown", "wildcard", "pronoun")]
            return free[-1] if free else None

        cands = [(p, r, d) for p, r, d in parsed if target_of(r) is not None]
        known = [(p, r, d) for p, r, d in cands if target_of(r).kind != "unknown"]
        acted = [c for c in known if c[0].has_verb]
        for tier in (acted, known, cands):
            if tier:
                best = max(tier, key=lambda c: (c[0].has_verb, rank.get(target_of(c[1]).word, 0.0)))
                p, region, dest = best
                return finish(self._add_exclusions(self._assemble(p, region, dest, keywords), list(spans), negated), "zh", original)
        if spans:
            return finish(self._add_exclusions(Pieces(keywords=keywords), list(spans), negated), "zh", original)
        return finish(Pieces(keywords=keywords, issues=[Issue("rejected", "I could not find an object in the command; say e.g. '给我一个红色的苹果'")]), "zh", original)
