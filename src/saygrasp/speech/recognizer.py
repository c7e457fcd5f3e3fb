"""Speech to text with Whisper through faster-whisper (CTranslate2), offline.

Defaults measured on these 2-core machines (docs/benchmarks.md, "Speech and
language"): base model, int8, ``cpu_threads=2`` (0.75 s vs 1.0 s with 1 thread
for a 2.7 s command on a lightly loaded machine), beam 1 for English and 5 for
Mandarin (``DEFAULT_BEAM_SIZE``), no timestamps, faster-whisper's own VAD off
because ``load_audio`` already trimmed the speech.

The mel features are encoded once and that encoding serves both language
detection and decoding (faster-whisper's ``transcribe`` encodes twice when it
detects the language, and the encoder is most of the cost).

Only English and Mandarin are understood downstream: a command detected as
another language with confidence comes back with status
``unsupported_language`` and no text rather than a forced, wrong transcript.
A reading Whisper itself doubts (low log-probability, no-speech probability, a repetition
loop, the prompt's list of names copied back, a weak reading of narrow-band audio, or a
forced ``language=`` the speech is not in) comes back as ``unclear`` with ``doubt`` naming the
rule and ``message`` saying why (doubt.py): it is asked again, never acted on.
"""

from __future__ import annotations

import logging
import math
import os
import re
import time
import zlib
from difflib import SequenceMatcher
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np

from saygrasp.core.errors import AudioError, ModelError
from saygrasp.speech.audio import Audio, load_audio
from saygrasp.speech.doubt import doubt_language, doubt_reading, language_name
from saygrasp.speech.model_files import INSTALL_FIX, ResolvedModel, resolve_model

log = logging.getLogger(__name__)

SUPPORTED_LANGUAGES = ("en", "zh")
LANGUAGE_NAMES = {"en": "English", "zh": "Mandarin"}
DEFAULT_CPU_THREADS = 2
# Beam per language: on 24 espeak commands each, beam 5 cut Mandarin CER from
# 0.56 to 0.40 (slot accuracy 21 % -> 38 %) but did not help English (WER 0.17
# either way), so English keeps the cheaper greedy decode.
DEFAULT_BEAM_SIZE = {"en": 1, "zh": 5}
# A non-en/zh language wins only when Whisper is fairly sure of it and gives
# en/zh almost no chance; otherwise accented or synthetic speech is kept.
OTHER_LANGUAGE_MIN_PROB = 0.5
SUPPORTED_MIN_PROB = 0.03
# ... but the better of en/zh is still decoded if it has at least this chance,
# and kept only when its transcript parses as a command (needs the library).
LAST_RESORT_MIN_PROB = 0.001
# Whisper's language ID leans to English. On 40 espeak commands per language
# the ratio p(zh) / p(en) was <= 0.0026 for 90 % of clean English commands (one
# outlier at 0.2) and >= 0.01 for every Mandarin one (median 1.0). zh wins at
# p(zh) >= 0.2 p(en): a lower bar (0.03) kept 80 % instead of 62 % of clean
# Mandarin but moved English at 10 dB white noise from 98 % to 90 % detected
# (slot accuracy 45 -> 40 %) while Mandarin slot accuracy barely moved
# (17.5 -> 20 %). Pass language= when the speaker's language is known.
ZH_OVER_EN = 0.2
# p(zh) / p(en) range in which the other language is decoded too when the
# detected one's transcript does not parse as a command (it wins only if it
# does). Outside it the decision is clear: 90 % of clean English commands had
# ratio <= 0.0026, every Mandarin one >= 0.01 (40 each).
SECOND_LANGUAGE_RATIO = (0.005, 20.0)
# n-best rescoring: when the transcript is no command, the beam's N_BEST
# hypotheses within N_BEST_MARGIN (mean token log-probability) of the best are
# parsed and the likeliest that reads as a command is taken.
N_BEST = 5
N_BEST_MARGIN = 0.35
# Acoustic rescoring: words of the transcript whose least sure token (teacher-forced, window
# cut to the speech, no prompt) is below this get sound-alike alternatives. On dev commands the
# misheard "toy" (for "tall") had 0.05, "me" (for "the") 0.05; words after the first few are
# mostly sure (0.8-1.0: "from the left"), the first ones rarely (without context Whisper does
# not expect "Pick"), so the gate mainly saves work on longer commands.
UNSURE_PROB = 0.5
# Languages rescored so. Mandarin was measured and is off: on 40 + 40 commands (clean, white
# 10 dB) it fixed one dev transcript (灰线面 -> 最前面) but on held-out ones broke a right one
# (海绵 -> 后面, an object swapped for a direction) and only changed four wrong ones.
ACOUSTIC_LANGUAGES = ("en",)
# Vocabulary-only decode (closed.py): beam width and hypotheses tried (best first). Scores are
# mean token log-probabilities on the whole window after the prompt's example sentences. A
# transcript that is no command is replaced by a hypothesis at most CLOSED_MARGIN less likely (on
# dev the right "Bring the banana to the plate." had -0.83 against "Bring them on at the plate."
# -0.58). A valid or ambiguous one is decoded again only when Whisper was unsure of it (mean below
# CLOSED_SURE; right transcripts had -0.08 to -0.56, misread ones -0.77 to -2.2) and replaced only
# by a hypothesis CLOSED_GAIN likelier: on 40 + 40 dev and held-out commands (clean, white 10 dB)
# with no gain required, the right switches gained 0.15-1.06 ("Big cup, no telephone." -> "Pick up
# the telephone.") but also three wrong ones 0.05-0.12 ("left of the plate" -> "left on the plate",
# "Grab the mug, the blue one." -> "Grab the mug. Then do one.").
CLOSED_BEAM = 5
CLOSED_HYPOTHESES = 3
CLOSED_MARGIN = 0.3
CLOSED_SURE = -0.45
CLOSED_GAIN = 0.13
# Skipped outright (no scoring, no decode) when the free decode itself was this sure of its words
# (mean token log-probability, ``Transcript.confidence``), command or not. Measured with the free
# decode memoised, en --limit 40, clean + white 10 dB, dev and held-out (160 transcripts): of 67
# second decodes, the 13 that changed a transcript all had free -0.29 or less, the 12 above -0.2
# (right commands such as "Pick up the red apple." at -0.06, sure no-commands such as "Pick up
# the table." at -0.08) changed nothing; gated at -0.2, 69 of the 160 cost nothing.
CLOSED_FREE_SURE = -0.2
# Fewer fallback temperatures than Whisper's six: on unclear audio each one is a
# full decode (a French sentence took 25 s with all six); two keep the
# hallucination escape at a bounded cost.
FALLBACK_TEMPERATURES = (0.0, 0.5)
SAMPLING_SEED = 0  # seed of the fallback temperature's sampling (see Recognizer._decode)
# A spoken command is at most ~4 words (English) or ~6 characters (Mandarin) a
# second; the cap stops "the, the, the, ..." loops long before Whisper's 448.
TOKENS_PER_SECOND = 10
# Character similarity (difflib ratio) between an echoed prompt sentence and the
# unprompted transcript above which the echo is believed.
COPY_SIMILARITY = 0.6
# A transcript this similar (difflib ratio) to a prompt sentence counts as an echo of it.
ECHO_SIMILARITY = 0.8
MAX_COMPRESSION_RATIO = 2.4  # as faster-whisper's compression_ratio_threshold
# Encoder window: None = Whisper's 30 s; a number = at least that many seconds,
# more if the speech is longer (CTranslate2 accepts shorter encoder inputs).
DEFAULT_WINDOW_SECONDS: float | None = None

