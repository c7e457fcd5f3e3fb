"""Sound-alike correction of transcripts against the command vocabulary (no Whisper model needed)."""

from __future__ import annotations

import pytest

from saygrasp.eval.slots import load_corpus, slots_match
from saygrasp.language import parse
from saygrasp.speech.correction import TranscriptCorrector
from saygrasp.speech.sounds import phonetic_key, pinyin, sound_distance_en, sound_distance_zh


@pytest.fixture(scope="module")
def corrector(library):
    return TranscriptCorrector(library)


def test_phonetic_key_ignores_word_boundaries_and_voicing():
    assert phonetic_key("big cup") == phonetic_key("pick up")
    assert phonetic_key("read") == phonetic_key("red")
    assert sound_distance_en("banaba", "banana") < 0.25


def test_pinyin_distance():
    assert pinyin("柠檬") == ["ning", "meng"]
    assert sound_distance_zh(["ta", "qi"], ["na", "qi"]) == pytest.approx(0.25)
    assert sound_distance_zh(["ping", "guo"], ["ping", "guo"]) == 0.0


def test_misheard_english_command_is_corrected(corrector):
    out = corrector.correct("big cup the read apple", "en")
    assert out.text == "pick up the red apple"
    assert ("big cup", "pick up") in out.changes and ("read", "red") in out.changes
    assert corrector.correct("could you big cup the bowl", "en").text == "could you pick up the bowl"
    assert corrector.correct("give me the yelow cup", "en").text == "give me the yellow cup"
    assert corrector.correct("Pick up the banaba.", "en").text == "Pick up the banana."


def test_words_before_from_me_that_sound_like_a_superlative_become_it(corrector):
    # en-joe: "pick up the ball farthest from me" heard as "... ball for this from me".
    out = corrector.correct("Pick up the ball for this from me.", "en")
    assert out.text == "Pick up the ball farthest from me." and out.changes == (("for this", "farthest"),)
    for text in ("Put the apple next to me.", "give this to me", "bring the apple over to me",
                 "move the apple away from me", "pick up the ball far from me", "Pick up the ball closest to me."):
        assert not corrector.correct(text, "en").changed, text


def test_a_command_starting_and_me_is_hand_me(corrector):
    # en-joe, white noise 10 dB: "hand me the red apple" heard as "And me the red apple."
    assert corrector.correct("And me the red apple.", "en").text == "hand me the red apple."
    assert corrector.correct("Um, and me the cup", "en").text == "Um, hand me the cup"
    for text in ("and then pick up the apple", "and me too"):
        assert not corrector.correct(text, "en").changed, text


def test_known_words_around_a_misheard_one_may_become_an_object_name_that_sounds_the_same(corrector):
    # en-joe: "grab the dry erase pen" heard as "Grab the dry race pen."; "race" alone is a real word.
    out = corrector.correct("Grab the dry race pen.", "en")
    assert out.text == "Grab the dry erase pen." and out.changes == (("dry race", "dry erase"),)
    for text in ("pick up the dry mug", "the red race car"):
        assert not corrector.correct(text, "en").changed, text


def test_a_word_between_an_object_and_a_relation_that_sounds_like_a_participle_is_one(corrector):
    # en-joe: "grab the pen lying next to the notebook" heard as "Grab the pen line next to the notebook."
    assert corrector.correct("Grab the pen line next to the notebook.", "en").text == \
        "Grab the pen lying next to the notebook."
    assert corrector.correct("pick up the cup lion on the plate", "en").text == "pick up the cup lying on the plate"
    # Not after an object, or not before a relation: left alone.
    for text in ("draw a line next to the cup", "pick up the pen line"):
        assert "lying" not in corrector.correct(text, "en").text, text


def test_an_action_before_you_and_an_action_is_could_you(corrector):
    # en-joe, white noise 10 dB: "Could you grab me the yellow banana?" heard as "Pick you grab me ...".
    assert corrector.correct("Pick you grab me the yellow banana.", "en").text == "could you grab me the yellow banana."
    for text in ("give you the apple", "pick up the apple you grab", "could you grab the cup"):
        assert not corrector.correct(text, "en").changed, text


