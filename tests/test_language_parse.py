"""Language stage: corpus slot accuracy (must be 100 %), grounding, rejections, language detection."""

from __future__ import annotations

import time
from pathlib import Path

import pytest

from saygrasp.core.text import words_en
from saygrasp.eval.slots import load_corpus, slot_mismatches, slots_match
from saygrasp.language import Parser, detect_language, parse
from saygrasp.language.grounding import ACCEPT_SCORE
from saygrasp.language.tokens_en import tokenize
from saygrasp.objects.library import ObjectLibrary

DATA = Path(__file__).parent / "data"


@pytest.fixture(scope="module")
def library():
    return ObjectLibrary.builtin()


@pytest.fixture(scope="module")
def parser(library):
    # One parser per module: the embedding model and the library index load once.
    return Parser(library)


@pytest.mark.parametrize("name,minimum", [("commands_en.yaml", 200), ("commands_zh.yaml", 80)])
def test_corpus_slot_accuracy_is_100_percent(parser, name, minimum):
    entries = load_corpus(DATA / name)
    assert len(entries) >= minimum
    not_ok = [e for e in entries if e.get("status", "ok") != "ok"]
    assert len(not_ok) >= (20 if minimum == 200 else 10)
    failures = []
    t0 = time.perf_counter()
    for e in entries:
        command = parser.parse(e["text"], e["language"] if e["text"].strip() else None)
        bad = slot_mismatches(e, command)
        if bad:
            failures.append(f"{e['text']!r}: {bad}")
    per_command_ms = 1000 * (time.perf_counter() - t0) / len(entries)
    assert not failures, f"{len(failures)}/{len(entries)} wrong:\n" + "\n".join(failures)
    assert per_command_ms < 200, per_command_ms


def test_slot_checker_can_fail(parser):
    command = parser.parse("pick up the red apple left of the mug")
    assert slots_match({"target": "apple", "colours": ["red"], "relation": "left_of mug"}, command)
    assert not slots_match({"target": "banana", "colours": ["red"], "relation": "left_of mug"}, command)
    assert not slots_match({"target": "apple", "colours": ["green"], "relation": "left_of mug"}, command)
    assert not slots_match({"target": "apple", "colours": ["red"], "relation": "right_of mug"}, command)
    assert not slots_match({"target": "apple", "colours": ["red"]}, command)  # relation missing from expectation
    assert not slots_match({"target": "apple", "colours": ["red"], "relation": "left_of mug", "status": "rejected"}, command)


def test_english_and_mandarin_give_the_same_command(parser):
    pairs = [
        ("give me a red apple", "给我一个红色的苹果"),
        ("put the red apple on the table in front of me", "把桌子上的那个红色的苹果放在我的前面"),
        ("pick up the second cup from the left", "拿起左边第二个杯子"),
        ("pick up the leftmost apple", "拿起最左边的苹果"),
        ("pick up the cup between the mug and the bowl", "拿起马克杯和碗中间的杯子"),
        ("put the banana next to the mug", "把香蕉放在马克杯旁边"),
    ]

    def key(c):
        d = c.destination
        return (c.status, c.action, c.target.object_name, c.target.colours,
                (c.relation.kind, c.relation.reference.object_name,
                 c.relation.reference2.object_name if c.relation.reference2 else None) if c.relation else None,
                (c.selector.kind, c.selector.index, c.selector.direction, c.selector.superlative) if c.selector else None,
                (d.kind, d.reference.object_name if d.reference else None) if d else None)

    for en, zh in pairs:
        a, b = parser.parse(en), parser.parse(zh)
        assert (a.language, b.language) == ("en", "zh")
        assert key(a) == key(b), (en, zh, key(a), key(b))


def test_dry_erase_pen_grounds_to_marker_by_embedding(parser, library):
    entry = next(e for e in library if e.name == "marker")
    assert "dry erase pen" not in [s.lower() for s in entry.synonyms_en], "must not be a plain synonym lookup"
    g = parser.grounder.ground_en(["dry", "erase", "pen"])
    assert g.status == "ok" and g.object_names[0] == "marker" and g.method == "embedding"
    assert ACCEPT_SCORE <= g.scores[0] <= 1.0
    c = parser.parse("pick up the dry erase pen")
    assert c.status == "ok" and c.target.object_name == "marker"
    assert 0.0 <= c.target.grounding_scores[0] < 1.0  # s_sem from the embedding, not an exact match


