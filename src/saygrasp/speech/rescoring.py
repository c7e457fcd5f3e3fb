"""Pick, among the transcript and its sound-alike alternatives, the command the audio fits best.

The transcript and every alternative from ``candidates.py`` that parses as a
command with *different* slots are scored by Whisper itself
(``acoustic.score_texts``: teacher-forced log p(text | audio)), after a short
context (``vocabulary.SCORING_EXAMPLES_EN``: two example sentences, which set
Whisper's sentence style and start with "pick up" and "put" alike;
the full vocabulary prompt costs 5x more and pulls every candidate towards
the listed words alike). An alternative replaces the transcript only when it
is more likely by ``SWITCH_MARGIN``: Whisper's greedy decode commits to one
token at a time ("white" before it hears "box"), scoring whole texts does not.
A switch between two words the vocabulary prompt both lists ("bowl" /
"ball") must also hold with the evidence of the prompt the free decode had
(``confirm``, ``acoustic_rescore``): after the example sentences
alone Whisper's general prior decides such close calls, and on the recorded
voice (en-joe) every switch of the dev half was "bowl" -> "ball", wrong, where
the free decode, prompted, had heard "bowl".

Priors use what the library declares. A colour that none of the named
objects comes in ("the blue banana") costs ``COLOUR_PRIOR``. A reading that
names no library object where a noun phrase stands ("grab this foam": refused
as an unknown object) costs ``UNKNOWN_OBJECT_PRIOR``: the user speaks to a
robot whose library lists what it can pick, and Whisper base's language prior
prefers common words ("foam", "line") to the library's ("phone", "lime"); the
free decode had that evidence in its vocabulary prompt, the rescoring context
(the example sentences) has not. The prior is bounded: an object said plainly
that the library lacks stays the refusal it is (``UNKNOWN_OBJECT_PRIOR``).
Both apply to the transcript and the alternatives alike.
"""

from __future__ import annotations

import logging
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

from saygrasp.core.command import Command
from saygrasp.speech.candidates import CandidateGenerator, MandarinCandidateGenerator
from saygrasp.speech.readings import Reading, ReadText
from saygrasp.speech.transcript import MAX_COMPRESSION_RATIO, compression_ratio, words_of
from saygrasp.speech.vocabulary import EXAMPLES_ZH, SCORING_EXAMPLES_EN
from saygrasp.speech.whisper import Encoding

if TYPE_CHECKING:
    from faster_whisper.tokenizer import Tokenizer

    from saygrasp.objects.library import ObjectLibrary

log = logging.getLogger(__name__)

# Words of the transcript whose least sure token (teacher-forced, window cut to the speech, no
# prompt) is below this get sound-alike alternatives. On dev commands the misheard "toy" (for
# "tall") had 0.05, "me" (for "the") 0.05; words after the first few are mostly sure (0.8-1.0:
# "from the left"), the first ones rarely (without context Whisper does not expect "Pick"), so the
# gate mainly saves work on longer commands.
UNSURE_PROB = 0.5
# Languages rescored so. Mandarin was measured and is off: on 40 + 40 commands (clean, white
# 10 dB) it fixed one dev transcript (灰线面 -> 最前面) but on held-out ones broke a right one
# (海绵 -> 后面, an object swapped for a direction) and only changed four wrong ones.
ACOUSTIC_LANGUAGES = ("en",)
# ``score(texts) -> [log p]`` on this audio, one batch.
Scorer = Callable[[list[str]], list[float]]
Generator = CandidateGenerator | MandarinCandidateGenerator

# log-probability (nats) an alternative must gain over the transcript in the cheap
# proposal pass (window cut to the speech), then (VERIFY_MARGIN) on the full window.
SWITCH_MARGIN = 0.5
# ... but a reading refused for an object the library lacks is wrong as it stands: any alternative
# the prior lets win goes to the full window. "Get the blue boat behind the phone." (white noise
# 10 dB, said "book"): "book" was 3.1 nats below on the cut window, 0.1 short of the proposal bar,
# and 2.9 below on the full window, within the prior.
SWITCH_MARGIN_REFUSED = 0.0
VERIFY_MARGIN = 0.0
MAX_VERIFY = 1  # proposals checked on the full window (each ~0.1 s)
# Penalty (nats) for a colour the library says the object does not come in.
COLOUR_PRIOR = 2.0
# Penalty (nats) for a reading refused because a noun phrase names no library object. On en-joe
# dev recordings (full window after the example sentences) the misheard readings were within
# 2.4 ("foam" for "phone") and 7.1 nats ("line" for "lime") of the said command; for objects
# the library lacks, said plainly, the best alternative that parses was 11.2 nats ("a doughnut"
# -> "a giant") to 21 nats below the transcript, and 9.0 nats or more at white noise 10 dB.
UNKNOWN_OBJECT_PRIOR = 3.5


