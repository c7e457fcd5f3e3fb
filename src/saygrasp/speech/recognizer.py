"""Speech to text with Whisper, offline: the ``Recognizer`` and how one command is transcribed.

Defaults measured on these 2-core machines (docs/benchmarks.md, "Speech:
recorded voices"; docs/decisions/0014-whisper-decode-settings.md): base model, int8, ``cpu_threads=2`` (0.75 s vs 1.0 s with 1 thread
for a 2.7 s command on a lightly loaded machine), beam 1 for English and 5 for
Mandarin (``whisper.DEFAULT_BEAM_SIZE``), no timestamps, faster-whisper's own VAD off
because ``load_audio`` already trimmed the speech.

One encoding of the recording (whisper.py) serves language detection and every decode. The free
decode's reading (readings.py) is corrected against the command vocabulary and parsed by the
injected ``read_command`` (``saygrasp.language.parse``: stages never import each other); when it is
no command the other plausible language and the beam's n best (nbest.py) are tried, and a negation
the reading may have lost or added is checked (polarity.py). Readings that sound alike are not
chosen here, without the table: the transcript keeps the recording (``hearing``) and the interpreter
weighs them against what is in view (``app/interpret.py``).

Only English and Mandarin are understood downstream: a command detected as
another language with confidence comes back with status
``unsupported_language`` and no text rather than a forced, wrong transcript.
A reading Whisper itself doubts (low log-probability, no-speech probability, a repetition
loop, the prompt's list of names copied back, a weak reading of narrow-band audio, or a
forced ``language=`` the speech is not in) comes back as ``unclear`` with ``doubt`` naming the
rule and ``message`` saying why (doubt.py): it is asked again, never acted on.
"""

from __future__ import annotations

import functools
import logging
import os
import time
from collections.abc import Callable, Mapping
from dataclasses import replace
from typing import TYPE_CHECKING, TypeVar

import numpy as np

from saygrasp.core.errors import AudioError
from saygrasp.core.reading import CommandReader
from saygrasp.speech.audio import Audio, load_audio
from saygrasp.speech.candidates import CandidateGenerator, MandarinCandidateGenerator
from saygrasp.speech.correction import TranscriptCorrector
from saygrasp.speech.dictionaries import (
    characters_by_syllable,
    english_words,
    mandarin_words,
)
from saygrasp.speech.doubt import (
    ReadingDoubt,
    doubt_language,
    doubt_reading,
    language_name,
)
from saygrasp.speech.hearing import Hearing
from saygrasp.speech.model_files import ResolvedModel
from saygrasp.speech.nbest import rescore_nbest
from saygrasp.speech.polarity import polarity_doubt
from saygrasp.speech.readings import (
    Reading,
    ReadText,
    finish_reading,
    no_command,
    plausible_command,
    read,
)
from saygrasp.speech.transcript import Transcript, TranscriptStatus
from saygrasp.speech.whisper import Encoding, encode, load_whisper

if TYPE_CHECKING:
    from faster_whisper import WhisperModel

    from saygrasp.objects.library import ObjectLibrary

log = logging.getLogger(__name__)

SUPPORTED_LANGUAGES = ("en", "zh")
DEFAULT_CPU_THREADS = 2
# A non-en/zh language wins only when Whisper is fairly sure of it and gives
# en/zh almost no chance; otherwise accented or synthetic speech is kept.
OTHER_LANGUAGE_MIN_PROB = 0.5
SUPPORTED_MIN_PROB = 0.03
# ... but the better of en/zh is still decoded if it has at least this chance,
# and kept only when its transcript parses as a command (needs the library).
LAST_RESORT_MIN_PROB = 0.001
# p(zh) / p(en) range in which the other language is decoded too when the
# detected one's transcript does not parse as a command (it wins only if it
# does). Outside it the decision is clear: 90 % of clean English commands had
# ratio <= 0.0026, every Mandarin one >= 0.01 (40 each).
SECOND_LANGUAGE_RATIO = (0.005, 20.0)
# Encoder window: None = Whisper's 30 s; a number = at least that many seconds,
# more if the speech is longer (CTranslate2 accepts shorter encoder inputs).
DEFAULT_WINDOW_SECONDS: float | None = None

Prompt = str | Mapping[str, str] | None
Generator = CandidateGenerator | MandarinCandidateGenerator
_Key = TypeVar("_Key")
_Made = TypeVar("_Made")


def prompt_for_language(prompt: Prompt, language: str) -> str | None:
    """The prompt for one language: a mapping's entry for it, or the one prompt given."""
    return prompt.get(language) if isinstance(prompt, Mapping) else prompt


