"""An English ``Clause`` to a ``Command``: what to pick, how to find it, where it goes, what to ask.

``to_command`` turns the clause chosen to act on into ``Pieces`` (``assemble.py``) step by step:
the exclusions, the issues with the clause itself (a negation, an unknown verb, no object, several
objects), the relations and destinations (which prepositional phrase says where the target lies and
which where it goes; "you" turned into the speaker's frame), the selector, the groundings; then
``assemble.finish`` decides the status.
"""

from __future__ import annotations

from collections.abc import Sequence

from saygrasp.core.command import Command, Destination, NounPhrase, Relation, Selector
from saygrasp.language.assemble import Issue, Pieces, finish, inside_nothing, noun_phrase
from saygrasp.language.exclusions_en import NEGATION_WORDS, content_words
from saygrasp.language.grounding import Grounder, Grounding
from saygrasp.language.modifiers_en import read_post_modifiers
from saygrasp.language.phrases_en import MOVE_VERBS, NP, PP, Clause, PhraseReader
from saygrasp.language.tokens_en import strip_fillers

# Verbs after which "for me" means "give it to me".
_FOR_ME_VERBS = frozenset({"get", "grab", "fetch", "bring"})
# "you" is the robot, across the table from the speaker: its sides are the speaker's mirrored.
_ROBOT_TO_SPEAKER = {"in_front_of": "behind", "near": "behind", "left_of": "right_of", "right_of": "left_of", "behind": "behind"}
# A side of the speaker said of the object to pick is a superlative ("the one in front of me": the nearest).
_SPEAKER_SUPERLATIVE = {"in_front_of": "nearest", "near": "nearest", "left_of": "leftmost", "right_of": "rightmost", "behind": "farthest"}
_OPPOSITE = {"left": "right", "right": "left", "front": "back", "back": "front"}


def np_grounding(g: Grounder, np_: NP) -> Grounding | None:
    """The library objects the phrase may mean; None for a phrase that names none (the speaker, a
    pronoun, a shape noun: "the cylinder" is any object of that shape, ``NounPhrase.unlisted``)."""
    if np_.kind == "wildcard":
        return g.wildcard(np_.head[0])
    if np_.kind in ("noun",) and not np_.shape_noun:
        return g.ground_en(np_.noun)
    return None


def _noun_phrase(np_: NP, grounding: Grounding | None, extra_colours: Sequence[str] = ()) -> NounPhrase:
    head = " ".join(np_.head) if np_.kind != "speaker" else "me"
    return noun_phrase(head, [*np_.colours, *extra_colours], np_.sizes, grounding, np_.text, np_.shapes)


def to_command(reader: PhraseReader, c: Clause, text: str, keywords: tuple[str, ...], spans: Sequence[list[str]] = (),
               negated_action: str | None = None) -> Command:
    """The command of clause ``c`` said as ``text``, with the cut-out exclusion ``spans``."""
    p = Pieces(action=c.action or negated_action or "pick", keywords=keywords,
               has_verb=bool(c.action or negated_action))
    spans = [strip_fillers(s) for s in spans]
    _exclusions(reader, p, spans)
    p.negated = negated_action is not None
    p.content = content_words(c.tokens + [t for s in spans for t in s], reader.object_words)
    _negation_issues(c, p)
    if c.unknown_verb:
        # No action understood, so nothing to act on: the words after the verb are not reported as a
        # target ("Bramp the model" is not about an unknown 'model'; "close the mug" not about the mug).
        p.issues.append(Issue("rejected", f"'{c.unknown_verb}' is not something I can do; I can pick up, place or hand over "
                                          "an object, e.g. 'pick up the red apple'"))
        return finish(p, "en", text)
    target = _target(c, p)
    pps, dest_pps = _destinations(c, p)
    pps, dest_pps, speaker_pps = _speaker_and_motion(c, p, pps, dest_pps)
    p.selector, dest_pps = _selector(c, p, target, speaker_pps, dest_pps)
    if target is not None:
        p.target_grounding = np_grounding(reader.g, target)
        p.target = _noun_phrase(target, p.target_grounding, c.post_colours)
    _pronoun_references(p, pps, dest_pps)
    if pps:
        _relation(reader.g, p, pps[0])
    _destination(reader.g, p, dest_pps)
    _check_inside(reader.g, p)
    return finish(p, "en", text)


def _exclusions(reader: PhraseReader, p: Pieces, spans: list[list[str]]) -> None:
    """The cut-out exclusions as noun phrases ("not the red one", "except the mug and the bowl")."""
    for span in spans:
        j = 0
        while j < len(span):
            np_, j = reader.parse_np(span, j)
            if np_ is None:
                break
            rest = Clause(target=np_)
            k = j
            while k < len(span) and span[k] not in ("and", "or", "nor", ","):
                k += 1
            read_post_modifiers(reader, span[:k], j, rest, rest.pps)
            if np_.selector is not None or rest.pps or rest.superlative or rest.direction or rest.middle:
                # Leaving out "the one left of the mug" or "the second one" needs the relation or the
                # rank grounded for what is left out; perception grounds names, colours and sizes only.
                p.issues.append(Issue("ambiguous", f"I can leave out an object by its name, colour or size, not by "
                                                   f"where it is or its rank ('{' '.join(span)}'): which object do you mean?"))
            g = np_grounding(reader.g, np_)
            if g is not None and np_.kind == "noun":
                p.exclusion_groundings.append(g)
            p.exclusions.append(_noun_phrase(np_, g, rest.post_colours))
            j = k + 1