def test_exact_synonym_scores_one_and_head_noun_compounds(parser):
    assert parser.grounder.ground_en(["mug"]).scores == (1.0,)
    g = parser.grounder.ground_en(["salad", "bowl"])
    assert g.object_names == ("bowl",) and 0 < g.scores[0] < 1
    box = parser.grounder.ground_en(["box"])
    assert set(box.object_names) == {"cereal_box", "wide_box"}


@pytest.mark.parametrize("noun", ["teapot", "giraffe", "kettle", "laptop", "hammer"])
def test_unknown_noun_is_rejected_with_closest_names(parser, library, noun):
    c = parser.parse(f"pick up the {noun}")
    assert c.status == "rejected"
    assert c.message.startswith(f"I don't know '{noun}'; closest: ")
    closest = c.message.split("closest: ")[1].split(", ")
    assert len(closest) == 3
    assert all(name.replace(" ", "_") in library.names() for name in closest)
    assert c.target.object_names == ()


def test_unknown_mandarin_noun_is_rejected(parser):
    c = parser.parse("给我一个茶壶")
    assert c.status == "rejected" and "茶壶" in c.message and "closest" in c.message


@pytest.mark.parametrize("text,why", [
    ("", "empty"), ("   \n", "empty"), ("?!", "no words"), ("prends la pomme rouge s'il te plaît", "French"),
    ("gib mir bitte die rote Tasse", "German"), ("возьми яблоко", "Russian"), ("hello there", ""),
    ("pick up", "object"), ("the table", "table"),
])
def test_bad_text_is_rejected_not_raised(parser, text, why):
    c = parser.parse(text)
    assert c.status == "rejected"
    assert why.lower() in c.message.lower()


def test_ambiguous_is_a_question(parser):
    for text in ("pick up the apple or the banana", "拿起苹果或者香蕉", "pick up the second cup", "put it on the plate"):
        c = parser.parse(text)
        assert c.status == "ambiguous", text
        assert c.message.endswith("?"), c.message


def test_side_without_of_before_a_relation_piece_is_ambiguous(parser):
    # "to the left, on the mug": left of the mug (the "of" lost to a pause) or on the mug?
    for text in ("to the left, on the mug", "pick up the apple to the left, on the mug",
                 "grab the cup on the right, of the plate"):
        c = parser.parse(text)
        assert c.status == "ambiguous", (text, c)
        assert "mug" in c.message or "plate" in c.message
        assert c.message.endswith("?")
    # Said in one piece, or a side alone, it is clear.
    c = parser.parse("pick up the apple to the left of the mug")
    assert c.status == "ok" and c.relation.kind == "left_of" and c.relation.reference.object_name == "mug"
    c = parser.parse("pick up the cup on the left")
    assert c.status == "ok" and c.selector.superlative == "leftmost"


def test_comma_before_a_second_object_still_asks_which(parser):
    # Whisper punctuates pauses: "Pick up the apple, and banana." is still two objects.
    for text in ("Pick up the apple, and banana.", "pick up the cup, or the mug"):
        assert parser.parse(text).status == "ambiguous", text
    c = parser.parse("pick up the cup, and put it on the plate")
    assert c.status == "ok" and c.action == "place" and c.destination.reference.object_name == "plate"


def test_unknown_compound_is_not_grounded_by_a_shared_modifier(parser):
    g = parser.grounder
    # The embedding alone would accept these ("tea pot" ~ "tea mug", "tennis racket" ~ "tennis ball").
    for words, name in ((["tea", "pot"], "mug"), (["tennis", "racket"], "ball")):
        assert g.embedding_scores(" ".join(words))[g.names.index(name)] >= ACCEPT_SCORE
        got = g.ground_en(words)
        assert got.status == "unknown" and got.object_names == () and name in got.closest, (words, got)
    # A shared word that is a name by itself, or a head that grounds alone, still grounds.
    assert g.ground_en(["cereal", "packet"]).object_names[0] == "cereal_box"
    assert g.ground_en(["cell", "telephone"]).object_names[0] == "phone"
    for noun in ("tea pot", "coffee pot", "frying pan", "tennis racket"):
        c = parser.parse(f"pick up the {noun}")
        assert c.status == "rejected" and c.message.startswith(f"I don't know '{noun}'; closest: "), c


