"""Mandarin regions to ``Pieces``: the target, its selector and relation, the destination, the exclusions.

``assemble`` takes the target region and the destination region of the clause chosen to act on;
``add_exclusions`` the cut-out spans. ``assemble.finish`` then decides the status, as for English.
"""

from __future__ import annotations

from collections.abc import Sequence

from saygrasp.core.command import Destination, NounPhrase, Relation, Selector
from saygrasp.language.assemble import Issue, Pieces, inside_nothing, noun_phrase
from saygrasp.language.grounding import Grounder, Grounding
from saygrasp.language.regions_zh import ZNP, Region, RegionReader, ZRel

Token = tuple[str, str]  # (word, jieba part-of-speech flag)

# A side of the speaker said of the object to pick is a superlative ("我前面的": the nearest).
_SPEAKER_SUPERLATIVE = {"in_front_of": "nearest", "near": "nearest", "left_of": "leftmost", "right_of": "rightmost", "behind": "farthest"}


def ground(g: Grounder, np_: ZNP) -> Grounding | None:
    if np_.kind == "wildcard":
        return g.wildcard(np_.word)
    if np_.kind in ("noun", "unknown") and not np_.shape_noun:  # a shape noun ("圆柱") names no library object
        return g.ground_zh(np_.word)
    return None


def noun_phrase_of(np_: ZNP, grounding: Grounding | None) -> NounPhrase:
    return noun_phrase(np_.word if np_.kind != "speaker" else "我", np_.colours, np_.sizes, grounding, np_.words,
                       np_.shapes)


def assemble(g: Grounder, p: Pieces, region: Region, dest: Region | None, keywords: Sequence[str] = ()) -> Pieces:
    """Fill ``p`` from the clause's target ``region`` and destination region ``dest``."""
    p.keywords = tuple(keywords)
    target = _target(p, region)
    if target is None:
        return p
    p.target_grounding = ground(g, target)
    p.target = noun_phrase_of(target, p.target_grounding)
    rels = [r for r in region.relations if r.ref.kind != "location"]
    p.selector = _selector(p, target, rels)
    rels = [r for r in rels if r.ref.kind != "speaker"]
    if rels:
        _relation(g, p, rels[0])
    if p.action == "give":
        p.destination = Destination(kind="near", reference=None, words="给我")
    elif p.action == "place" and dest is not None:
        _destination(g, p, dest)
    _check_inside(g, p)
    return p


def _target(p: Pieces, region: Region) -> ZNP | None:
    """The object to act on (the last free one), or None with the reason in ``p.issues``."""
    free = [np_ for np_ in region.nps if not np_.used and np_.kind not in ("location", "speaker")]
    objects = [np_ for np_ in free if np_.kind in ("noun", "unknown", "pronoun")]
    if not objects:
        objects = [np_ for np_ in free if np_.kind == "wildcard"]
    if not objects:
        if not p.issues and any(np_.kind == "location" for np_ in region.nps):
            p.issues.append(Issue("rejected", "the table is where objects stand, not an object to pick; name an object, e.g. '红色的苹果'"))
        elif not p.issues:
            p.issues.append(Issue("rejected", "I could not find an object in the command; say e.g. '给我一个红色的苹果'"))
        return None
    target = objects[-1]
    if target.kind == "pronoun":
        p.issues.append(Issue("ambiguous", f"which object do you mean by '{target.word}'?"))
        return None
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
    return target


def _selector(p: Pieces, target: ZNP, rels: list[ZRel]) -> Selector | None:
    selector = target.selector
    if selector is not None and selector.kind == "ordinal" and selector.direction is None:
        p.issues.append(Issue("ambiguous", f"'{selector.words}' counting from which side: left, right, front or back?"))
    for r in [r for r in rels if r.ref.kind == "speaker"]:
        if selector is None:
            sup = _SPEAKER_SUPERLATIVE.get(r.kind)
            selector = Selector(kind="superlative", superlative=sup, words=r.words) if sup else None  # type: ignore[arg-type]
    return selector


def _second_reference(g: Grounder, p: Pieces, r: ZRel) -> NounPhrase | None:
    """The second object of a two-object relation ("between the X and the Y"), grounded."""
    if r.ref2 is None:
        return None
    g2 = ground(g, r.ref2)
    if g2:
        p.relation_groundings.append(g2)
    return noun_phrase_of(r.ref2, g2)


def _relation(g: Grounder, p: Pieces, r: ZRel) -> None:
    g1 = ground(g, r.ref)
    if g1:
        p.relation_groundings.append(g1)
    ref2 = _second_reference(g, p, r)
    p.relation = Relation(kind=r.kind, reference=noun_phrase_of(r.ref, g1), reference2=ref2, words=r.words)  # type: ignore[arg-type]


def _destination(g: Grounder, p: Pieces, dest: Region) -> None:
    drels = [r for r in dest.relations if r.ref.kind != "location"]
    dnps = [d for d in dest.nps if not d.used and d.kind in ("noun", "unknown", "wildcard")]
    if drels:
        r = drels[-1]
        if r.ref.kind == "speaker":
            p.destination = Destination(kind=r.kind if r.kind != "on" else "near", reference=None, words=r.words)  # type: ignore[arg-type]
        else:
            dg = ground(g, r.ref)
            p.destination_grounding = dg
            ref2 = _second_reference(g, p, r)
            p.destination = Destination(kind=r.kind, reference=noun_phrase_of(r.ref, dg), words=r.words, reference2=ref2)  # type: ignore[arg-type]
    elif dnps:
        dg = ground(g, dnps[-1])
        p.destination_grounding = dg
        p.destination = Destination(kind="on", reference=noun_phrase_of(dnps[-1], dg), words=dnps[-1].words)
    elif any(d.kind == "speaker" for d in dest.nps):
        p.destination = Destination(kind="near", reference=None, words="我")


def _check_inside(g: Grounder, p: Pieces) -> None:
    """Ask back when the target is found or put *in* an object that holds nothing (``inside_nothing``)."""
    found = inside_nothing(p, g.category_of, lambda words: words.endswith(("里", "里面", "里边", "内", "中")))
    if found is not None:
        part, where = found
        head, target = part.reference.head, p.target.head
        question = f"你是说{target}和{head}吗？" if where == "find" else f"要把{target}放在哪里？"
        p.issues.append(Issue("ambiguous", f"“{part.words}”：{head}里放不了东西；{question}"))


def add_exclusions(regions: RegionReader, p: Pieces, spans: list[list[Token]], negated: bool) -> Pieces:
    """The cut-out spans as exclusions of ``p``; only names, colours and sizes can leave an object out."""
    for span in spans:
        region = regions.read(span)
        for np_ in region.nps:
            if np_.used or np_.kind not in ("noun", "unknown", "wildcard"):
                continue
            eg = ground(regions.g, np_)
            if eg is not None and np_.kind != "wildcard":
                p.exclusion_groundings.append(eg)
            p.exclusions.append(noun_phrase_of(np_, eg))
        if region.relations or any(n.selector is not None for n in region.nps):
            p.issues.append(Issue("ambiguous", "我只能按名称、颜色或大小排除物体，不能按位置或顺序：你要哪一个？"))
    p.negated = negated
    if p.target is None and p.exclusions:
        # The "could not find an object" refusal gives way to the question about the exclusion.
        p.issues = [i for i in p.issues if "could not find an object" not in i.message]
    return p