def test_the_last_two_words_after_is_that_sound_like_a_side_superlative_become_it(corrector):
    # en-joe, clean and white noise 10 dB: "... that is furthest right" heard as "... further straight."
    assert corrector.correct("Pick up the apple that is further straight.", "en").text == \
        "Pick up the apple that is furthest right."
    for text in ("pick up the cup that is very bright", "pick up the apple that is further right"):
        assert not corrector.correct(text, "en").changed, text


def test_on_after_an_objects_side_is_of(corrector):
    # The bundled demo recording where CTranslate2 runs oneDNN (AMD): "Pick up the red apple left on
    # the mug." for "... left of the mug", which parses as the apple *on* the mug.
    out = corrector.correct("Pick up the red apple left on the mug.", "en")
    assert out.text == "Pick up the red apple left of the mug." and out.changes == (("on", "of"),)
    assert corrector.correct("grab the cup right on a plate", "en").text == "grab the cup right of a plate"
    # Not after an object, not before a noun phrase, or no side word: left alone.
    for text in ("put it to the right on the plate", "pick up the cup on the left on the plate",
                 "pick up the apple left on", "put the apple on the plate"):
        assert not corrector.correct(text, "en").changed, text


def test_mandarin_counting_words_need_an_ordinal_and_shu_between_a_side_and_one_is_counting(corrector):
    # zh-baker, white noise 10 dB: 抓起剪刀 heard as 桌器剪刀 (no 左起: nothing is counted);
    # 左边数第二个碗 heard as 左边书第二个碗 (书 "book" sounds as 数 "count").
    assert "左起" not in corrector.correct("桌器剪刀。", "zh").text
    assert corrector.correct("拿起做起第二个碗", "zh").text == "拿起左起第二个碗"
    assert corrector.correct("拿起左边书第二个碗。", "zh").text == "拿起左边数第二个碗。"
    assert not corrector.correct("把书放在左边", "zh").changed


def test_correct_sentences_are_left_alone(corrector):
    for text in ("pick up the red apple", "the big cup", "big cup", "then pick up the apple",
                 "I love bananas", "grab the pen lying next to the notebook"):
        out = corrector.correct(text, "en")
        assert out.text == text and not out.changed, out
    assert not corrector.correct("把桌子上的那个红色的苹果放在我的前面", "zh").changed


def test_real_unknown_objects_are_not_turned_into_library_objects(corrector):
    # "saucer" and 锤子 (hammer) are real words the library lacks: they must stay unknown.
    assert corrector.correct("put the apple on the saucer", "en").text == "put the apple on the saucer"
    assert corrector.correct("拿起锤子", "zh").text == "拿起锤子"
    # Colours / ordinals are only conjured where a noun follows ("my thirst." stays).
    assert "first" not in corrector.correct("quench my thirst.", "en").text


def test_mandarin_action_sound_alike(corrector):
    assert corrector.correct("它起书。", "zh").text == "拿起书。"
    assert not corrector.correct("最大的", "zh").changed


@pytest.mark.parametrize("language", ["en", "zh"])
def test_correction_never_breaks_a_written_corpus_command(corrector, library, language):
    """Correct text must survive the correction: every corpus command keeps its parse (a few
    changes happen, e.g. Traditional characters or a foreign sentence, but none breaks a slot)."""
    from pathlib import Path

    entries = load_corpus(Path(__file__).parent / "data" / f"commands_{language}.yaml")
    changed = [(e, corrector.correct(e["text"], language)) for e in entries]
    changed = [(e, c) for e, c in changed if c.changed]
    assert len(changed) <= 0.03 * len(entries), [c.text for _, c in changed]
    broken = [c.text for e, c in changed if not slots_match(e, parse(c.text, library, language=language))]
    assert not broken


