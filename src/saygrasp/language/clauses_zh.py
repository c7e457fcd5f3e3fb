"""Mandarin clauses: the action words, the split into target and destination, and the exclusions.

The ba-construction "把 X 放在 Y" splits target X from destination Y; without 把 the
target follows the verb ("拿起红色的苹果"). Exclusions ("除了积木以外", "不要红色的",
"不是红色的那个", "别拿红色的苹果") are cut out before a clause is read, so that they are
never its object (``cut_exclusions``, the English ``exclusions_en.cut_exclusions`` for Mandarin).
"""

from __future__ import annotations

from collections.abc import Callable

from saygrasp.core import lexicon as L
from saygrasp.language.accounting import ContentWord
from saygrasp.language.assemble import Issue, Pieces
from saygrasp.language.grounding import Grounder
from saygrasp.language.regions_zh import ZNP, Region, RegionReader
from saygrasp.language.shapes import shape_zh

Token = tuple[str, str]  # (word, jieba part-of-speech flag)

_GIVE_EXTRA = ("帮我拿", "帮我取", "帮我递", "帮我拿来", "给我拿来")
ACTIONS = sorted(
    [(w, "give") for w in (*L.GIVE_ZH, *_GIVE_EXTRA)] + [(w, "place") for w in L.PLACE_ZH] + [(w, "pick") for w in L.PICK_ZH],
    key=lambda kv: -len(kv[0]),
)
_NEGATION = ("不要", "别", "不用", "不许", "禁止", "不准")
# Markers of an exclusion: what follows (up to the next verb) must not be taken. 除了 runs to 以外 / 之外.
_EXCLUDE = frozenset({*_NEGATION, "不是", "不拿", "别拿"})
_EXCEPT_END = frozenset({"以外", "之外", "外"})
# "随便拿一个", "任何东西": any object will do.
_ANY_ZH = frozenset({"随便", "任何", "任意", "随意"})
_NUM_BEFORE_BA = frozenset({"一", "那", "这", "哪", "两", "几"})


def find_actions(toks: list[str]) -> list[tuple[int, int, str, str]]:
    """All action phrases as (start, end, action, phrase), left to right."""
    found = []
    i = 0
    while i < len(toks):
        for n in (4, 3, 2, 1):
            phrase = "".join(toks[i : i + n])
            if i + n > len(toks):
                continue
            act = next((a for w, a in ACTIONS if w == phrase), None)
            if act:
                found.append((i, i + n, act, phrase))
                i += n
                break
        else:
            i += 1
    return found


def starts_action(words: list[str], i: int) -> int:
    """Length of an action phrase starting at ``i`` (0 if none)."""
    for n in (4, 3, 2, 1):
        if i + n <= len(words) and any(w == "".join(words[i : i + n]) for w, _ in ACTIONS):
            return n
    return 0


def parse_clause(regions: RegionReader, toks: list[Token]) -> tuple[Pieces, Region, Region | None]:
    """The pieces of one clause (action, issues), its target region and its destination region."""
    words = [t for t, _ in toks]
    p = Pieces()
    joined = "".join(words)
    if joined.startswith(_NEGATION):
        p.issues.append(Issue("rejected", "I only act on positive commands; say what to pick up instead"))
    acts = find_actions(words)
    p.has_verb = bool(acts)
    if not acts and any(m in joined for m in L.STATEMENT_ZH):
        p.issues.append(Issue("rejected", "that sounds like a question or a remark, not a command; say e.g. '给我一个红色的苹果'"))
    target_toks, dest_toks = _split_at_verbs(p, toks, acts)
    target_toks = [(w, f) for w, f in target_toks if w not in L.FILLERS_ZH]
    quantity = next((w for w, _ in target_toks if w.startswith(L.QUANTITY_ZH) and not w.startswith("第")), None)
    if quantity:
        p.issues.append(Issue("ambiguous", f"I can take one object at a time ('{quantity}'): which one first?"))
    region = regions.read(target_toks)
    if any(w in _ANY_ZH for w in words) and not any(
            not n.used and n.kind in ("noun", "unknown", "wildcard", "pronoun") for n in region.nps):
        # "随便拿一个": any object will do (as English "anything").
        region.nps.append(ZNP("东西", "wildcard", words="".join(w for w in words if w in _ANY_ZH)))
    dest = regions.read([(w, f) for w, f in dest_toks if w not in L.FILLERS_ZH]) if dest_toks else None
    return p, region, dest


def _split_at_verbs(p: Pieces, toks: list[Token], acts: list[tuple[int, int, str, str]]) -> tuple[list[Token], list[Token] | None]:
    """(the target's tokens, the destination's tokens or None), and the action in ``p``."""
    words = [t for t, _ in toks]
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
    return target_toks, dest_toks


def cut_exclusions(g: Grounder, toks: list[Token]) -> tuple[list[Token], list[list[Token]], bool]:
    """(the tokens left, the excluded spans, whether a verb was negated): "除了积木以外", "不要红色的",
    "不是红色的那个", "别拿红色的苹果" are cut out before the clause is read, so that they are never its
    object (the English parser's cut_exclusions, for Mandarin)."""
    words = [w for w, _ in toks]
    out: list[Token] = []
    spans: list[list[Token]] = []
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
            verb = starts_action(words, j)
            j += verb
            end = next((k for k in range(j + 1, len(toks)) if starts_action(words, k)), len(toks))
            span = [t for t in toks[j:end] if t[0] not in L.FILLERS_ZH]
            if span:
                spans.append(span)
                negated = negated or bool(verb) or w in ("不拿", "别拿")
                if w == "不是" and any(starts_action([x for x, _ in out], k) for k in range(len(out))) \
                        and span[-1][0] not in L.WILDCARD_HEADS_ZH and g.is_object_zh(span[-1][0]):
                    # "拿起不是红色的苹果": the apple that is not red; the apple stays the object.
                    out.append(span[-1])
                i = end
                continue
        out.append(toks[i])
        i += 1
    return out, spans, negated


def content_words(toks: list[Token], is_object: Callable[[str], bool] = lambda w: False) -> tuple[ContentWord, ...]:
    """Colour and shape words of the clause the command was read from (accounting.py); a shape word
    that names a library object (``is_object``: "方块") is its noun."""
    out = []
    words = [w for w, _ in toks]
    for k, w in enumerate(words):
        if w in L.COLOURS_ZH:
            out.append(ContentWord(w, "colour", L.COLOURS_ZH[w]))
        elif shape_zh(words, k)[0] and not is_object(w):
            out.append(ContentWord(w, "shape", " ".join(shape_zh(words, k)[0])))
    return tuple(out)