@pytest.mark.parametrize("text,verb,ours", [
    ("Close it on the plate.", "close", "Put it on the plate."), ("close the mug", "close", "grab the mug"),
    ("please drink the soda bottle", "drink", "please take the soda bottle"), ("wash it", "wash", "lift it"),
    ("turn over the mug on the plate", "turn over", "pick up the mug on the plate"),
    ("throw me the ball", "throw", "toss me the ball")])
def test_a_verb_that_is_no_action_is_rejected_not_picked(parser, text, verb, ours):
    c = parser.parse(text)
    assert c.status == "rejected" and c.message.startswith(f"'{verb}' is not something I can do"), c
    assert c.target.object_names == () and c.relation is None and c.destination is None, c
    # The same words with one of our verbs are a command (a question when the object is only "it").
    assert parser.parse(ours).status == ("ambiguous" if " it" in f" {ours}" else "ok"), ours


def test_a_bare_relation_is_no_target(parser):
    for text in ("on the plate", "next to the mug", "to the left of the bowl"):
        c = parser.parse(text)
        assert c.status == "rejected" and c.target.object_names == () and "object" in c.message, c
        assert c.relation is not None


def test_comma_before_for_me_is_the_same_command(parser):
    def key(c):
        d = c.destination
        return (c.status, c.action, c.target.object_names, c.target.colours,
                (c.relation.kind, c.relation.reference.object_name) if c.relation else None,
                (d.kind, d.reference.object_name if d.reference else None) if d else None, c.selector)

    gives = 0
    for verb in ("get", "grab", "fetch", "bring", "pick up", "hand me", "could you get"):
        for obj in ("the red mug", "the apple left of the mug", "the biggest ball"):
            for plain, comma in (("for me", ", for me."), ("for me please", ", for me, please"), ("to me", ", to me")):
                a, b = parser.parse(f"{verb} {obj} {plain}"), parser.parse(f"{verb} {obj}{comma}")
                assert key(a) == key(b), (verb, obj, comma, key(a), key(b))
                gives += a.action == "give"
    assert gives >= 50  # mostly gives: the check compares real commands


def test_comma_before_a_relative_clause_keeps_the_relation(parser):
    # Whisper writes "Pick up the apple, which is on the plate.": the clause still says where the apple is.
    for comma, relation in (("Pick up the apple, which is on the plate.", ("on", "plate")),
                            ("Take the banana, that's closest to the bowl.", ("near", "bowl")),
                            ("Pick up the green bottle, which is behind the can.", ("behind", "can"))):
        c = parser.parse(comma)
        assert c.status == "ok" and c.relation is not None, (comma, c)
        assert (c.relation.kind, c.relation.reference.object_name) == relation, comma
    c = parser.parse("Grab the ball, that is the farthest from me.")
    assert c.status == "ok" and c.selector.superlative == "farthest", c


def test_comma_between_a_colour_and_its_noun_keeps_the_colour(parser):
    # Whisper writes "Grab the orange, orange." for "grab the orange orange".
    for heard, colour, name in (("Grab the orange, orange.", "orange", "orange"), ("grab the red, apple", "red", "apple")):
        c = parser.parse(heard)
        assert c.status == "ok" and c.target.object_name == name and c.target.colours == (colour,), (heard, c.target)
    # A lone word that is no noun of that colour stays its own piece.
    c = parser.parse("pick up the orange, please")
    assert c.status == "ok" and c.target.object_name == "orange" and not c.target.colours, c.target


