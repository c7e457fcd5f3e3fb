"""How well a given text fits the audio, by Whisper itself (teacher forcing).

CTranslate2's ``Whisper.align`` runs the decoder over a fixed text and returns
the probability of each of its tokens given the audio and the tokens before
(``text_token_probs``; the softmax is over text tokens, so end-of-text is not
scored). Summing their logs gives log p(text | audio) up to the end token: a
score for *any* candidate transcript, not only those the beam search kept.

Cost: the decoder's cross-attention projects the whole encoder output once per
candidate (the batch needs one copy each), which for the 30 s window is most
of the price. ``margin_frames`` keeps only the frames of the speech plus that
many (20 ms each): the speech frames' encodings are the same, the decoder just
cannot look at the long padding. That is 3-8x cheaper but not the same score:
on 6 dev commands the cut window (speech + 2 s) put "coffee man" 2.4 nats above
"coffee mug" and "can" 4.5 above "cup" under white noise, where the full window
had them 0.2 and 2.0 below. So the cut window only screens (``polarity.py``)
and the full window decides (``hearing.py``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from ctranslate2 import StorageView
    from faster_whisper import WhisperModel
    from faster_whisper.tokenizer import Tokenizer

# Encoder frames (20 ms each) kept after the speech for the cheap proposal pass: ~2 s of the padding.
MARGIN_FRAMES = 100
# Probabilities are floored so that one impossible token costs a lot, not -inf.
MIN_PROB = 1e-6


@dataclass(frozen=True)
class TextScore:
    """log p(text | audio) summed over its tokens, and the token count."""

    text: str
    logprob: float
    tokens: int
    # Per token: probability and the (start, end) characters of ``text`` it covers.
    token_probs: tuple[float, ...] = ()
    offsets: tuple[tuple[int, int], ...] = ()

    def min_prob(self, start: int, end: int) -> float:
        """The least sure token overlapping characters ``start:end`` of the text (1.0 if none)."""
        probs = [p for p, (a, b) in zip(self.token_probs, self.offsets) if a < end and b > start]
        return min(probs) if probs else 1.0

    @property
    def mean(self) -> float:
        return self.logprob / max(1, self.tokens)


def encoder_frames(content_mel_frames: int, total: int, margin_frames: int | None = MARGIN_FRAMES) -> int:
    """Encoder positions scored against: the speech (mel frames / 2) plus ``margin_frames``, or all (None)."""
    if margin_frames is None:
        return total
    return int(min(total, math.ceil(content_mel_frames / 2) + margin_frames))


def score_texts(model: WhisperModel, encoder_output: StorageView, content_mel_frames: int, tokenizer: Tokenizer,
                texts: Sequence[str], prefix_tokens: Sequence[int] = (),
                margin_frames: int | None = MARGIN_FRAMES) -> list[TextScore]:
    """Teacher-forced scores of ``texts`` (each spoken with a leading space, as Whisper writes them).

    ``model``: faster-whisper's ``WhisperModel``; ``encoder_output``: its
    ``encode`` result for this audio (shape [1, 1500, d]); ``tokenizer``:
    faster-whisper's ``Tokenizer`` for the language; ``prefix_tokens``: text
    before the transcript (a prompt), as the decoder saw it.
    """
    import ctranslate2  # deferred with faster-whisper (whisper.py): ~1 s to import

    if not texts:
        return []
    encoded = np.asarray(encoder_output)
    frames = encoder_frames(content_mel_frames, encoded.shape[1], margin_frames)
    batch = np.ascontiguousarray(np.repeat(encoded[:, :frames], len(texts), axis=0))
    # Each text with a leading space, as Whisper writes it; offsets shifted back to ``text``.
    encodings = [tokenizer.tokenizer.encode(" " + t, add_special_tokens=False) for t in texts]
    token_lists = [list(e.ids) for e in encodings]
    start = list(tokenizer.sot_sequence)
    if prefix_tokens:
        start = [tokenizer.sot_prev, *prefix_tokens, *start]
    # align() adds <|notimestamps|> after the start sequence and <|endoftext|> after the text.
    results = model.model.align(ctranslate2.StorageView.from_array(batch), start, token_lists,
                                min(content_mel_frames, 2 * frames))
    out = []
    for text, encoding, tokens, result in zip(texts, encodings, token_lists, results):
        probs = np.maximum(np.asarray(result.text_token_probs, dtype=np.float64), MIN_PROB)
        offsets = tuple((max(0, a - 1), max(0, b - 1)) for a, b in encoding.offsets)
        out.append(TextScore(text, float(np.log(probs).sum()), len(tokens), tuple(probs.tolist()), offsets))
    return out
