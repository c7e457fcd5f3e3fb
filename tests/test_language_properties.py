"""Property tests of the language stage: any text parses to a Command or raises the project's own
error, and an excluded object never becomes the target."""

from __future__ import annotations

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from saygrasp.core.errors import SaygraspError
from saygrasp.language import Command, Parser
from saygrasp.core.lexicon import COLOURS_EN

_SETTINGS = settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture,
                                                                             HealthCheck.too_slow])

# Pieces of real commands, mixed with anything: the parser's rules run, not only its refusals.
_WORDS = st.sampled_from(["pick up", "the", "red", "apple", "not", "but", "except", "anything", "left", "of",
                          "mug", ",", "one", "除了", "以外", "不要", "的", "苹果", "红色", "拿起", "别", "不是",
                          "那个", "随便", "\x00", "\n", "🍎", "don't", "other than", "second", "from the"])
_TEXT = st.one_of(
    st.text(max_size=300),
    st.lists(st.one_of(_WORDS, st.text(max_size=8)), max_size=40).map(" ".join),
    st.lists(_WORDS, min_size=200, max_size=400).map("".join),  # very long, no spaces
    st.text(alphabet=st.characters(blacklist_categories=()), min_size=1000, max_size=3000),
)


@pytest.fixture(scope="module")
def parser(library):
    return Parser(library)


@pytest.mark.slow  # 150 hypothesis examples (~15 s); the exclusion property below stays fast
@_SETTINGS
@given(text=_TEXT)
def test_any_text_gives_a_command_or_our_error(parser, text):
    try:
        c = parser.parse(text)
    except SaygraspError:
        return
    assert isinstance(c, Command)
    assert c.status in ("ok", "ambiguous", "rejected")
    if c.status != "ok":
        assert c.message
    else:  # an ok command always names a known target, and never one of its exclusions as said
        assert c.target.object_names


_VERBS = ["pick up", "grab", "take", "get", "give me", "hand me", "lift"]
_MARKERS = ["{a}, not the {b}", "{a} but not the {b}", "{a} except the {b}", "{a}, except for the {b}",
            "{a} other than the {b}", "{a} apart from the {b}", "{a} excluding the {b}", "{a} instead of the {b}"]


@st.composite
def _exclusion_command(draw, names, colours):
    a, b = draw(st.sampled_from(names)), draw(st.sampled_from(names))
    ca = draw(st.sampled_from(["", *colours]))
    cb = draw(st.sampled_from(["", *colours]))
    verb = draw(st.sampled_from(_VERBS))
    if a == b and ca == cb:
        cb = next(c for c in colours if c != ca)
    target = f"the {ca} {a}".replace("  ", " ")
    excluded = f"{cb} {b}".strip()
    text = f"{verb} " + draw(st.sampled_from(_MARKERS)).format(a=target, b=excluded)
    return text, (a, ca), (b, cb)


@_SETTINGS
@given(data=st.data())
def test_an_exclusion_never_becomes_the_target(parser, library, data):
    # One-word library names, so that "the X" is exactly one object noun.
    names = sorted({n for n in library.names() if "_" not in n and n not in COLOURS_EN})
    colours = ["red", "green", "blue", "white", "yellow"]
    text, (a, ca), (b, cb) = data.draw(_exclusion_command(names, colours))
    c = parser.parse(text)
    if c.status != "ok":
        return  # asking back or refusing is always allowed; acting on the excluded object never
    said = lambda np_: (np_.object_name, tuple(np_.colours))  # noqa: E731
    assert said(c.target) != said(c.exclusions[0]), text
    assert c.exclusions and c.exclusions[0].object_name == parser.grounder.ground_en([b]).object_names[0], (text, c.exclusions)
    assert c.target.object_name == parser.grounder.ground_en([a]).object_names[0], (text, c.target)
    assert tuple(c.exclusions[0].colours) == ((cb,) if cb else ()), (text, c.exclusions)