def test_slot_checker_takes_the_first_from_a_side_as_that_sides_superlative(parser):
    # Perception ranks an ordinal by its direction's superlative: the first from the right is the rightmost.
    rightmost = parser.parse("pick up the rightmost apple")
    assert slots_match({"target": "apple", "selector": "ordinal 1 right"}, rightmost)
    assert slots_match({"target": "apple", "selector": "superlative rightmost"}, parser.parse("pick up the first apple from the right"))
    assert not slots_match({"target": "apple", "selector": "ordinal 1 left"}, rightmost)
    assert not slots_match({"target": "apple", "selector": "ordinal 2 right"}, rightmost)
    assert not slots_match({"target": "apple", "selector": "ordinal 2 right"}, parser.parse("pick up the second apple from the left"))


def test_put_it_on_a_pronoun_is_asked_about(parser):
    # "on it" used to be dropped, and "put the apple on it" was run as a place without a destination.
    for text in ("put the apple on it", "put the apple in it"):
        c = parser.parse(text)
        assert c.status == "ambiguous" and "'it'" in c.message, (text, c)
    # The bowl's own "it" is not asked about; the apple it holds is (no relation says "contains"),
    # since every content word is used or asked back.
    c = parser.parse("pick up the bowl that has the apple in it")
    assert c.status == "ambiguous" and "'apple'" in c.message and "'it'" not in c.message, c


def test_wanting_to_do_an_action_is_a_request(parser):
    for text, action in (("I would like to hold the cup", "give"), ("I want to pick up the cup", "give"),
                         ("i need to get the cup", "give"), ("I would like to put the cup on the plate", "place")):
        c = parser.parse(text)
        assert c.status == "ok" and c.action == action and c.target.object_names[0] == "cup", (text, c)


def test_in_an_object_that_holds_nothing_is_asked_about(parser):
    # Whisper writes "in" for "and" ("pick up the banana in the apple"), "ball" for "bowl".
    c = parser.parse("Pick up the banana in the apple.")
    assert c.status == "ambiguous" and "banana and the apple" in c.message, c
    c = parser.parse("place the little ball in the big ball")
    assert c.status == "ambiguous" and "where should I put the ball" in c.message, c
    for text in ("pick up the apple in the bowl", "put the pen in the can", "put the spoon inside the cup",
                 "pick up the orange in front of the apple", "put the apple on the book"):
        assert parser.parse(text).status == "ok", text


def test_a_shade_word_before_a_colour_is_part_of_the_colour(parser):
    # Whisper writes "lemon-yellow" without its hyphen: the sponge is yellow, no lemon is meant.
    for heard, name, colour in (("Pick up the lemon yellow sponge.", "sponge", "yellow"),
                                ("grab the sky blue mug", "mug", "blue"), ("pick up the lime green block", "toy_block", "green")):
        c = parser.parse(heard)
        assert c.status == "ok" and c.target.object_name == name and c.target.colours == (colour,), (heard, c.target)
    # A shade noun that is the object stays it.
    c = parser.parse("pick up the lemon next to the yellow sponge")
    assert c.target.object_name == "lemon" and c.relation.reference.object_name == "sponge"
    assert parser.parse("give me the lemon, yellow").target.object_name == "lemon"


def test_further_towards_a_side_is_the_farthest_that_way(parser):
    # "furthest" heard as "further": with nothing to compare to, the same superlative.
    for heard, superlative in (("Take the cup further to the left.", "leftmost"), ("take the cup furthest to the left", "leftmost"),
                               ("grab the mug farther right", "rightmost"), ("give me the cup further from me", "farthest")):
        c = parser.parse(heard)
        assert c.status == "ok" and c.selector.superlative == superlative, (heard, c)
        assert c.target.object_names[0] in ("cup", "mug"), (heard, c.target)


def test_a_relation_whose_object_cannot_be_read_is_asked_about(parser):
    # Whisper writes "next to the both" for "next to the book": the relation must not be dropped.
    for heard, words in (("I need the scissors next to the both.", "next to the both"), ("Lay the scissors on the both.", "on the both")):
        c = parser.parse(heard)
        assert c.status == "ambiguous" and words in c.message, (heard, c)
    for text in ("grab the cup next to the big one", "put the apple on the plate"):
        assert parser.parse(text).status == "ok", text