# Spaces Whisper puts between Chinese words (segments joined with " "); kept between Latin words.
_CJK_GAP = re.compile(r"(?<=[\u3000-\u9fff\uff00-\uffef])\s+(?=[\u3000-\u9fff\uff00-\uffef])")

TranscriptStatus = Literal["ok", "no_speech", "unclear", "unsupported_language"]


@dataclass(frozen=True)
class Segment:
    start: float
    end: float
    text: str
    avg_logprob: float
    no_speech_prob: float
    tokens: int


@dataclass(frozen=True)
class Transcript:
    """What was said. ``confidence`` is the mean token probability (exp of the
    token-weighted mean log-probability), in [0, 1]. ``timings`` in seconds."""

    text: str
    language: str
    language_probability: float
    confidence: float
    timings: dict[str, float] = field(default_factory=dict)
    segments: tuple[Segment, ...] = ()
    status: TranscriptStatus = "ok"
    message: str = ""
    # Whisper's own words before the vocabulary correction, and what changed ((heard, replaced by), ...).
    raw_text: str = ""
    corrections: tuple[tuple[str, str], ...] = ()
    # Why the reading is doubted (status "unclear"): a rule name of doubt.py, else "".
    doubt: str = ""
    # What language detection heard, even when the language was forced: its top language and p.
    detected_language: str = ""
    detected_probability: float = 0.0

    @property
    def ok(self) -> bool:
        return self.status == "ok"

    def to_dict(self) -> dict[str, Any]:
        return {
            "text": self.text, "language": self.language,
            "language_probability": round(self.language_probability, 4),
            "confidence": round(self.confidence, 4), "status": self.status, "message": self.message,
            "raw_text": self.raw_text, "corrections": [list(c) for c in self.corrections],
            "doubt": self.doubt, "detected_language": self.detected_language,
            "detected_probability": round(self.detected_probability, 4),
            "timings": {k: round(v, 4) for k, v in self.timings.items()},
        }


def to_simplified(text: str) -> str:
    """Whisper writes Mandarin mostly in Traditional characters; downstream expects Simplified."""
    import opencc

    return opencc.OpenCC("t2s").convert(text)


_SENTENCE_END = re.compile(r"[.!?;。！？；]")
_NON_WORD = re.compile(r"[\W_]+", re.UNICODE)


def _normalise(text: str) -> str:
    return _NON_WORD.sub("", to_simplified(text).lower())


def _compression_ratio(text: str) -> float:
    """Whisper's own hallucination test: repetitive text compresses very well."""
    data = text.encode("utf-8")
    return len(data) / max(1, len(zlib.compress(data)))


def _copied_sentence(segments: list[Any], prompt: str) -> str | None:
    """The decoded text (normalised) when it repeats a prompt sentence, exactly or
    nearly ("把桌子放在它的左边" for the example "把桌子上的那个放在它的左边"), else None."""
    text = _normalise("".join(s.text for s in segments))
    if not text:
        return None
    for sentence in {_normalise(p) for p in _SENTENCE_END.split(prompt) if p.strip()}:
        if text == sentence or SequenceMatcher(None, text, sentence).ratio() >= ECHO_SIMILARITY:
            return text
    return None


