"""Whisper through faster-whisper (CTranslate2), offline: the model, one encoding of a recording, and
what is done on that encoding (language detection, the segment decode, a beam decode, text scoring).

The mel features are encoded once and that encoding serves both language detection and decoding
(faster-whisper's ``transcribe`` encodes twice when it detects the language, and always pads to
30 s; the encoder is most of the cost). faster-whisper and CTranslate2 are imported where they are
used: together they take ~3 s to import, which `saygrasp parse` and the other subcommands that
never hear audio should not pay.
"""

from __future__ import annotations

import logging
import os
import time
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from saygrasp.core.errors import ModelError
from saygrasp.speech.acoustic import MARGIN_FRAMES, TextScore, score_texts
from saygrasp.speech.model_files import INSTALL_FIX, ResolvedModel, resolve_model
from saygrasp.speech.tokens import repair_tokenizer

if TYPE_CHECKING:
    import ctranslate2
    from ctranslate2.models import WhisperGenerationResult
    from faster_whisper import WhisperModel
    from faster_whisper.tokenizer import Tokenizer
    from faster_whisper.transcribe import Segment as WhisperSegment

log = logging.getLogger(__name__)

# Beam per language: on 24 espeak commands each, beam 5 cut Mandarin CER from
# 0.56 to 0.40 (slot accuracy 21 % -> 38 %) but did not help English (WER 0.17
# either way), so English keeps the cheaper greedy decode.
DEFAULT_BEAM_SIZE = {"en": 1, "zh": 5}
# Whisper's language ID leans to English. On 40 espeak commands per language
# the ratio p(zh) / p(en) was <= 0.0026 for 90 % of clean English commands (one
# outlier at 0.2) and >= 0.01 for every Mandarin one (median 1.0). zh wins at
# p(zh) >= 0.2 p(en): a lower bar (0.03) kept 80 % instead of 62 % of clean
# Mandarin but moved English at 10 dB white noise from 98 % to 90 % detected
# (slot accuracy 45 -> 40 %) while Mandarin slot accuracy barely moved
# (17.5 -> 20 %). Pass language= when the speaker's language is known.
ZH_OVER_EN = 0.2
# Fewer fallback temperatures than Whisper's six: on unclear audio each one is a
# full decode (a French sentence took 25 s with all six); two keep the
# hallucination escape at a bounded cost.
FALLBACK_TEMPERATURES = (0.0, 0.5)
SAMPLING_SEED = 0  # seed of the fallback temperature's sampling (see Encoding.decode)
# A spoken command is at most ~4 words (English) or ~6 characters (Mandarin) a
# second; the cap stops "the, the, the, ..." loops long before Whisper's 448.
TOKENS_PER_SECOND = 10
MEL_FRAMES_PER_SECOND = 100


def load_whisper(spec: str | os.PathLike | None, device: str, compute_type: str,
                 cpu_threads: int) -> tuple[WhisperModel, ResolvedModel]:
    """The Whisper model from local files only (never downloaded at run time), its tokenizer repaired."""
    t0 = time.perf_counter()
    resolved = resolve_model(spec)
    from faster_whisper import WhisperModel

    try:
        model = WhisperModel(
            resolved.model,
            device=device,
            compute_type=compute_type,
            cpu_threads=cpu_threads,
            num_workers=1,
            local_files_only=True,  # never download at run time
        )
    except Exception as err:  # CTranslate2 / HF errors have no common base class
        first = str(err).splitlines()[0][:160] if str(err) else type(err).__name__
        raise ModelError(f"cannot load Whisper model {resolved.model!r}: {first}", INSTALL_FIX) from None
    model.hf_tokenizer = repair_tokenizer(model.hf_tokenizer)  # the shipped one splits " the" (tokens.py)
    log.info("loaded Whisper %s (%s) in %.2f s", resolved.model, resolved.source, time.perf_counter() - t0)
    return model, resolved


def tokenizer_for(model: WhisperModel, language: str) -> Tokenizer:
    from faster_whisper.tokenizer import Tokenizer

    return Tokenizer(model.hf_tokenizer, model.model.is_multilingual, task="transcribe", language=language)


