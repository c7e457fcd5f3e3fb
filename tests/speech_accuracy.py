"""Aggregate recognition checks for the speech tests: recordings through the real recogniser, each
scored by the command it parses to, never by its transcript's exact words.

Whisper base's reading of one recording can turn on CTranslate2's int8 rounding, which differs
between CPUs (MKL on Intel, oneDNN on AMD: the en-joe "pick up the sponge behind the bowl" is read
"bowl" on one and "ball" on the other). A test pinned to one transcript passes on one machine and
fails on the next; these helpers count instead, over several recordings: how many give the command
that was said, and how many give a different command the pipeline would act on (confidently wrong)."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import yaml

from saygrasp.eval.slots import load_corpus
from saygrasp.language import parse
from saygrasp.speech import load_audio, vocabulary_prompts
from saygrasp.speech.audio import read_mono, resample
from saygrasp.speech.noise import mix_at_snr, white_noise
from saygrasp.app.plausibility import review
from saygrasp.speech.recordings import Recordings
from saygrasp.core.command import slot_key

DATA = Path(__file__).parent / "data"
LANGUAGE = {"en-joe": "en", "zh-baker": "zh"}


@dataclass(frozen=True)
class Case:
    voice: str  # a folder under tests/data/recordings
    text: str  # what was said (a corpus text)
    noise_seed: int | None = None  # white noise at 10 dB SNR drawn with this seed; None: the clean recording


@dataclass
class Tally:
    right: list[str] = field(default_factory=list)  # the command said (or, for no command, none acted on)
    wrong: list[str] = field(default_factory=list)  # another command, accepted as ok: the arm would act on it
    missed: list[str] = field(default_factory=list)  # asked back or refused: safe, but not understood

    def __str__(self) -> str:
        return "\n".join([f"{len(self.right)} right, {len(self.wrong)} confidently wrong, {len(self.missed)} missed"]
                         + [f"  wrong: {w}" for w in self.wrong] + [f"  missed: {m}" for m in self.missed])


def corpus_sample(voice: str, *, commands: bool, every: int, start: int = 0) -> list[str]:
    """Every ``every``-th recorded corpus text of ``voice`` that is a command (``commands``) or is not."""
    language = LANGUAGE[voice]
    recorded = {r["text"] for r in yaml.safe_load((DATA / "recordings" / voice / "manifest.yaml")
                                                   .read_text(encoding="utf-8"))["recordings"]}
    texts = [e["text"].strip() for e in load_corpus(DATA / f"commands_{language}.yaml")
             if (e.get("status", "ok") == "ok") == commands and e["text"].strip() in recorded]
    return texts[start::every]


def audio_of(case: Case):
    path = Recordings.load(DATA / "recordings" / case.voice).audio_for(case.text)
    if case.noise_seed is None:
        return load_audio(path)
    clean, rate = read_mono(path)
    clean = resample(clean, rate, 16000)
    noise = white_noise(len(clean), np.random.default_rng(case.noise_seed))
    return load_audio(mix_at_snr(clean, noise, 10.0, 16000), 16000)


def tally(recognizer, library, cases: list[Case]) -> Tally:
    """Each case through the recogniser (vocabulary prompt, library), the parser and the doubt review,
    as the pipeline reads a spoken command."""
    prompts = vocabulary_prompts(library)
    out = Tally()
    for case in cases:
        transcript = recognizer.transcribe(audio_of(case), prompt=prompts, library=library)
        heard = None
        if transcript.ok:
            heard = review(parse(transcript.text, library, language=transcript.language), transcript, library)
        said = parse(case.text, library, language=LANGUAGE[case.voice])
        acted_on = heard is not None and heard.status == "ok"
        line = f"{case.voice} {case.text!r} (noise seed {case.noise_seed}) -> {transcript.text!r}"
        if said.status == "ok" and acted_on and slot_key(heard) == slot_key(said):
            out.right.append(line)
        elif said.status != "ok" and not acted_on:
            out.right.append(line)
        elif acted_on:
            out.wrong.append(line)
        else:
            out.missed.append(line)
    return out
