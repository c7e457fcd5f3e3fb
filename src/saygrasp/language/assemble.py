"""Turning parsed pieces plus their groundings into a ``Command`` with an honest status.

Both parsers (English, Mandarin) end here, so the rules for "ok",
"ambiguous" and "rejected" and their messages are the same in both languages.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field, replace

from saygrasp.language.accounting import ContentWord, unexplained_issue
from saygrasp.core.command import Command, Destination, NounPhrase, Relation, Selector
from saygrasp.core.lexicon import ELLIPTIC_HEADS
from saygrasp.language.grounding import SOLID_CATEGORIES, Grounding
from saygrasp.language.shapes import merge_shapes, shape_adjective

# Heads that stand for a noun said elsewhere ("the apple, not the red one"; "拿苹果，不要红色的那个").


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
    # Objects the target must not be ("not the red one", "除了苹果以外"), with their groundings.
    exclusions: list[NounPhrase] = field(default_factory=list)
    exclusion_groundings: list[Grounding] = field(default_factory=list)
    negated: bool = False  # the command's only verb was negated ("don't pick up the apple")
    # The content words of the part of the text the command was read from (accounting.py).
    content: tuple[ContentWord, ...] = ()


def inside_nothing(p: Pieces, category_of: dict[str, str],
                   is_inside: Callable[[str], bool]) -> tuple[Relation | Destination, str] | None:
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


def noun_phrase(head: str, colours: Iterable[str], sizes: Iterable[str], grounding: Grounding | None, words: str,
                shapes: Iterable[Sequence[str]] = ()) -> NounPhrase:
    """The phrase with its grounding; ``shapes`` are the classes of each shape word said (``shapes.merge_shapes``)."""
    return NounPhrase(
        head=head,
        colours=tuple(dict.fromkeys(colours)),
        sizes=tuple(dict.fromkeys(sizes)),
        object_names=grounding.object_names if grounding and grounding.status == "ok" else (),
        grounding_scores=tuple(round(s, 4) for s in grounding.scores) if grounding and grounding.status == "ok" else (),
        words=words,
        shapes=merge_shapes(shapes),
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


def _inherit(np_: NounPhrase, noun: NounPhrase) -> NounPhrase:
    """An elliptic "one" takes the noun (and its grounding) of ``noun``; its own colours, sizes and shapes
    stay. A shape noun's shape is its noun: "the cylinder, not the blue one" leaves out a blue cylinder."""
    shapes = np_.shapes or (noun.shapes if _shape_noun(noun) else ())
    return replace(np_, head=noun.head, object_names=noun.object_names, grounding_scores=noun.grounding_scores,
                   shapes=shapes)


def _shape_noun(np_: NounPhrase) -> bool:
    """A noun that says only a shape ("the cylinder", "拿起圆柱"), no library object."""
    return bool(np_.shapes) and not np_.object_names and np_.head not in ELLIPTIC_HEADS


def _noun(np_: NounPhrase) -> bool:
    """A real noun an elliptic "one" can stand for: a library object's, or a shape's."""
    return np_.head not in ELLIPTIC_HEADS and (bool(np_.object_names) or _shape_noun(np_))


def resolve_ellipsis(target: NounPhrase | None, exclusions: list[NounPhrase]) -> tuple[NounPhrase | None, list[NounPhrase]]:
    """"the apple, not the red one": the excluded "one" is a red apple; "don't take the red apple,
    take the green one": the target "one" is a green apple. Only an elliptic head inherits, and only
    from a real noun, so "anything but the block" keeps its wildcard target."""
    if target is not None and _noun(target):
        exclusions = [_inherit(e, target) if e.head in ELLIPTIC_HEADS else e for e in exclusions]
    elif target is not None and target.head in ELLIPTIC_HEADS:
        nouns = {(e.head, e.object_names) for e in exclusions if _noun(e)}
        if len(nouns) == 1:
            noun = next(e for e in exclusions if _noun(e))
            target = _inherit(target, noun)
            exclusions = [_inherit(e, noun) if e.head in ELLIPTIC_HEADS else e for e in exclusions]
    return target, exclusions


def _covers(exclusion: NounPhrase, target: NounPhrase) -> bool:
    """Everything the target can mean is excluded: "the red apple, not the apple", "the red cylinder, not
    the cylinder" (a shape said only of what is left out leaves the target's other shapes: "anything
    but the round one")."""
    named = (set(target.object_names) <= set(exclusion.object_names) if target.object_names
             else _shape_noun(target) and _shape_noun(exclusion))
    return (named and set(exclusion.colours) <= set(target.colours) and set(exclusion.sizes) <= set(target.sizes)
            and (not exclusion.shapes or bool(target.shapes) and set(target.shapes) <= set(exclusion.shapes)))


def _said(np_: NounPhrase) -> str:
    shape = shape_adjective(np_.shapes, np_.head)
    return " ".join([*np_.colours, *np_.sizes, *([shape] if shape else []), np_.head]).strip() or np_.words


def _exclusion_issues(p: Pieces, language: str) -> list[Issue]:
    """An exclusion is a constraint on the target, never a target: without a target there is nothing to do."""
    if not p.exclusions:
        return []
    named = " or ".join(_said(e) for e in p.exclusions)
    if p.target is None:
        if p.negated:
            return [Issue("rejected", f"I only act on positive commands; you said what not to take ({named}): "
                                      "say what to pick up instead")]
        return [Issue("ambiguous", f"you said only what not to take ({named}): which object should I pick up?")]
    for e in p.exclusions:
        if _covers(e, p.target):
            return [Issue("ambiguous", f"you asked for the {_said(p.target)} and also not the {_said(e)}: "
                                       "which object do you mean?")]
    return []


def finish(p: Pieces, language: str, text: str) -> Command:
    """Decide the status: the first issue wins, then grounding problems, then the exclusions and
    the content words that the command does not use, else ok."""
    p.target, p.exclusions = resolve_ellipsis(p.target, list(p.exclusions))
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
    for g in p.exclusion_groundings:
        issue = _grounding_issue(g, "an object to leave out")
        if issue:
            issues.append(issue)
    issues += _exclusion_issues(p, language)
    if p.target is None and not issues:
        issues.append(Issue("rejected", "I could not find an object to act on; say e.g. 'pick up the red apple'"))
    # A rejection outranks an ambiguity: asking back cannot fix an unknown word.
    issues.sort(key=lambda i: i.status != "rejected")
    status, message = ("ok", "") if not issues else (issues[0].status, issues[0].message)
    command = Command(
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
        exclusions=tuple(p.exclusions),
        action_said=p.has_verb,
    )
    if status == "ok":
        # Every content word said is used by the command, or the command is asked back (accounting.py).
        issue = unexplained_issue(command, p.content)
        if issue is not None:
            return replace(command, status="ambiguous", message=issue)
    return command