def window_frames(model: WhisperModel, content_frames: int, window_seconds: float | None) -> int:
    """Mel frames the encoder sees: the whole 30 s window, or the speech rounded up to whole seconds."""
    full = model.feature_extractor.nb_max_frames
    if window_seconds is None:
        return full
    fps = model.feature_extractor.sampling_rate // model.feature_extractor.hop_length
    need = max(int(window_seconds * fps), int(np.ceil(content_frames / fps)) * fps)
    return min(full, need)


def encode(model: WhisperModel, samples: np.ndarray, window_seconds: float | None) -> Encoding:
    """Mel features and one encoder pass over them, shared by language detection and every decode."""
    features = model.feature_extractor(samples)
    n = window_frames(model, features.shape[-1] - 1, window_seconds)
    window = np.zeros((features.shape[0], n), dtype=np.float32)
    m = min(n, features.shape[-1])
    window[:, :m] = features[:, :m]
    return Encoding(model, features, model.encode(window))


@dataclass(frozen=True)
class Encoding:
    """One recording's mel ``features`` and the encoder's ``output`` on them (shape [1, 1500, d])."""

    model: WhisperModel
    features: np.ndarray
    output: ctranslate2.StorageView

    @property
    def content(self) -> int:
        """Mel frames of the recording itself (the window's padding not counted)."""
        return self.features.shape[-1] - 1

    @property
    def seconds(self) -> float:
        return self.features.shape[-1] / MEL_FRAMES_PER_SECOND

    def tokenizer(self, language: str) -> Tokenizer:
        return tokenizer_for(self.model, language)

    def detect(self) -> tuple[str, float, dict[str, float]]:
        """(best of en/zh, its probability, all language probabilities)."""
        results = self.model.model.detect_language(self.output)[0]
        probs = {token[2:-2]: float(p) for token, p in results}
        p_en, p_zh = probs.get("en", 0.0), probs.get("zh", 0.0)
        best = "zh" if p_zh >= ZH_OVER_EN * p_en and p_zh > 0 else "en"
        return best, probs.get(best, 0.0), probs

    def decode(self, language: str, initial_prompt: str | None, beam_size: int | None) -> list[WhisperSegment]:
        """Decode with faster-whisper's segment loop (temperature fallback, no-speech check) on this encoding."""
        max_new_tokens = int(TOKENS_PER_SECOND * self.seconds) + 16
        import ctranslate2
        from faster_whisper.transcribe import TranscriptionOptions, get_suppressed_tokens

        model = self.model
        tokenizer = self.tokenizer(language)
        options = TranscriptionOptions(
            beam_size=beam_size or DEFAULT_BEAM_SIZE[language], best_of=5, patience=1.0, length_penalty=1.0, repetition_penalty=1.0,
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
        return list(model.generate_segments(self.features, tokenizer, options, False, self.output))

    def beam(self, tokenizer: Tokenizer, prompt_text: str | None, beam: int, hypotheses: int,
             suppress_tokens: list[int]) -> WhisperGenerationResult:
        """One beam decode on this encoding, after the prompt, no timestamps, at most as many tokens as
        speech this long can hold."""
        model = self.model
        previous = tokenizer.encode(" " + prompt_text.strip()) if prompt_text else []
        prompt = model.get_prompt(tokenizer, previous, without_timestamps=True)
        max_length = min(model.max_length, len(prompt) + int(TOKENS_PER_SECOND * self.seconds) + 16)
        return model.model.generate(
            self.output, [prompt], beam_size=beam, num_hypotheses=hypotheses, return_scores=True,
            length_penalty=1.0, max_length=max_length, suppress_blank=True, suppress_tokens=suppress_tokens,
        )[0]

    def score(self, tokenizer: Tokenizer, texts: Sequence[str], prefix_tokens: Sequence[int] = (),
              margin_frames: int | None = MARGIN_FRAMES) -> list[TextScore]:
        """Teacher-forced scores of ``texts`` on this encoding (acoustic.score_texts)."""
        return score_texts(self.model, self.output, self.content, tokenizer, texts, prefix_tokens, margin_frames)