def _negation_issues(c: Clause, p: Pieces) -> None:
    negation = next((k for k, t in enumerate(c.tokens) if t in NEGATION_WORDS and k > 0), None)
    if negation is not None:
        # A negation that is no exclusion ("the apple that is not on the plate"): its scope is not
        # understood, and dropping it would act on the opposite of what was said.
        p.issues.append(Issue("ambiguous", f"I could not use '{' '.join(c.tokens[negation:])}': say which object to "
                                           "pick up, e.g. 'the apple, not the red one'"))
    if c.negated:
        p.issues.append(Issue("rejected", "I only act on positive commands; say what to pick up instead"))


def _target(c: Clause, p: Pieces) -> NP | None:
    """The noun phrase to act on (None for the table, the speaker, a pronoun), and the issues of the clause."""
    target = c.target
    if target is not None and target.kind == "location":
        target = None
        p.issues.append(Issue("rejected", "the table is where objects stand, not an object to pick; name an object, e.g. 'the red apple'"))
    if target is not None and target.kind == "speaker":
        target = None
    if target is not None and target.kind == "pronoun":
        p.issues.append(Issue("ambiguous", f"which object do you mean by '{target.text}'?"))
        target = None
    if c.statement and not p.issues:
        p.issues.append(Issue("rejected", "that sounds like a question or a remark, not a command; say e.g. 'pick up the red apple'"))
    if target is None and not p.issues and not p.exclusions:  # an exclusion alone is asked about in finish()
        p.issues.append(Issue("rejected", "I could not find an object in the command; say e.g. 'pick up the red apple'"))
    if c.middle:
        p.issues.append(Issue("ambiguous", "in the middle of what: between which two objects?"))
    if c.misplaced_relation and not p.issues:
        p.issues.append(Issue("ambiguous", f"I could not use '{c.misplaced_relation}' for what to pick: do you "
                                           f"mean next to it, or not that one?"))
    if c.unread_reference and not p.issues:
        p.issues.append(Issue("ambiguous", f"'{c.unread_reference}': which object is that? Say it again, e.g. "
                                           "'next to the mug'"))
    if c.quantity and target is not None:
        p.issues.append(Issue("ambiguous", f"I can take one object at a time: which {' '.join(target.head)} first?"))
    for conj, other in c.extra_targets:
        if target is None:
            break
        a, b = " ".join(target.head), " ".join(other.head)
        if conj == "or":
            p.issues.append(Issue("ambiguous", f"did you mean the {a} or the {b}?"))
        else:
            p.issues.append(Issue("ambiguous", f"I can take one object at a time: the {a} or the {b} first?"))
    return target


def _destinations(c: Clause, p: Pieces) -> tuple[list[PP], list[PP]]:
    """(relations of the target, destinations): for a place the last phrase not saying where the
    target is now is where it goes; "you" is turned into the speaker's frame."""
    pps = [pp for pp in c.pps if pp.ref.kind != "location"]
    dest_pps = [pp for pp in c.dest_pps if pp.ref.kind != "location"]
    if p.action == "place" and not dest_pps and c.side_pp is not None:
        dest_pps = [c.side_pp]
    if p.action == "place" and not dest_pps and [pp for pp in pps if not pp.source]:
        last = [pp for pp in pps if not pp.source][-1]
        pps.remove(last)
        dest_pps = [last]
    for group in (pps, dest_pps):
        for k, pp in enumerate(group):
            if pp.ref.kind == "robot":
                kind = _ROBOT_TO_SPEAKER.get(pp.kind, "behind")
                group[k] = PP(kind, NP(kind="speaker", words=pp.ref.words), words=pp.words)
    return pps, dest_pps


def _speaker_and_motion(c: Clause, p: Pieces, pps: list[PP], dest_pps: list[PP]) -> tuple[list[PP], list[PP], list[PP]]:
    """Phrases about the speaker set apart, and the action they or a moving verb imply ("bring the
    banana to the plate" is a place, "get me the cup" / "... to me" a give)."""
    speaker_pps = [pp for pp in pps if pp.ref.kind == "speaker"]
    pps = [pp for pp in pps if pp.ref.kind != "speaker"]
    if c.verb in MOVE_VERBS and p.action in ("pick", "give") and not dest_pps:
        # "bring the banana to the plate" moves it; "take the remote to the left of the phone" names it.
        moved = [pp for pp in pps if pp.words[:1] in (["to"], ["into"], ["onto"])
                 and not set(pp.words[1:3]) & {"left", "right", "front", "back"}]
        if moved:
            p.action = "place"
            dest_pps = [moved[-1]]
            pps.remove(moved[-1])
    if c.for_me and p.action == "pick" and c.verb in _FOR_ME_VERBS:
        p.action = "give"
    if speaker_pps and p.action in ("give", "pick") and any(pp.words[:1] == ["to"] for pp in speaker_pps):
        p.action = "give"
        speaker_pps = [pp for pp in speaker_pps if pp.words[:1] != ["to"]]
    if c.to_speaker or p.action == "give":
        p.action = "give" if p.action != "place" else "place"
    return pps, dest_pps, speaker_pps


