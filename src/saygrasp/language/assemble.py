"""Turning parsed pieces plus their groundings into a ``Command`` with an honest status.

Both parsers (English, Mandarin) end here, so the rules for "ok",
"ambiguous" and "rejected" and their messages are the same in both languages.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from saygrasp.language.command import Command, Destination, NounPhrase, Relation, Selector
from saygrasp.language.grounding import SOLID_CATEGORIES, Grounding


@dataclass
class Issue:
    """A reason the command cannot be executed as understood."""

    status: str  # "ambiguous" | "rejected"
    message: str


@dataclass
class Pieces:
    """What a parser understood, before deciding the status."""

    action: str = "pick"
    target: NounPhrase | None = None
    target_grounding: Grounding | None = None
    relation: Relation | None = None
    relation_groundings: list[Grounding] = field(default_factory=list)
    selector: Selector | None = None
    destination: Destination | None = None
    destination_grounding: Grounding | None = None
    issues: list[Issue] = field(default_factory=list)
    keywords: tuple[str, ...] = ()
    has_verb: bool = False  # an action word was said (for choosing among rambling clauses)


def inside_nothing(p: Pieces, category_of: dict[str, str], is_inside) -> tuple[Relation | Destination, str] | None:
    """(the part, "find" | "put") when the command finds or puts its target *in* an object whose
    library category holds nothing (``grounding.SOLID_CATEGORIES``): "pick up the banana in the
    apple" is Whisper's "in" for "and", "place the ball in the big ball" a slip. ``is_inside(words)``
    says whether a part's words mean "in" (they are read as kind "on")."""
    if p.issues or p.target is None:
        return None
    for part, where in ((p.relation, "find"), (p.destination, "put")):
        if (part is not None and part.kind == "on" and part.reference is not None and part.reference.object_names
                and is_inside(part.words)
                and all(category_of.get(name, "") in SOLID_CATEGORIES for name in part.reference.object_names)):
            return part, where
    return None


def noun_phrase(head: str, colours, sizes, grounding: Grounding | None, words: str) -> NounPhrase:
    return NounPhrase(
        head=head,
        colours=tuple(dict.fromkeys(colours)),
        sizes=tuple(dict.fromkeys(sizes)),
        object_names=grounding.object_names if grounding and grounding.status == "ok" else (),
        grounding_scores=tuple(round(s, 4) for s in grounding.scores) if grounding and grounding.status == "ok" else (),
        words=words,
    )


def _grounding_issue(g: Grounding, role: str) -> Issue | None:
    if g.status == "unknown":
        closest = ", ".join(c.replace("_", " ") for c in g.closest)
        extra = "" if role == "target" else f" ({role})"
        return Issue("rejected", f"I don't know '{g.phrase}'{extra}; closest: {closest}")
    if g.status == "ambiguous":
        a, b = (c.replace("_", " ") for c in g.closest[:2])
        return Issue("ambiguous", f"'{g.phrase}' could be the {a} or the {b}: which one do you mean?")
    return None


def finish(p: Pieces, language: str, text: str) -> Command:
    """Decide the status: the first issue wins, then grounding problems, else ok."""
    issues = list(p.issues)
    if p.target_grounding is not None:
        issue = _grounding_issue(p.target_grounding, "target")
        if issue:
            issues.append(issue)
    for g in p.relation_groundings:
        issue = _grounding_issue(g, "the reference object")
        if issue:
            issues.append(issue)
    if p.destination_grounding is not None:
        issue = _grounding_issue(p.destination_grounding, "the destination")
        if issue:
            issues.append(issue)
    if p.target is None and not issues:
        issues.append(Issue("rejected", "I could not find an object to act on; say e.g. 'pick up the red apple'"))
    # A rejection outranks an ambiguity: asking back cannot fix an unknown word.
    issues.sort(key=lambda i: i.status != "rejected")
    status, message = ("ok", "") if not issues else (issues[0].status, issues[0].message)
    return Command(
        action=p.action,  # type: ignore[arg-type]
        target=p.target or NounPhrase(head=""),
        relation=p.relation,
        selector=p.selector,
        destination=p.destination,
        language=language,  # type: ignore[arg-type]
        text=text,
        status=status,  # type: ignore[arg-type]
        message=message,
        keywords=p.keywords,
    )