@dataclass(frozen=True)
class Scored:
    text: str
    command: Command
    acoustic: float
    prior: float

    @property
    def total(self) -> float:
        return self.acoustic + self.prior


def colour_prior(command: Command | None, library: ObjectLibrary | None) -> float:
    """0, or ``-COLOUR_PRIOR`` per noun phrase whose colours no named object has."""
    if library is None or command is None:
        return 0.0
    phrases = [command.target]
    if command.relation is not None:
        phrases.append(command.relation.reference)
    penalty = 0.0
    for np_ in phrases:
        if not np_.colours or not np_.object_names:
            continue
        declared = set()
        for name in np_.object_names:
            if name in library:
                declared |= set(library.get(name).colours)
        if declared and not set(np_.colours) & declared:
            penalty -= COLOUR_PRIOR
    return penalty


def unknown_object_prior(command: Command | None) -> float:
    """0, or ``-UNKNOWN_OBJECT_PRIOR`` when the command is refused for an object the library lacks
    (a noun phrase with a head word but no library object)."""
    if command is None or command.status != "rejected":
        return 0.0
    unknown = any(np_.head.strip() and not np_.object_names for np_ in command.noun_phrases())
    return -UNKNOWN_OBJECT_PRIOR if unknown else 0.0


def prior(command: Command | None, library: ObjectLibrary | None) -> float:
    """Log-prior (nats, <= 0) of a reading from what the library declares (``colour_prior``,
    ``unknown_object_prior``)."""
    return colour_prior(command, library) + unknown_object_prior(command)


def slot_key(command: Command | None) -> tuple:
    """What a command asks for; alternatives with the same key need no scoring."""
    if command is None:
        return ("none",)
    t, rel, sel, dest = command.target, command.relation, command.selector, command.destination
    return (
        command.status, command.action, t.object_names, tuple(sorted(t.colours)), tuple(sorted(t.sizes)),
        (rel.kind, rel.reference.object_names, rel.reference2.object_names if rel.reference2 else None) if rel else None,
        (sel.kind, sel.index, sel.direction, sel.superlative) if sel else None,
        (dest.kind, dest.reference.object_names if dest.reference else None) if dest else None,
        # "the apple, not the red one" and "the apple, the red one" have the same target noun: the
        # exclusions are what tells them apart (the first must never be taken for the second).
        tuple(sorted((e.object_names, tuple(sorted(e.colours)), tuple(sorted(e.sizes))) for e in command.exclusions)),
    )


def choose(original: str, original_command: Command | None, candidates: Sequence[str], score: Scorer,
           parse: Callable[[str], Command], library: ObjectLibrary | None, verify: Scorer | None = None,
           confirm: Callable[[str, str, float], bool] | None = None) -> Scored | None:
    """The alternative to use instead of ``original``, or None.

    ``score(texts) -> [log p]``: the cheap acoustic scorer for this audio (all
    texts, one batch); ``verify(texts) -> [log p]``: the exact one, run only on
    the transcript and a proposal (None: ``score`` decides alone);
    ``confirm(original, text, margin) -> bool``: a last say on a switch
    ``verify`` accepted by ``margin`` nats (None: no such check);
    ``parse(text) -> Command``. Only texts that could still win are parsed,
    likeliest first (a parse that needs the embedding costs 10-80 ms).
    """
    if not candidates:
        return None
    acoustic = score([original, *candidates])
    prior0 = prior(original_command, library)
    base = Scored(original, original_command, acoustic[0], prior0)
    base_key = slot_key(original_command)
    ranked = sorted(zip(candidates, acoustic[1:]), key=lambda x: -x[1])
    checks = 0
    margin = SWITCH_MARGIN_REFUSED if unknown_object_prior(original_command) < 0 else SWITCH_MARGIN
    for text, a in ranked:
        if a < base.total + margin or checks >= MAX_VERIFY:  # the prior only lowers a total
            break
        command = parse(text)
        if command.status != "ok":
            continue
        cand = Scored(text, command, a, prior(command, library))
        if cand.total < base.total + margin:
            continue
        if slot_key(command) == base_key:
            return None  # the likeliest reading asks for the same thing
        if verify is None:
            return cand
        checks += 1
        exact = verify([original, text])
        log.debug("rescoring: %r %.2f vs %r %.2f (full window)", text, exact[1], original, exact[0])
        if exact[1] + cand.prior >= exact[0] + prior0 + VERIFY_MARGIN:
            if confirm is not None and not confirm(original, text, exact[1] + cand.prior - exact[0] - prior0):
                return None
            return Scored(text, command, exact[1], cand.prior)
    return None