def _selector(c: Clause, p: Pieces, target: NP | None, speaker_pps: list[PP],
              dest_pps: list[PP]) -> tuple[Selector | None, list[PP]]:
    """The ordinal or superlative (an ordinal gets its counting direction; "the last" counts from the
    other side), and the destinations (a side of the speaker is one for a place)."""
    selector = target.selector if target is not None else None
    if c.superlative and selector is None:
        selector = Selector(kind="superlative", superlative=c.superlative[0], words=c.superlative[1])  # type: ignore[arg-type]
    if selector is not None and selector.kind == "ordinal":
        direction = c.direction
        if selector.index == -1:
            selector = Selector(kind="ordinal", index=1, direction=_OPPOSITE.get(direction or "", None), words=selector.words)  # type: ignore[arg-type]
        else:
            selector = Selector(kind="ordinal", index=selector.index, direction=direction, words=selector.words)  # type: ignore[arg-type]
        if selector.direction is None:
            p.issues.append(Issue("ambiguous", f"'{selector.words}' counting from which side: left, right, front or back?"))
    for pp in speaker_pps:
        if selector is None and p.action != "place":
            sup = _SPEAKER_SUPERLATIVE.get(pp.kind)
            if sup:
                selector = Selector(kind="superlative", superlative=sup, words=" ".join(pp.words))  # type: ignore[arg-type]
        elif p.action == "place" and not dest_pps:
            dest_pps = [pp]
    return selector, dest_pps


def _pronoun_references(p: Pieces, pps: list[PP], dest_pps: list[PP]) -> None:
    """"left of it", "put the mug in front of it": a pronoun as the reference names no object in a lone
    command (Whisper also inserts one: "the cup left of it, elephant"); ask rather than act without it."""
    place_ref = dest_pps[-1].ref if p.action == "place" and dest_pps else None
    for ref in [pp.ref for pp in pps[:1]] + ([place_ref] if place_ref is not None else []):
        if ref.kind == "pronoun" and not any(i.status == "ambiguous" for i in p.issues):
            p.issues.append(Issue("ambiguous", f"which object do you mean by '{ref.text}'?"))


def _relation(g: Grounder, p: Pieces, pp: PP) -> None:
    g1 = np_grounding(g, pp.ref)
    ref = _noun_phrase(pp.ref, g1)
    ref2 = None
    if g1:
        p.relation_groundings.append(g1)
    if pp.kind == "between":
        if pp.ref2 is None:
            p.issues.append(Issue("ambiguous", f"between the {ref.head} and what?"))
        else:
            g2 = np_grounding(g, pp.ref2)
            if g2:
                p.relation_groundings.append(g2)
            ref2 = _noun_phrase(pp.ref2, g2)
    p.relation = Relation(kind=pp.kind, reference=ref, reference2=ref2, words=" ".join(pp.words))  # type: ignore[arg-type]


def _destination(g: Grounder, p: Pieces, dest_pps: list[PP]) -> None:
    if p.action == "give":
        p.destination = Destination(kind="near", reference=None, words="me")
    elif p.action == "place" and dest_pps:
        pp = dest_pps[-1]
        if pp.ref.kind == "speaker":
            p.destination = Destination(kind=pp.kind if pp.kind != "on" else "near", reference=None, words=" ".join(pp.words))  # type: ignore[arg-type]
        elif pp.ref.kind in ("noun", "wildcard"):
            dg = np_grounding(g, pp.ref)
            p.destination_grounding = dg
            ref2 = None
            if pp.kind == "between" and pp.ref2 is not None:
                g2 = np_grounding(g, pp.ref2)
                if g2:
                    p.relation_groundings.append(g2)
                ref2 = _noun_phrase(pp.ref2, g2)
            kind = "near" if pp.kind == "between" and ref2 is None else pp.kind
            p.destination = Destination(kind=kind, reference=_noun_phrase(pp.ref, dg), words=" ".join(pp.words), reference2=ref2)  # type: ignore[arg-type]


def _check_inside(g: Grounder, p: Pieces) -> None:
    """Ask back when the target is found or put *in* an object that holds nothing (``inside_nothing``)."""
    found = inside_nothing(p, g.category_of, lambda words: words.split()[:1] in (["in"], ["inside"], ["into"], ["within"]))
    if found is not None:
        part, where = found
        head, target = part.reference.head, p.target.head
        question = f"did you mean the {target} and the {head}?" if where == "find" else f"where should I put the {target}?"
        p.issues.append(Issue("ambiguous", f"'{part.words}': nothing goes in the {head}; {question}"))