def test_front_of_without_in_is_in_front_of(parser):
    # "in" heard as "and" / "an": "front of" has no other reading.
    for heard in ("Put the red apple on the table and front of me.", "put the red apple an front of me"):
        c = parser.parse(heard)
        assert c.status == "ok" and c.action == "place" and c.target.object_name == "apple", (heard, c)
        assert c.destination.kind == "in_front_of" and c.destination.reference is None, (heard, c.destination)
    c = parser.parse("pick up the cup and front of the bowl")
    assert c.relation.kind == "in_front_of" and c.relation.reference.object_name == "bowl"
    assert parser.parse("pick up the front one").selector.superlative == "frontmost"  # "front" alone is unchanged


def test_a_pronoun_as_the_reference_is_asked_about(parser):
    # Alone, "it" names no object: the relation was dropped and the cup picked ("... left of it, elephant").
    for text in ("pick up the cup next to it", "Pick up the cup left of it, elephant.", "put the mug in front of it"):
        c = parser.parse(text)
        assert c.status == "ambiguous" and "'it'" in c.message, (text, c)
    c = parser.parse("pick up the cup, then put it next to the bottle")  # "it" is the cup: a command
    assert c.status == "ok" and c.destination.reference.object_name == "bottle"


def test_want_to_before_a_noun_phrase_is_want_a(parser):
    # "I want to red apple": no verb follows the "to", so it stands for "a".
    for heard in ("I want to red apple.", "so I want to apple to quench my thirst", "I need to big cup"):
        c = parser.parse(heard)
        assert c.status == "ok" and c.action == "give" and c.target.object_names, (heard, c)
    assert parser.parse("I want to red apple").target.colours == ("red",)
    assert parser.parse("i would like to have the lemon").target.object_name == "lemon"  # the verb is still read


def test_rambling_uses_textrank_keywords(parser):
    c = parser.parse("今天的天气很好但是有一点热所以我想要一个红色的苹果解渴")
    assert c.status == "ok" and c.target.object_name == "apple" and c.target.colours == ("red",)
    assert "苹果" in c.keywords[:3]
    c = parser.parse("I love bananas, the table is big, the weather is nice, give me some encouragement, "
                     "put the red banana on the table in front of me")
    assert c.target.object_name == "banana" and c.destination.kind == "in_front_of" and c.destination.reference is None
    assert "banana" in c.keywords


def test_tokens_expand_contractions_and_split_clitics():
    # One word pattern for every stage (core.text); the parser expands contractions, splits what is
    # left at the apostrophe, keeps clause punctuation and ordinals, and maps gerunds to their verb.
    assert words_en("Don't take the mug's 2nd lid!") == ["don't", "take", "the", "mug's", "2nd", "lid"]
    assert words_en("Stop, now.", punctuation=True) == ["stop", ",", "now", "."]
    assert tokenize("I'd like picking the lemon-yellow mug's lid, the 2nd one!") == [
        "i", "would", "like", "pick", "the", "yellow", "mug", "s", "lid", ",", "the", "2nd", "one", "!"]
    assert tokenize("the left most cup shouldn't") == ["the", "leftmost", "cup", "shouldn", "t"]


def test_detect_language():
    assert detect_language("pick up the apple")[0] == "en"
    assert detect_language("拿起苹果")[0] == "zh"
    assert detect_language("nimm den Apfel bitte") == (None, "German")
    assert detect_language("りんご")[0] is None


def test_module_parse_function_caches_parser(library):
    a = parse("pick up the mug", library)
    b = parse("拿起马克杯", library)
    assert a.target.object_name == b.target.object_name == "mug"
    c = parse("pick up the mug", library, language="fr")
    assert c.status == "rejected" and "not supported" in c.message


def test_random_text_never_raises(parser):
    rng = __import__("numpy").random.default_rng(7)
    words = ("pick up the red apple left of mug between and or cup second from biggest put on plate give me it i no "
             "给我 苹果 的 左边 把 放在 第二个 最大 , . 🍎").split()
    texts = [None, 123, "I", "a" * 3000, "把把把", "的的的", "pick up the cup between", "拿起第", "put it on"]
    texts += [" ".join(rng.choice(words, size=int(rng.integers(1, 10)))) for _ in range(150)]
    for text in texts:
        c = parser.parse(text)
        assert c.status in ("ok", "ambiguous", "rejected"), text
        if c.status == "ok":
            assert c.target.object_names, text
        else:
            assert c.message, text
