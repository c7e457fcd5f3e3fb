"""The vocabulary-only second decode (speech/closed.py), on the real Whisper base model."""

from __future__ import annotations

import pytest

from saygrasp.speech import load_audio
from saygrasp.speech.closed import ClosedVocabulary, closed_hypotheses
from saygrasp.speech.tts import speak
from saygrasp.speech.vocabulary import vocabulary_prompts


@pytest.fixture(scope="module")
def closed(recognizer, library) -> ClosedVocabulary:
    from faster_whisper.tokenizer import Tokenizer

    tok = Tokenizer(recognizer.model.hf_tokenizer, True, task="transcribe", language="en")
    return ClosedVocabulary.build(recognizer.model.hf_tokenizer, tok.eot, library)


def test_vocabulary_words_and_suppressed_tokens(recognizer, closed):
    enc = recognizer.model.hf_tokenizer.encode
    assert {"pick", "banana", "left", "of", "yellow"} <= closed.words
    suppressed = set(closed.suppressed)
    for word in (" banana", " Pick", " plate", "."):
        assert not suppressed & set(enc(word, add_special_tokens=False).ids), word
    assert set(enc(" hunter", add_special_tokens=False).ids) <= suppressed
    assert closed.only_known("Bring the banana to the plate.")
    assert not closed.only_known("Pick up the tea putt.")  # token pieces that join into a non-word
    assert not closed.only_known("...")


@pytest.mark.parametrize("text", ["grab the giraffe", "hello there", "what time is it"])
def test_no_command_is_made_up(tmp_path, recognizer, library, text):
    # An unknown object or a greeting must stay no command: the vocabulary-only decode
    # may not turn it into one.
    from saygrasp.language import parse

    audio = load_audio(speak(text, tmp_path / "x.wav", voice="en-us", speed=160))
    tr = recognizer.transcribe(audio, prompt=vocabulary_prompts(library), library=library)
    assert parse(tr.text, library, language="en").status == "rejected", tr.text


def test_closed_decode_reads_a_misheard_command(tmp_path, recognizer, library, closed):
    # en-gb 150 wpm "pick up the telephone": the free decode wrote "Big cup, no telephone."
    # (no command); the vocabulary-only decode cannot write "Big cup," and finds the command.
    from saygrasp.language import parse

    audio = load_audio(speak("pick up the telephone", tmp_path / "tel.wav", voice="en-gb", speed=150))
    prompt = vocabulary_prompts(library)["en"]
    texts = closed_hypotheses(recognizer.encode(audio.speech_samples()), prompt, recognizer.closed_words(library))
    assert texts and any(closed.only_known(t) for t in texts)
    tr = recognizer.transcribe(audio, prompt=vocabulary_prompts(library), library=library)
    command = parse(tr.text, library, language="en")
    assert command.status == "ok" and command.target.object_names == ("phone",), (tr.raw_text, tr.text)


def test_a_right_command_with_a_comma_is_not_replaced(recognizer, library):
    # The bundled demo recording: Whisper writes "Pick up the red apple, left of the mug." (the
    # comma costs it probability); the comma-free restricted decode "... left on the mug." must
    # be compared with Whisper's words without the comma, and lose. Where CTranslate2 runs oneDNN
    # (AMD) the free decode itself writes "left on the mug", which the correction reads as "left of".
    from importlib import resources

    from saygrasp.language import parse

    wav = resources.files("saygrasp.assets").joinpath("demo_command.wav")
    tr = recognizer.transcribe(load_audio(str(wav)), prompt=vocabulary_prompts(library), library=library)
    command = parse(tr.text, library, language="en")
    assert command.relation is not None and command.relation.kind == "left_of", tr.text
    assert command.relation.reference.object_names == ("mug",), tr.text


def test_a_sure_right_command_is_not_decoded_again(tmp_path, recognizer, library, monkeypatch):
    # en-us 160 "pick up the red apple": the free decode is sure of it (mean token log-prob about
    # -0.06), but scored on the whole window after the example sentences it gets about -1.06, below
    # CLOSED_SURE, so without the free decode's own gate (CLOSED_FREE_SURE) it paid for a scoring
    # pass and a beam-5 vocabulary-only decode that changed nothing. Neither may run.
    import math

    from saygrasp.speech import closed as closed_module
    from saygrasp.speech import recognizer as rec
    from saygrasp.speech import whisper
    from saygrasp.language import parse

    calls: list[str] = []
    inside: list[bool] = []
    real_closed, real_hypotheses, real_score = (rec.closed_vocabulary, closed_module.closed_hypotheses,
                                                whisper.score_texts)

    def closed(*args, **kwargs):
        inside.append(True)
        try:
            return real_closed(*args, **kwargs)
        finally:
            inside.pop()

    def hypotheses(*args, **kwargs):
        calls.append("decode")
        return real_hypotheses(*args, **kwargs)

    def score(*args, **kwargs):
        if inside:
            calls.append("score")
        return real_score(*args, **kwargs)

    monkeypatch.setattr(rec, "closed_vocabulary", closed)
    monkeypatch.setattr(closed_module, "closed_hypotheses", hypotheses)
    monkeypatch.setattr(whisper, "score_texts", score)
    audio = load_audio(speak("pick up the red apple", tmp_path / "apple.wav", voice="en-us", speed=160))
    tr = recognizer.transcribe(audio, prompt=vocabulary_prompts(library), library=library)
    command = parse(tr.text, library, language="en")
    assert command.status == "ok" and command.target.object_names == ("apple",), tr.text
    assert calls == [], calls
    assert tr.confidence >= math.exp(closed_module.CLOSED_FREE_SURE), tr.confidence  # the gate's premise


def test_a_command_whisper_wrote_is_only_re_read_into_sound_alike_words():
    # The vocabulary-only decode may turn "ball" into "bowl" in a command Whisper wrote, but not
    # "banana" into "man" (espeak "give me the banana", read "Give me the man." on an AMD CPU).
    from saygrasp.speech.readings import sounds_alike_en

    assert sounds_alike_en("Lift the ball.", "Lift the bowl.")
    assert sounds_alike_en("Pick up the red apple, left of the mug.", "Pick up the red apple left on the mug.")
    assert not sounds_alike_en("Give me the banana.", "Give me the man.")
    assert not sounds_alike_en("Pick up the cup.", "Pick up the scissors.")
