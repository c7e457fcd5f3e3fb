"""English command parser: a small hand-written grammar over word tokens.

    command   := filler* verb-phrase ("and" ["then"] verb-phrase)*
    verb-phrase := ACTION noun-phrase post-modifier*
    noun-phrase := det* (ordinal | superlative | colour | size | shape)* noun+ | pronoun | "me"
    post-modifier := relation noun-phrase ["and" noun-phrase] | "from the left" | "closest to me" | ...

Several clauses (commas, "but", ...) make a rambling command: every clause is
parsed, and the one to act on is chosen with TextRank keywords, preferring a
clause with an action verb and a known object (the second paper's fallback).

The parts, lowest first: ``tokens_en`` (normalisation, tokens, clauses, fillers), ``phrases_en``
(noun phrases and verbs), ``modifiers_en`` (relations, destinations, sides and superlatives after
the noun), ``exclusions_en`` (what not to take, and the content words), ``clauses_en`` (one clause
and the clause list), ``command_en`` (a clause to a ``Command``). This module runs them in order.
"""

from __future__ import annotations

from dataclasses import replace

from saygrasp.core.command import Command
from saygrasp.language.assemble import Issue, Pieces, finish
from saygrasp.language.clauses_en import (
    apply_corrections,
    choose,
    dangling_side,
    describing_fragment,
    merge_clauses,
    parse_clause,
    rejoin_fragments,
)
from saygrasp.language.command_en import to_command
from saygrasp.language.exclusions_en import cut_exclusions
from saygrasp.language.grounding import Grounder
from saygrasp.language.phrases_en import Clause, PhraseReader
from saygrasp.language.tokens_en import split_clauses, strip_fillers, tokenize


class EnglishParser:
    def __init__(self, grounder: Grounder) -> None:
        self.g = grounder
        self.reader = PhraseReader(grounder)

    def parse(self, text: str) -> Command:
        # Exclusions first: left in, "not the red one" is a clause the chooser may act on.
        cut = cut_exclusions(self.reader, tokenize(text))
        tokens = cut.tokens
        clauses = [strip_fillers(c) for c in split_clauses(tokens)]
        clauses = [c for c in clauses if c]
        if not clauses and cut.spans:
            return to_command(self.reader, Clause(), text, (), cut.spans, cut.negated_action)
        if not clauses:
            return finish(Pieces(issues=[Issue("rejected", "the command is empty; say e.g. 'pick up the red apple'")]), "en", text)
        clauses = apply_corrections(clauses) or clauses
        clauses = rejoin_fragments(self.reader, clauses)
        parsed = [parse_clause(self.reader, c) for c in clauses]
        parsed = merge_clauses(parsed)
        keywords: tuple[str, ...] = ()
        if len(parsed) == 1:
            chosen = parsed[0]
        else:
            chosen, keywords = choose(self.g, clauses, parsed)
        command = to_command(self.reader, chosen, text, keywords, cut.spans, cut.negated_action)
        return self._ask_about_the_rest(command, parsed, chosen, clauses, cut.dangling)

    def _ask_about_the_rest(self, command: Command, parsed: list[Clause], chosen: Clause, clauses: list[list[str]],
                            dangling_marker: str) -> Command:
        """An ok command becomes a question when words outside the chosen clause may change it: a
        fragment describing an object, an exclusion marker with nothing after it, a bare side."""
        fragment = describing_fragment(parsed, chosen, self.reader.object_words)
        if fragment is not None and command.status == "ok":
            return replace(command, status="ambiguous",
                           message=f"I could not use '{fragment}' with '{' '.join(chosen.tokens)}': which one do you mean?")
        if dangling_marker and command.status == "ok":
            return replace(command, status="ambiguous", message=f"'{dangling_marker}' what? Say what to leave out, "
                                                                "e.g. 'anything but the block'")
        dangling = dangling_side(clauses)
        # A bare relation ("to the left, on the mug") has no object of its own: the same question.
        fragment = chosen.target is None and chosen.action is None and not chosen.unknown_verb and not chosen.statement
        if dangling is not None and (command.status == "ok" or fragment):
            side, piece, ref = dangling
            return replace(command, status="ambiguous",
                           message=f"do you mean {side} of {ref}, or {piece}?")
        return command