@dataclass(frozen=True)
class _Reading:
    """One language's decode: corrected text, Whisper's text, and the parse status of the corrected text."""

    language: str
    text: str
    raw_text: str
    segments: tuple[Segment, ...]
    confidence: float
    corrections: tuple[tuple[str, str], ...] = ()
    status: str = "unparsed"
    command: Any = None


def _unknown_real_object(reading: _Reading) -> bool:
    """Rejected because the object is a real word the library lacks ("teapot", 锤子):
    the user said an unknown object; no other reading should turn it into a known one."""
    command = reading.command
    if command is None or command.status != "rejected" or command.target.object_names:
        return False
    head = command.target.head.strip()
    if not head:
        return False
    from saygrasp.speech.correction import english_words, mandarin_words

    if reading.language == "zh":
        return head in mandarin_words()
    words = english_words()
    return all(w in words for w in head.lower().split())


def _words_of(text: str) -> list[str]:
    return re.findall(r"[a-z]+", text.lower())


def _without_commas(text: str) -> str:
    return re.sub(r"\s*,\s*", " ", text).strip()


def _no_command(reading: _Reading) -> bool:
    """The parser rejected the transcript (an ambiguous one is a fair question, kept),
    and not because of an unknown object said plainly."""
    return reading.status in ("rejected", "unparsed") and not _unknown_real_object(reading)


def _plausible_command(reading: _Reading) -> bool:
    """A second guess (the other language, the n-best) is taken only if it parses as a
    command about a named object ("the one on the left" is no second guess) with at
    most one word corrected: noise corrected into objects is no command."""
    from saygrasp.core.lexicon import WILDCARD_HEADS_EN, WILDCARD_HEADS_ZH

    command = reading.command
    return (reading.status == "ok" and len(reading.corrections) <= 1 and command is not None
            and command.target.head not in WILDCARD_HEADS_EN | WILDCARD_HEADS_ZH)


def _sounds_alike_en(heard: str, text: str) -> bool:
    """Whether each run of words ``text`` puts in place of ``heard``'s sounds like it
    (``candidates.SWAP_DISTANCE``); words only added or dropped are not compared."""
    from saygrasp.speech.candidates import SWAP_DISTANCE
    from saygrasp.speech.correction import sound_distance_en

    a, b = _words_of(heard), _words_of(text)
    return all(sound_distance_en(" ".join(a[i1:i2]), " ".join(b[j1:j2])) <= SWAP_DISTANCE
               for op, i1, i2, j1, j2 in SequenceMatcher(None, a, b, autojunk=False).get_opcodes() if op == "replace")


def _generic_words(text: str) -> int:
    """How many words of ``text`` name no object ("one", "thing", "it"): the parser's wildcard heads and
    the object pronouns ("that" / "this" are mostly determiners: "take that red ball")."""
    from saygrasp.core.lexicon import WILDCARD_HEADS_EN

    generic = WILDCARD_HEADS_EN | {"it", "them"}
    return sum(w in generic for w in re.findall(r"[a-z]+", text.lower()))


def prompt_for_language(prompt: str | Mapping[str, str] | None, language: str) -> str | None:
    """The prompt for one language: a mapping's entry for it, or the one prompt given."""
    return prompt.get(language) if isinstance(prompt, Mapping) else prompt