def test_second_guesses_need_a_named_object_and_skip_unknown_real_objects(library):
    """The recogniser's fallback policy (other language, n-best), without loading Whisper."""
    from saygrasp.speech.readings import Reading, no_command, plausible_command
    from saygrasp.speech.recognizer import Recognizer

    rec = Recognizer(read_command=parse)  # the model loads lazily: never here

    def reading(text, language="en"):
        return rec.finish_reading(Reading(language, text, text, (), 0.5), library)

    assert no_command(reading("Big hut mackloss is terrible."))  # noise: look for another reading
    assert not no_command(reading("Grab a note."))  # an unknown real object: the user said it
    assert not no_command(reading("拿起锤子", "zh"))
    assert not no_command(reading("pick up the apple or the banana"))  # ambiguous is a fair question
    assert plausible_command(reading("Pick up the closest apple."))
    assert not plausible_command(reading("把桌子上的放在上面。", "zh"))  # no named object
    # A guess placing the object by one described just as itself copies the target's words: no second guess.
    assert not plausible_command(reading("Get the phone, it's on the phone."))
    assert plausible_command(reading("Get the phone, it's on the book."))
    assert plausible_command(reading("Pick up the red cup next to the blue cup."))
    assert rec._model is None


def test_palatal_and_retroflex_initials_differ_by_the_initial_only():
    # j/q/x carry a medial i: xiao ~ shao is one near initial, not a changed final too.
    assert sound_distance_zh(["xiao", "zi"], ["shao", "zi"]) == pytest.approx(0.125)
    assert sound_distance_zh(["chui", "zi"], ["shao", "zi"]) >= 0.25


@pytest.mark.parametrize("heard,said", [
    ("拿起一拉罐", "拿起易拉罐"),  # a homophone over a known character (一)
    ("拿起气水瓶", "拿起汽水瓶"),  # ... and over a known word (水瓶)
    ("拿起节目", "拿起积木"),  # a real word one near sound off
    ("拿起最长的小子", "拿起最长的勺子"),
    ("拿去做起第三个积木", "拿去左起第三个积木"),  # where counting starts
    ("我想要右边替三个橙子", "我想要右边第三个橙子"),  # spelled ordinals
    ("把那个绿色的苹果地过来", "把那个绿色的苹果递过来"),  # the action 把 announces
    ("把手机替过来吧", "把手机递过来吧"),
    ("把勺子放到晚和盘子之间", "把勺子放到碗和盘子之间"),  # an isolated one-character noun
    ("拿起碗粒的橙子", "拿起碗里的橙子"),
])
def test_mandarin_sound_alikes_of_command_words(corrector, library, heard, said):
    out = corrector.correct(heard, "zh")
    assert out.text == said, out
    assert parse(out.text, library, language="zh").status == "ok"


@pytest.mark.parametrize("text", [
    "拿起锤子", "给我一个叉子", "给我一个茶壶", "拿起右边的一个苹果", "拿起红色的苹果吧", "把苹果放在盘子上",
    "把手机拿给我", "给我一个菠萝",
])
def test_mandarin_rules_leave_these_alone(corrector, text):
    assert not corrector.correct(text, "zh").changed, corrector.correct(text, "zh")


@pytest.mark.parametrize("heard,said,unknown", [
    ("拿起场景录", "拿起长颈鹿", "长颈鹿"),  # a non-word read exactly as a real noun the library lacks
    ("把苹果放在茶湖旁边", "把苹果放在茶壶旁边", "茶壶"),
])
def test_non_word_homophone_of_a_real_noun_is_refused_by_its_name(corrector, library, heard, said, unknown):
    out = corrector.correct(heard, "zh")
    assert out.text == said, out
    command = parse(out.text, library, language="zh")
    assert command.status == "rejected" and unknown in command.message
    # Only where a noun stands: not at the start, not before another word.
    assert not corrector.correct("场景录拿起苹果", "zh").changed