def _per_library(cache: dict[_Key, tuple[object, _Made]], key: _Key, library: object,
                 make: Callable[[], _Made]) -> _Made:
    """What ``make`` builds for ``library``, built once per library object."""
    held = cache.get(key)
    if held is None or held[0] is not library:
        held = cache[key] = (library, make())
    return held[1]


class Recognizer:
    """Lazy-loading Whisper recogniser. ``model``: a model folder, a model name
    in the local Hugging Face cache, or None for the packaged base weights.
    ``read_command``: the parser that judges readings (``saygrasp.language.parse``); without it
    transcripts are Whisper's words as heard, never corrected against a library."""

    def __init__(
        self,
        model: str | os.PathLike | None = None,
        device: str = "cpu",
        compute_type: str = "int8",
        cpu_threads: int = DEFAULT_CPU_THREADS,
        beam_size: int | None = None,
        window_seconds: float | None = DEFAULT_WINDOW_SECONDS,
        rescore: bool = True,
        widen_in_noise: bool = True,
        polarity: bool = True,
        correct: bool = True,
        read_command: CommandReader | None = None,
    ) -> None:
        self.model_spec = model
        self.device = device
        self.compute_type = compute_type
        self.cpu_threads = cpu_threads
        self.beam_size = beam_size
        self.window_seconds = window_seconds
        self.rescore = rescore  # n-best rescoring by the parser (needs the library; nbest.py)
        self.widen_in_noise = widen_in_noise  # a noisy recording's speech span is widened (frontend.py)
        self.polarity = polarity  # a negation lost or added at a clause boundary is asked about (polarity.py)
        self.correct = correct  # misheard words replaced by the command vocabulary's sound-alikes (correction.py)
        self.read_command = read_command
        self._model: WhisperModel | None = None
        self._correctors: dict[int, tuple[object, TranscriptCorrector]] = {}
        self._generators: dict[tuple[str, int], tuple[object, Generator]] = {}
        self.resolved: ResolvedModel | None = None
        self.load_seconds = 0.0

    @property
    def model(self) -> WhisperModel:
        if self._model is None:
            self._model = self._load()
        return self._model

    def _load(self) -> WhisperModel:
        t0 = time.perf_counter()
        model, self.resolved = load_whisper(self.model_spec, self.device, self.compute_type, self.cpu_threads)
        self.load_seconds = time.perf_counter() - t0
        return model

    def encode(self, samples: np.ndarray) -> Encoding:
        """One encoder pass over the speech, shared by language detection and every decode."""
        return encode(self.model, samples, self.window_seconds)

    # ------------------------------------------------------------ what is built once per library

    def corrector(self, library: ObjectLibrary) -> TranscriptCorrector:
        return _per_library(self._correctors, id(library), library, lambda: TranscriptCorrector(library))

    def generator(self, library: ObjectLibrary, language: str) -> Generator:
        make = MandarinCandidateGenerator if language == "zh" else CandidateGenerator
        return _per_library(self._generators, (language, id(library)), library, lambda: make(library))

    def prepare(self, library: ObjectLibrary) -> None:
        """Load what the first command would otherwise wait for: the model, the
        library's correction vocabulary and the word lists (~1-3 s once)."""
        _ = self.model
        self.corrector(library)
        for language in SUPPORTED_LANGUAGES:
            self.generator(library, language)
        english_words()
        mandarin_words()
        characters_by_syllable()  # Mandarin homophones of real nouns (~1 s once)

    def reader(self, library: ObjectLibrary) -> ReadText:
        """``read(text, language)``: the injected parser bound to ``library``."""
        read_command = self.read_command
        if read_command is None:
            raise ValueError("no parser to read with: pass Recognizer(read_command=saygrasp.language.parse)")
        return lambda text, language: read_command(text, library, language=language)

    def finish_reading(self, reading: Reading, library: ObjectLibrary | None) -> Reading:
        """Sound-alike correction against the library's command vocabulary, and the parse it gives
        (the reading as decoded without a library or a reader)."""
        if library is None or self.read_command is None:
            return reading
        if not self.correct and reading.text:
            command = self.reader(library)(reading.text, reading.language)
            return replace(reading, status=command.status, command=command)
        return finish_reading(reading, self.corrector(library), self.reader(library))

    # ------------------------------------------------------------ one command

    def transcribe(
        self,
        audio: Audio | str | os.PathLike,
        prompt: Prompt = None,
        language: str | None = None,
        library: ObjectLibrary | None = None,
    ) -> Transcript:
        """Transcribe one command.

        ``prompt``: a Whisper initial prompt, or a mapping language -> prompt
        (``vocabulary_prompts(library)``) applied after detection.
        ``language``: "en" or "zh" to skip detection.
        ``library``: the object library (default: the one ``vocabulary_prompts``
        was built from). With it (and ``read_command``) the transcript is corrected against the
        command vocabulary (``Transcript.raw_text`` keeps Whisper's words), and
        when English and Mandarin are both plausible both are decoded and the
        one that reads as a command wins.
        """
        if library is None:
            library = getattr(prompt, "library", None)
        if library is not None and self.read_command is None:
            log.warning("no read_command given to the Recognizer: the transcript is not checked against the library")
            library = None
        if not isinstance(audio, Audio):
            audio = load_audio(audio)
        if language is not None and language not in SUPPORTED_LANGUAGES:
            raise AudioError(
                f"language {language!r} is not supported",
                "use --language en or --language zh, or leave it out to detect it",
            )
        timings: dict[str, float] = {}
        t0 = time.perf_counter()
        self.model  # loads (and verifies) the model once; timed as "load"
        timings["load"] = time.perf_counter() - t0
        samples = audio.speech_samples(self.widen_in_noise)
        speech_seconds = len(samples) / audio.sample_rate

        t = time.perf_counter()
        encoding = self.encode(samples)
        timings["encode"] = time.perf_counter() - t
        language_probability = 1.0
        other: str | None = None  # the other supported language, when it is plausible too
        forced = language
        # Detection runs even for a forced language (one decoder step on the encoding already made):
        # a flag the speech contradicts is not followed silently (doubt.doubt_language).
        best, best_p, probs = encoding.detect()
        detection = max(probs.items(), key=lambda kv: kv[1])
        if language is None:
            language, language_probability = best, best_p
            top, top_p = detection
            if top not in SUPPORTED_LANGUAGES and top_p >= OTHER_LANGUAGE_MIN_PROB and language_probability < SUPPORTED_MIN_PROB:
                return self._other_language(encoding, probs, detection, prompt, library, timings, t0,
                                            speech_seconds, audio)
            ratio = probs.get("zh", 0.0) / max(probs.get("en", 0.0), 1e-9)
            if library is not None and SECOND_LANGUAGE_RATIO[0] <= ratio <= SECOND_LANGUAGE_RATIO[1]:
                other = "en" if language == "zh" else "zh"

        t = time.perf_counter()
        reading, language_probability = self._read_language(encoding, language, language_probability, other, probs,
                                                            prompt, library)
        reading = self._second_guesses(reading, encoding, prompt_for_language(prompt, reading.language), library)
        polarity = None
        if self.polarity:
            t_polarity = time.perf_counter()
            if library is not None:
                polarity = polarity_doubt(reading, encoding, self.reader(library))
            timings["polarity"] = time.perf_counter() - t_polarity
        timings["decode"] = time.perf_counter() - t
        transcript = self._transcript(reading, language_probability, timings, t0, speech_seconds, audio,
                                      prompt_for_language(prompt, reading.language), forced, detection, polarity)
        if library is None or not transcript.ok:
            return transcript
        # Kept for the interpreter, which sees the table: readings that sound alike, weighed on this audio.
        return replace(transcript, hearing=Hearing(encoding, reading.language, self.generator(library, reading.language),
                                                   prompt_for_language(prompt, reading.language)))

    def _read_language(self, encoding: Encoding, language: str, probability: float, other: str | None,
                       probs: dict[str, float], prompt: Prompt, library: ObjectLibrary | None) -> tuple[Reading, float]:
        """The reading in ``language`` and its language probability, or the ``other`` language's.

        The detected language's transcript is no command: first the other language's
        reading (when that language is plausible too; Whisper's language ID is
        unreliable on short, synthetic or accented commands), then (``_second_guesses``) the detected
        language's n-best. Each is kept only if it reads as a command."""
        reading = self.finish_reading(read(encoding, language, prompt_for_language(prompt, language), self.beam_size),
                                      library)
        if other is not None and no_command(reading):
            alternative = self.finish_reading(read(encoding, other, prompt_for_language(prompt, other), self.beam_size),
                                              library)
            if plausible_command(alternative):
                log.info("language %s read as no command (%r); %s reads as one (%r)", language, reading.text,
                         other, alternative.text)
                return alternative, probs.get(other, 0.0)
        return reading, probability

    def _second_guesses(self, reading: Reading, encoding: Encoding, prompt_text: str | None,
                        library: ObjectLibrary | None) -> Reading:
        """The beam's n best (nbest.py), as switched on; needs the library. What sounds alike is weighed
        later, against the table (``hearing``, ``app/interpret.py``)."""
        if self.rescore and library is not None:
            reading = rescore_nbest(reading, encoding, prompt_text, functools.partial(self.finish_reading, library=library))
        return reading

    def _other_language(self, encoding: Encoding, probs: dict[str, float], detection: tuple[str, float],
                        prompt: Prompt, library: ObjectLibrary | None, timings: dict[str, float], t0: float,
                        speech_seconds: float, audio: Audio) -> Transcript:
        """Whisper is fairly sure the speech is in a language saygrasp does not understand. Espeak-like
        or accented Mandarin is often taken for Thai, Vietnamese...: with the library, the best
        supported language is still tried and kept only if its transcript reads as a command."""
        top, top_p = detection
        best = max(SUPPORTED_LANGUAGES, key=lambda lang: probs.get(lang, 0.0))
        if library is not None and probs.get(best, 0.0) >= LAST_RESORT_MIN_PROB:
            reading = self.finish_reading(read(encoding, best, prompt_for_language(prompt, best), self.beam_size),
                                          library)
            if plausible_command(reading):
                return self._transcript(reading, probs.get(best, 0.0), timings, t0, speech_seconds,
                                        audio, prompt_for_language(prompt, best), None, detection)
        timings["total"] = time.perf_counter() - t0
        return Transcript(
            text="", language=top, language_probability=top_p, confidence=0.0, timings=timings,
            status="unsupported_language",
            message=(
                f"this sounds like {language_name(top)} (p={top_p:.2f}); saygrasp understands English and "
                "Mandarin: say the command in one of them, or pass --language en|zh"
            ),
            detected_language=top, detected_probability=top_p,
        )

    @staticmethod
    def _transcript(reading: Reading, language_probability: float, timings: dict[str, float], t0: float,
                    speech_seconds: float, audio: Audio | None = None, prompt_text: str | None = None,
                    forced: str | None = None, detection: tuple[str, float] = ("", 0.0),
                    polarity: ReadingDoubt | None = None) -> Transcript:
        """The final reading as a Transcript: "no_speech" without words, "unclear" when a doubt rule of
        doubt.py holds (the message says which and why), else "ok"."""
        language, text, segments, confidence = reading.language, reading.text, reading.segments, reading.confidence
        timings.setdefault("decode", time.perf_counter() - t0 - timings.get("encode", 0.0) - timings.get("load", 0.0))
        timings["total"] = time.perf_counter() - t0
        timings["speech_seconds"] = speech_seconds
        timings["real_time_factor"] = (timings["total"] - timings["load"]) / max(speech_seconds, 1e-6)
        extra = {"raw_text": reading.raw_text, "corrections": reading.corrections,
                 "detected_language": detection[0], "detected_probability": detection[1]}
        if not text:
            return Transcript(
                "", language, language_probability, 0.0, timings, segments, status="no_speech",
                message="no words were recognised; speak the command again, clearly and closer to the microphone",
                **extra,
            )
        # Whisper's own words are the evidence (the corrected text may be a guess built on them).
        heard = reading.raw_text or text
        doubt = doubt_reading(
            heard, segments, prompt_text,
            narrow_band=audio is not None and audio.narrow_band,
            bandwidth_hz=audio.bandwidth_hz if audio is not None else None,
            # An unparsed reading (no library) is not held against narrow-band audio; a rejected one is.
            is_command=reading.status != "rejected",
        )
        if doubt is None and text != heard:  # the correction may have made names of noise: check its text too
            doubt = doubt_reading(text, segments, prompt_text, audio is not None and audio.narrow_band,
                                  audio.bandwidth_hz if audio is not None else None, reading.status != "rejected")
        if forced is not None:
            doubt = doubt_language(forced, detection[0], detection[1], heard, segments, doubt) or doubt
        doubt = doubt or polarity  # Whisper's own doubts first; then a negation it may have lost or added
        if doubt is not None:
            log.info("transcript %r doubted (%s): %s", text, doubt.reason, doubt.why)
            status: TranscriptStatus = "unclear"
            if doubt.reason == "language_mismatch" and detection[0] not in SUPPORTED_LANGUAGES:
                status = "unsupported_language"
            return Transcript(text, language, language_probability, confidence, timings, segments, status=status,
                              message=doubt.message(), doubt=doubt.reason, **extra)
        # The parse the recogniser judged this reading by: the pipeline acts on it instead of parsing again.
        return Transcript(text, language, language_probability, confidence, timings, segments,
                          command=reading.command, **extra)