class Recognizer:
    """Lazy-loading Whisper recogniser. ``model``: a model folder, a model name
    in the local Hugging Face cache, or None for the packaged base weights."""

    def __init__(
        self,
        model: str | os.PathLike | None = None,
        device: str = "cpu",
        compute_type: str = "int8",
        cpu_threads: int = DEFAULT_CPU_THREADS,
        beam_size: int | None = None,
        window_seconds: float | None = DEFAULT_WINDOW_SECONDS,
        rescore: bool = True,
        acoustic: bool = True,
        closed: bool = True,
        widen_in_noise: bool = True,
        polarity: bool = True,
    ) -> None:
        self.model_spec = model
        self.device = device
        self.compute_type = compute_type
        self.cpu_threads = cpu_threads
        self.beam_size = beam_size
        self.window_seconds = window_seconds
        self.rescore = rescore  # n-best rescoring by the parser (needs the library)
        self.acoustic = acoustic  # sound-alike alternatives scored by Whisper (needs the library)
        self.closed = closed  # a second, vocabulary-only decode (needs the library; closed.py)
        self.widen_in_noise = widen_in_noise  # a noisy recording's speech span is widened (frontend.py)
        self.polarity = polarity  # a negation lost or added at a clause boundary is asked about (polarity.py)
        self._model: Any = None
        self._correctors: dict[Any, tuple[Any, Any]] = {}  # per library: corrector, candidate generator
        self.resolved: ResolvedModel | None = None
        self.load_seconds = 0.0

    @property
    def model(self) -> Any:
        if self._model is None:
            self._model = self._load()
        return self._model

    def _load(self) -> Any:
        t0 = time.perf_counter()
        resolved = resolve_model(self.model_spec)
        from faster_whisper import WhisperModel

        try:
            model = WhisperModel(
                resolved.model,
                device=self.device,
                compute_type=self.compute_type,
                cpu_threads=self.cpu_threads,
                num_workers=1,
                local_files_only=True,  # never download at run time
            )
        except Exception as err:  # CTranslate2 / HF errors have no common base class
            first = str(err).splitlines()[0][:160] if str(err) else type(err).__name__
            raise ModelError(f"cannot load Whisper model {resolved.model!r}: {first}", INSTALL_FIX) from None
        from saygrasp.speech.tokens import repair_tokenizer

        model.hf_tokenizer = repair_tokenizer(model.hf_tokenizer)  # the shipped one splits " the" (tokens.py)
        self.resolved = resolved
        self.load_seconds = time.perf_counter() - t0
        log.info("loaded Whisper %s (%s) in %.2f s", resolved.model, resolved.source, self.load_seconds)
        return model

    def _window_frames(self, content_frames: int) -> int:
        """Mel frames the encoder sees: the whole 30 s window, or the speech rounded up to whole seconds."""
        full = self.model.feature_extractor.nb_max_frames
        if self.window_seconds is None:
            return full
        fps = self.model.feature_extractor.sampling_rate // self.model.feature_extractor.hop_length
        need = max(int(self.window_seconds * fps), int(np.ceil(content_frames / fps)) * fps)
        return min(full, need)

    def _encode(self, samples: np.ndarray) -> tuple[np.ndarray, Any]:
        """Mel features and one encoder pass over them, shared by language detection and decoding.

        faster-whisper's own ``transcribe`` encodes twice when it detects the
        language (once to detect, once to decode) and always pads to 30 s; the
        encoder is most of the cost, so this is where the time goes.
        """
        model = self.model
        features = model.feature_extractor(samples)
        n = self._window_frames(features.shape[-1] - 1)
        window = np.zeros((features.shape[0], n), dtype=np.float32)
        m = min(n, features.shape[-1])
        window[:, :m] = features[:, :m]
        return features, model.encode(window)

    def _detect(self, encoder_output: Any) -> tuple[str, float, dict[str, float]]:
        """(best of en/zh, its probability, all language probabilities)."""
        results = self.model.model.detect_language(encoder_output)[0]
        probs = {token[2:-2]: float(p) for token, p in results}
        p_en, p_zh = probs.get("en", 0.0), probs.get("zh", 0.0)
        best = "zh" if p_zh >= ZH_OVER_EN * p_en and p_zh > 0 else "en"
        return best, probs.get(best, 0.0), probs

    def _decode(self, features: np.ndarray, encoder_output: Any, language: str, initial_prompt: str | None) -> list[Any]:
        """Decode with faster-whisper's segment loop (temperature fallback, no-speech check) on our encoding."""
        seconds = features.shape[-1] / 100.0  # 100 mel frames a second
        max_new_tokens = int(TOKENS_PER_SECOND * seconds) + 16
        import ctranslate2
        from faster_whisper.tokenizer import Tokenizer
        from faster_whisper.transcribe import TranscriptionOptions, get_suppressed_tokens

        model = self.model
        tokenizer = Tokenizer(model.hf_tokenizer, model.model.is_multilingual, task="transcribe", language=language)
        options = TranscriptionOptions(
            beam_size=self.beam_size or DEFAULT_BEAM_SIZE[language], best_of=5, patience=1.0, length_penalty=1.0, repetition_penalty=1.0,
            no_repeat_ngram_size=0, log_prob_threshold=-1.0, no_speech_threshold=0.6,
            compression_ratio_threshold=2.4, condition_on_previous_text=False, prompt_reset_on_temperature=0.5,
            temperatures=list(FALLBACK_TEMPERATURES), initial_prompt=initial_prompt or None, prefix=None,
            suppress_blank=True, suppress_tokens=get_suppressed_tokens(tokenizer, [-1]),
            without_timestamps=True, max_initial_timestamp=1.0, word_timestamps=False,
            prepend_punctuations="\"'“¿([{-", append_punctuations="\"'.。,，!！?？:：”)]}、",
            multilingual=False, max_new_tokens=max_new_tokens, clip_timestamps="0",
            hallucination_silence_threshold=None, hotwords=None,
        )
        # The fallback temperature samples; a fixed seed makes one recording read the same way in every
        # run and process (CTranslate2's generator is otherwise seeded from the clock).
        ctranslate2.set_random_seed(SAMPLING_SEED)
        return list(model.generate_segments(features, tokenizer, options, False, encoder_output))

    def _read(self, features: np.ndarray, encoder_output: Any, language: str, initial_prompt: str | None) -> _Reading:
        """Decode in one language (prompt echo checked), text joined and normalised."""
        raw = self._decode(features, encoder_output, language, initial_prompt)
        copied = _copied_sentence(raw, initial_prompt) if initial_prompt else None
        if copied is not None:
            # An unsure decoder can echo an example sentence of the prompt, which
            # would be a confident wrong command. Decode without the prompt: if that
            # hears roughly the same sentence the user really said it; if not,
            # the unprompted (honest, if imperfect) transcript is kept.
            plain = self._decode(features, encoder_output, language, None)
            similarity = SequenceMatcher(None, copied, _normalise("".join(s.text for s in plain))).ratio()
            if similarity < COPY_SIMILARITY:
                log.info("transcript echoed the prompt (similarity %.2f without it); using the unprompted one", similarity)
                raw = plain
        segments = tuple(
            Segment(s.start, s.end, s.text.strip(), float(s.avg_logprob), float(s.no_speech_prob), len(s.tokens))
            for s in raw
        )
        text = " ".join(s.text for s in segments if s.text).strip()
        if language == "zh":
            text = _CJK_GAP.sub("", to_simplified(text))
        n_tokens = sum(s.tokens for s in segments)
        confidence = math.exp(sum(s.avg_logprob * s.tokens for s in segments) / n_tokens) if n_tokens else 0.0
        return _Reading(language, text, text, segments, confidence)

    def _alternatives(self, features: np.ndarray, encoder_output: Any, language: str,
                      initial_prompt: str | None) -> list[tuple[_Reading, float]]:
        """The beam's n best transcripts with their mean token log-probability, best first."""
        from faster_whisper.tokenizer import Tokenizer
        from faster_whisper.transcribe import get_suppressed_tokens

        model = self.model
        tokenizer = Tokenizer(model.hf_tokenizer, model.model.is_multilingual, task="transcribe", language=language)
        seconds = features.shape[-1] / 100.0
        result = self._beam(tokenizer, features, encoder_output, initial_prompt, N_BEST, N_BEST,
                            get_suppressed_tokens(tokenizer, [-1]))
        out = []
        for ids, score in zip(result.sequences_ids, result.scores):
            text = tokenizer.decode(ids).strip()
            if language == "zh":
                text = _CJK_GAP.sub("", to_simplified(text))
            avg_logprob = score * len(ids) / (len(ids) + 1)
            segment = Segment(0.0, seconds, text, float(avg_logprob), 0.0, len(ids))
            out.append((_Reading(language, text, text, (segment,), math.exp(avg_logprob)), float(avg_logprob)))
        return out

    def _rescore(self, reading: _Reading, features: np.ndarray, encoder_output: Any, prompt_text: str | None,
                 library: Any) -> _Reading:
        """When the transcript is no command, take the likeliest of the beam's n best that is one.

        Only hypotheses nearly as likely as the beam's best (``N_BEST_MARGIN``
        in mean token log-probability) are considered, so an unlikely reading
        is never preferred just because it parses.
        """
        if library is None or not _no_command(reading) or not reading.text:
            return reading
        alternatives = self._alternatives(features, encoder_output, reading.language, prompt_text)
        if not alternatives:
            return reading
        top = alternatives[0][1]
        for alt, logprob in alternatives:
            if logprob < top - N_BEST_MARGIN:
                break
            if _copied_sentence(list(alt.segments), prompt_text or "") is not None:
                continue  # a prompt echo is no reading of the audio
            finished = self._finish_reading(alt, library)
            if _plausible_command(finished):
                log.info("n-best: %r reads as a command where %r did not", finished.text, reading.text)
                return finished
        return reading

    def _acoustic_rescore(self, reading: _Reading, features: np.ndarray, encoder_output: Any, library: Any,
                          prompt_text: str | None = None) -> _Reading:
        """Sound-alike alternatives of the transcript that parse as other commands, scored by
        Whisper on this audio; the likeliest replaces the transcript (``rescoring.py``). A swap between
        two words the decode's prompt (``prompt_text``) both lists must also hold after that prompt."""
        if (library is None or reading.language not in ACOUSTIC_LANGUAGES or not reading.text
                or _compression_ratio(reading.text) > MAX_COMPRESSION_RATIO):
            return reading
        from faster_whisper.tokenizer import Tokenizer

        from saygrasp.language import parse
        from saygrasp.speech.acoustic import score_texts
        from saygrasp.speech.rescoring import choose, unknown_object_prior
        from saygrasp.speech.vocabulary import EXAMPLES_ZH, SCORING_EXAMPLES_EN

        language = reading.language
        model = self.model
        tokenizer = Tokenizer(model.hf_tokenizer, model.model.is_multilingual, task="transcribe", language=language)
        prefix = tokenizer.encode(" " + (EXAMPLES_ZH if language == "zh" else SCORING_EXAMPLES_EN))
        content = features.shape[-1] - 1
        # The transcript's own tokens first: only words Whisper was unsure of get alternatives
        # (a sure, clean command costs this one pass and nothing more). The cheap passes go
        # without the prefix (it doubles each text's length); the full-window check has it.
        # A reading refused for an object the library lacks gets alternatives for every word:
        # Whisper can be fairly sure of a wrong common word ("foam" for "phone": 0.57).
        own = score_texts(model, encoder_output, content, tokenizer, [reading.text])[0]
        refused_object = unknown_object_prior(reading.command) < 0
        candidates = self._generator(library, language).candidates(
            reading.text, None if refused_object else lambda start, end: own.min_prob(start, end) < UNSURE_PROB)
        if refused_object:
            # ... and only readings in the command vocabulary may replace it: "T-boss" (for "teapot",
            # white noise 10 dB) must not become "T-box", which grounds to a box through its last word.
            known = self._corrector(library).known_en
            candidates = [c for c in candidates if all(known(w) for w in _words_of(c))]
        if not candidates:
            return reading

        def score(texts: list[str]) -> list[float]:  # window cut to the speech: cheap, proposes
            rest = [s.logprob for s in score_texts(model, encoder_output, content, tokenizer, texts[1:])]
            return [own.logprob, *rest]  # texts[0] is the transcript, scored above

        def verify(texts: list[str]) -> list[float]:  # the whole 30 s window, as Whisper decodes: decides
            return [s.logprob for s in score_texts(model, encoder_output, content, tokenizer, texts, prefix, None)]

        def confirm(original: str, text: str, margin: float) -> bool:
            ok, after_prompt = self._wins_after_prompt(original, text, prompt_text, encoder_output, content, tokenizer)
            if after_prompt is not None:
                log.info("acoustic rescoring: %r vs %r: %+.2f after the examples, %+.2f after the prompt",
                         text, original, margin, after_prompt)
            return ok

        best = choose(reading.text, reading.command, candidates, score,
                      lambda text: parse(text, library, language=language), library, verify, confirm)
        if best is None:
            return reading
        log.info("acoustic rescoring: %r fits the audio better than %r", best.text, reading.text)
        changes = reading.corrections + ((reading.text, best.text),)
        return _Reading(reading.language, best.text, reading.raw_text, reading.segments, reading.confidence,
                        changes, best.command.status, best.command)

    def _wins_after_prompt(self, original: str, text: str, prompt_text: str | None, encoder_output: Any,
                           content: int, tokenizer: Any) -> tuple[bool, float | None]:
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
        from saygrasp.speech.acoustic import score_texts

        swapped = set(_words_of(original)) ^ set(_words_of(text))
        if not swapped or not swapped <= set(_words_of(prompt_text or "")):
            return True, None
        model = self.model
        prompt = tokenizer.encode(" " + prompt_text.strip())[-(model.max_length // 2 - 1):]
        a, b = (s.logprob for s in score_texts(model, encoder_output, content, tokenizer, [original, text], prompt, None))
        return b - a >= 0, b - a

    def _closed_hypotheses(self, features: np.ndarray, encoder_output: Any, prompt_text: str | None,
                           library: Any) -> list[str]:
        """The vocabulary-only beam decode's texts (``closed.py``), best first, same prompt as the free decode."""
        from faster_whisper.tokenizer import Tokenizer

        model = self.model
        tokenizer = Tokenizer(model.hf_tokenizer, model.model.is_multilingual, task="transcribe", language="en")
        closed = self._closed_words(library, tokenizer)
        result = self._beam(tokenizer, features, encoder_output, prompt_text, CLOSED_BEAM, CLOSED_HYPOTHESES,
                            list(closed.suppressed))
        return [tokenizer.decode(ids).strip() for ids in result.sequences_ids]

    def _beam(self, tokenizer: Any, features: np.ndarray, encoder_output: Any, prompt_text: str | None,
              beam: int, hypotheses: int, suppress_tokens: list[int]) -> Any:
        """One beam decode on the encoder output already computed, after the prompt, no timestamps,
        at most as many tokens as speech this long can hold."""
        model = self.model
        previous = tokenizer.encode(" " + prompt_text.strip()) if prompt_text else []
        prompt = model.get_prompt(tokenizer, previous, without_timestamps=True)
        seconds = features.shape[-1] / 100.0
        max_length = min(model.max_length, len(prompt) + int(TOKENS_PER_SECOND * seconds) + 16)
        return model.model.generate(
            encoder_output, [prompt], beam_size=beam, num_hypotheses=hypotheses, return_scores=True,
            length_penalty=1.0, max_length=max_length, suppress_blank=True, suppress_tokens=suppress_tokens,
        )[0]

    def _closed_vocabulary(self, reading: _Reading, features: np.ndarray, encoder_output: Any,
                           prompt_text: str | None, library: Any) -> _Reading:
        """The vocabulary-only decode's likeliest hypothesis that parses as a command about a named
        object replaces the transcript when Whisper, scoring both texts on the whole window after the
        prompt's example sentences, finds it about as likely per token (``CLOSED_MARGIN``) where the
        transcript is no command, or clearly likelier (``CLOSED_GAIN``) where it is one that Whisper
        itself was unsure of (mean below ``CLOSED_SURE``); a sure command is kept without the decode, and
        a transcript the free decode was sure of (``CLOSED_FREE_SURE``) costs nothing here at all."""
        if library is None or reading.language != "en" or not reading.text or _unknown_real_object(reading):
            return reading
        if reading.confidence >= math.exp(CLOSED_FREE_SURE):
            return reading  # Whisper was sure of its words: nothing to decode again (CLOSED_FREE_SURE)
        from faster_whisper.tokenizer import Tokenizer

        from saygrasp.speech.acoustic import score_texts
        from saygrasp.speech.rescoring import slot_key
        from saygrasp.speech.vocabulary import EXAMPLES_EN

        model = self.model
        tokenizer = Tokenizer(model.hf_tokenizer, model.model.is_multilingual, task="transcribe", language="en")
        content = features.shape[-1] - 1
        prefix = tokenizer.encode(" " + EXAMPLES_EN)

        def exact(texts: list[str]) -> list[float]:  # mean token log p on the whole window, as Whisper decodes
            return [s.mean for s in score_texts(model, encoder_output, content, tokenizer, texts, prefix, None)]

        # The transcript's evidence is Whisper's own words, before the vocabulary correction
        # (a corrected text, "hand me" for "Handle", scores badly and would lose to anything).
        heard = [reading.text] if reading.raw_text in ("", reading.text) else [reading.text, reading.raw_text]
        # The restricted decode cannot write commas, and a comma costs Whisper's own words
        # probability: "Pick up the red apple, left of the mug." scored -0.67 and lost to
        # "... left on the mug." (-0.30). Compare like with like.
        heard += [t for t in dict.fromkeys(_without_commas(h) for h in heard) if t not in heard]
        no_command = _no_command(reading)
        own = None
        if not no_command:
            # One text at a time: the first that Whisper is sure of ends it (a batch costs the same
            # per text), and the rest would not change the answer.
            scores = []
            for h in heard:
                scores += exact([h])
                if scores[-1] >= CLOSED_SURE:
                    return reading
            own = max(scores)
        closed = self._closed_words(library, tokenizer)
        base_key = slot_key(reading.command)
        for text in self._closed_hypotheses(features, encoder_output, prompt_text, library):
            if (not closed.only_known(text) or _normalise(text) == _normalise(reading.text)
                    or _compression_ratio(text) > MAX_COMPRESSION_RATIO):
                continue
            candidate = self._finish_reading(_Reading("en", text, text, reading.segments, reading.confidence), library)
            key = slot_key(candidate.command)
            if (not _plausible_command(candidate) or key == base_key
                    or _generic_words(text) > _generic_words(reading.raw_text)):
                continue  # the restricted decode fills spans it cannot read with "one", "it": no reading
            if not no_command and key[2:] == base_key[2:]:
                # Only the verb differs ("Trump, the long spoon." corrected to "grab", decoded as
                # "Drop"): twice measured, both wrong; the verb is the correction's call.
                continue
            if not no_command and not _sounds_alike_en(reading.raw_text or reading.text, text):
                # A command Whisper wrote is only re-read where the new words sound like the old
                # ("ball" / "bowl"): espeak's "Give me the banana." decoded as "Give me the man."
                # (the toy figure's "toy man") scored likelier per token on an AMD CPU (oneDNN;
                # docs/benchmarks.md, speech, session 9): a different object, not a mishearing.
                continue
            if own is None:
                *scores, alt = exact([*heard, text])
                own = max(scores)
            else:
                alt = exact([text])[0]
            log.info("closed vocabulary: %r %.3f vs %r %.3f", text, alt, reading.text, own)
            if alt >= own + (-CLOSED_MARGIN if no_command else CLOSED_GAIN):
                if not self._wins_after_prompt(reading.text, text, prompt_text, encoder_output, content, tokenizer)[0]:
                    log.info("closed vocabulary: %r loses to %r after the prompt", text, reading.text)
                    break
                changes = reading.corrections + ((reading.text, text),)
                return _Reading("en", text, reading.raw_text, reading.segments, reading.confidence, changes,
                                candidate.status, candidate.command)
            break  # the likeliest command among the hypotheses was not likely enough; the rest are less so
        return reading

    def _closed_words(self, library: Any, tokenizer: Any) -> Any:
        from saygrasp.speech.closed import ClosedVocabulary

        key = ("closed", id(library))
        if self._correctors.get(key, (None, None))[0] is not library:
            self._correctors[key] = (library, ClosedVocabulary.build(self.model.hf_tokenizer, tokenizer.eot, library))
        return self._correctors[key][1]

    def _generator(self, library: Any, language: str) -> Any:
        from saygrasp.speech.candidates import CandidateGenerator, MandarinCandidateGenerator

        key = (language, id(library))
        if self._correctors.get(key, (None, None))[0] is not library:
            make = MandarinCandidateGenerator if language == "zh" else CandidateGenerator
            self._correctors[key] = (library, make(library))
        return self._correctors[key][1]

    def _corrector(self, library: Any) -> Any:
        from saygrasp.speech.correction import TranscriptCorrector

        key = id(library)
        if self._correctors.get(key, (None, None))[0] is not library:
            self._correctors[key] = (library, TranscriptCorrector(library))
        return self._correctors[key][1]

    def prepare(self, library: Any) -> None:
        """Load what the first command would otherwise wait for: the model, the
        library's correction vocabulary and the word lists (~1-3 s once)."""
        from saygrasp.speech.correction import characters_by_syllable, english_words, mandarin_words

        _ = self.model
        self._corrector(library)
        for language in ACOUSTIC_LANGUAGES:
            self._generator(library, language)
        if self.closed:
            from faster_whisper.tokenizer import Tokenizer

            self._closed_words(library, Tokenizer(self.model.hf_tokenizer, True, task="transcribe", language="en"))
        english_words()
        mandarin_words()
        characters_by_syllable()  # Mandarin homophones of real nouns (~1 s once)

    def _finish_reading(self, reading: _Reading, library: Any) -> _Reading:
        """Sound-alike correction against the library's command vocabulary, and the parse it gives."""
        if library is None or not reading.text or _compression_ratio(reading.text) > MAX_COMPRESSION_RATIO:
            return reading
        correction = self._corrector(library).correct(reading.text, reading.language)
        from saygrasp.language import parse

        command = parse(correction.text, library, language=reading.language)
        return _Reading(reading.language, correction.text, reading.text, reading.segments, reading.confidence,
                        correction.changes, command.status, command)

    def transcribe(
        self,
        audio: Audio | str | os.PathLike,
        prompt: str | Mapping[str, str] | None = None,
        language: str | None = None,
        library: Any = None,
    ) -> Transcript:
        """Transcribe one command.

        ``prompt``: a Whisper initial prompt, or a mapping language -> prompt
        (``vocabulary_prompts(library)``) applied after detection.
        ``language``: "en" or "zh" to skip detection.
        ``library``: the object library (default: the one ``vocabulary_prompts``
        was built from). With it the transcript is corrected against the
        command vocabulary (``Transcript.raw_text`` keeps Whisper's words), and
        when English and Mandarin are both plausible both are decoded and the
        one that reads as a command wins.
        """
        if library is None:
            library = getattr(prompt, "library", None)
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
        features, encoder_output = self._encode(samples)
        timings["encode"] = time.perf_counter() - t
        language_probability = 1.0
        other: str | None = None  # the other supported language, when it is plausible too
        forced = language
        # Detection runs even for a forced language (one decoder step on the encoding already made):
        # a flag the speech contradicts is not followed silently (doubt.doubt_language).
        best, best_p, probs = self._detect(encoder_output)
        top, top_p = max(probs.items(), key=lambda kv: kv[1])
        detection = (top, top_p)
        if language is None:
            language, language_probability = best, best_p
            if top not in SUPPORTED_LANGUAGES and top_p >= OTHER_LANGUAGE_MIN_PROB and language_probability < SUPPORTED_MIN_PROB:
                # Espeak-like or accented Mandarin is often taken for Thai, Vietnamese...: with
                # the library, the best supported language is still tried and kept only if its
                # transcript reads as a command.
                best = max(SUPPORTED_LANGUAGES, key=lambda lang: probs.get(lang, 0.0))
                if library is not None and probs.get(best, 0.0) >= LAST_RESORT_MIN_PROB:
                    reading = self._finish_reading(
                        self._read(features, encoder_output, best, prompt.get(best) if isinstance(prompt, Mapping) else prompt),
                        library)
                    if _plausible_command(reading):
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
            ratio = probs.get("zh", 0.0) / max(probs.get("en", 0.0), 1e-9)
            if library is not None and SECOND_LANGUAGE_RATIO[0] <= ratio <= SECOND_LANGUAGE_RATIO[1]:
                other = "en" if language == "zh" else "zh"

        def prompt_for(lang: str) -> str | None:
            return prompt_for_language(prompt, lang)

        t = time.perf_counter()
        reading = self._finish_reading(self._read(features, encoder_output, language, prompt_for(language)), library)
        # The detected language's transcript is no command: first the other language's
        # reading (when that language is plausible too; Whisper's language ID is
        # unreliable on short, synthetic or accented commands), then the detected
        # language's n-best. Each is kept only if it reads as a command.
        if other is not None and _no_command(reading):
            alternative = self._finish_reading(self._read(features, encoder_output, other, prompt_for(other)), library)
            if _plausible_command(alternative):
                log.info("language %s read as no command (%r); %s reads as one (%r)", language, reading.text,
                         other, alternative.text)
                reading = alternative
                language_probability = probs.get(other, 0.0)
        if self.rescore:
            reading = self._rescore(reading, features, encoder_output, prompt_for(reading.language), library)
        if self.closed:
            t_closed = time.perf_counter()
            reading = self._closed_vocabulary(reading, features, encoder_output, prompt_for(reading.language), library)
            timings["closed"] = time.perf_counter() - t_closed
        if self.acoustic:
            t_acoustic = time.perf_counter()
            reading = self._acoustic_rescore(reading, features, encoder_output, library, prompt_for(reading.language))
            timings["acoustic"] = time.perf_counter() - t_acoustic
        polarity = None
        if self.polarity:
            t_polarity = time.perf_counter()
            polarity = self._polarity(reading, encoder_output, features.shape[-1] - 1, library)
            timings["polarity"] = time.perf_counter() - t_polarity
        timings["decode"] = time.perf_counter() - t
        return self._transcript(reading, language_probability, timings, t0, speech_seconds, audio,
                                prompt_for(reading.language), forced, detection, polarity)

    def _polarity(self, reading: _Reading, encoder_output: Any, content: int, library: Any) -> Any:
        """A reading that differs from the final one only by an exclusion marker and asks for another
        object, scored about as likely on this audio (polarity.py): the ReadingDoubt, else None.
        Scored as the vocabulary-only decode's check scores: mean token log p on the whole window,
        after the example sentences."""
        from saygrasp.speech import polarity

        if (library is None or not reading.text or reading.command is None
                or reading.language not in polarity.POLARITY_LANGUAGES):
            return None
        from faster_whisper.tokenizer import Tokenizer

        from saygrasp.language import parse
        from saygrasp.speech.acoustic import score_texts
        from saygrasp.speech.vocabulary import EXAMPLES_EN, EXAMPLES_ZH

        model = self.model
        language = reading.language
        tokenizer = Tokenizer(model.hf_tokenizer, model.model.is_multilingual, task="transcribe", language=language)
        prefix = tokenizer.encode(" " + (EXAMPLES_ZH if language == "zh" else EXAMPLES_EN))

        def score(texts: list[str]) -> list[float]:
            return [s.mean for s in score_texts(model, encoder_output, content, tokenizer, texts, prefix, None)]

        def propose(texts: list[str]) -> list[float]:  # the window cut to the speech, no prefix: ranks only
            return [s.mean for s in score_texts(model, encoder_output, content, tokenizer, texts)]

        check = polarity.check_polarity([reading.text, reading.raw_text], reading.command, language,
                                        lambda text: parse(text, library, language=language), score, propose)
        log.info("polarity check: %d texts scored, gap %.3f", check.scored, check.gap)
        return check.doubt(polarity.NEGATION_MARGIN)

    @staticmethod
    def _transcript(reading: _Reading, language_probability: float, timings: dict[str, float], t0: float,
                    speech_seconds: float, audio: Audio | None = None, prompt_text: str | None = None,
                    forced: str | None = None, detection: tuple[str, float] = ("", 0.0),
                    polarity: Any = None) -> Transcript:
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
        return Transcript(text, language, language_probability, confidence, timings, segments, **extra)