def acoustic_rescore(reading: Reading, encoding: Encoding, prompt_text: str | None,
                     generator: Callable[[str], Generator], known_en: Callable[[str], bool], read_text: ReadText,
                     library: ObjectLibrary) -> Reading:
    """Sound-alike alternatives of the transcript that parse as other commands, scored by
    Whisper on this audio; the likeliest replaces the transcript (``choose``). A swap between
    two words the decode's prompt (``prompt_text``) both lists must also hold after that prompt.
    ``generator(language)``: the library's candidate generator; ``known_en``: the parsers know the
    word; ``read_text(text, language)``: the parse."""
    if (reading.language not in ACOUSTIC_LANGUAGES or not reading.text
            or compression_ratio(reading.text) > MAX_COMPRESSION_RATIO):
        return reading
    language = reading.language
    tokenizer = encoding.tokenizer(language)
    prefix = tokenizer.encode(" " + (EXAMPLES_ZH if language == "zh" else SCORING_EXAMPLES_EN))
    # The transcript's own tokens first: only words Whisper was unsure of get alternatives
    # (a sure, clean command costs this one pass and nothing more). The cheap passes go
    # without the prefix (it doubles each text's length); the full-window check has it.
    # A reading refused for an object the library lacks gets alternatives for every word:
    # Whisper can be fairly sure of a wrong common word ("foam" for "phone": 0.57).
    own = encoding.score(tokenizer, [reading.text])[0]
    refused_object = unknown_object_prior(reading.command) < 0
    candidates = generator(language).candidates(
        reading.text, None if refused_object else lambda start, end: own.min_prob(start, end) < UNSURE_PROB)
    if refused_object:
        # ... and only readings in the command vocabulary may replace it: "T-boss" (for "teapot",
        # white noise 10 dB) must not become "T-box", which grounds to a box through its last word.
        candidates = [c for c in candidates if all(known_en(w) for w in words_of(c))]
    if not candidates:
        return reading

    def score(texts: list[str]) -> list[float]:  # window cut to the speech: cheap, proposes
        rest = [s.logprob for s in encoding.score(tokenizer, texts[1:])]
        return [own.logprob, *rest]  # texts[0] is the transcript, scored above

    def verify(texts: list[str]) -> list[float]:  # the whole 30 s window, as Whisper decodes: decides
        return [s.logprob for s in encoding.score(tokenizer, texts, prefix, None)]

    def confirm(original: str, text: str, margin: float) -> bool:
        ok, after_prompt = wins_after_prompt(encoding, tokenizer, original, text, prompt_text)
        if after_prompt is not None:
            log.info("acoustic rescoring: %r vs %r: %+.2f after the examples, %+.2f after the prompt",
                     text, original, margin, after_prompt)
        return ok

    best = choose(reading.text, reading.command, candidates, score,
                  lambda text: read_text(text, language), library, verify, confirm)
    if best is None:
        return reading
    log.info("acoustic rescoring: %r fits the audio better than %r", best.text, reading.text)
    changes = reading.corrections + ((reading.text, best.text),)
    return Reading(reading.language, best.text, reading.raw_text, reading.segments, reading.confidence,
                   changes, best.command.status, best.command)


def wins_after_prompt(encoding: Encoding, tokenizer: Tokenizer, original: str, text: str,
                      prompt_text: str | None) -> tuple[bool, float | None]:
    """Whether a switch from ``original`` to ``text`` stands; (ok, log p margin after the prompt,
    or None where it was not scored).

    A swap between words the prompt both lists ("bowl" / "ball") is also scored after that prompt
    (as the free decode read it; faster-whisper keeps its last max_length / 2 - 1 tokens) and must
    win there too: the free decode chose between two of its listed words with that evidence. After
    the examples alone Whisper's prior decides: on en-joe dev recordings "ball" beat "bowl" by 0.36
    and 0.28 (both said "bowl"), after the prompt it lost by 0.55 and 0.71; espeak's "ball" beat
    "bowl" by 2.22, lost by 0.29. Requiring only the sum of the two margins to favour the swap let
    "behind the ball" replace the decode's right "behind the bowl" at white noise 10 dB (+2.06 after
    the examples, -0.48 after the prompt). The vocabulary-only decode's replacements, scored after
    the examples, get the same check ("Lift the ball." for a right "Lift the bowl."). A word the
    prompt lists is favoured by it ("toy" for "tall": -2.45 after the prompt), so where only one
    side is listed the examples decide alone. Costs a full-window pass with 161 prompt tokens
    (~0.1-0.3 s), rarely."""
    swapped = set(words_of(original)) ^ set(words_of(text))
    if not swapped or not swapped <= set(words_of(prompt_text or "")):
        return True, None
    prompt = tokenizer.encode(" " + prompt_text.strip())[-(encoding.model.max_length // 2 - 1):]
    a, b = (s.logprob for s in encoding.score(tokenizer, [original, text], prompt, None))
    return b - a >= 0, b - a
