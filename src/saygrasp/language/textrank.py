"""TextRank keyword extraction, the second paper's fallback for rambling commands.

WS(V_i) = (1 - d) + d * sum_{j in In(i)} w_ji / sum_{k in Out(j)} w_jk * WS(V_j)

over an undirected co-occurrence graph of content words (window of a few
words). English uses the small implementation below; Mandarin uses
``jieba.analyse.TextRank`` on the parser's own tokenizer (which knows the
library's object words).
"""

from __future__ import annotations

import numpy as np


def textrank(words: list[str], window: int = 4, damping: float = 0.85, iterations: int = 60, tol: float = 1e-6) -> list[tuple[str, float]]:
    """Rank ``words`` (already filtered to content words, in text order).

    Returns (word, score) best first; scores are normalised so the best is 1.
    """
    vocab = list(dict.fromkeys(words))
    if not vocab:
        return []
    index = {w: i for i, w in enumerate(vocab)}
    n = len(vocab)
    weights = np.zeros((n, n))
    ids = [index[w] for w in words]
    for a in range(len(ids)):
        for b in range(a + 1, min(a + window, len(ids))):
            if ids[a] != ids[b]:
                weights[ids[a], ids[b]] += 1.0
                weights[ids[b], ids[a]] += 1.0
    out = weights.sum(axis=1)
    # Column-normalised transition: a word passes its score to neighbours in
    # proportion to the edge weights (isolated words keep the (1 - d) floor).
    trans = np.divide(weights, out[:, None], out=np.zeros_like(weights), where=out[:, None] > 0)
    score = np.ones(n)
    for _ in range(iterations):
        new = (1 - damping) + damping * trans.T @ score
        if np.abs(new - score).max() < tol:
            score = new
            break
        score = new
    score = score / score.max()
    order = np.argsort(-score, kind="stable")
    return [(vocab[i], float(score[i])) for i in order]


def make_zh_ranker(postokenizer):
    """A ``jieba.analyse.TextRank`` that segments with ``postokenizer`` (build once: it is slow)."""
    # Deferred: jieba.analyse takes about 1 s to import (on top of jieba's tagger); only Mandarin needs it.
    import jieba.analyse

    ranker = jieba.analyse.TextRank()
    ranker.tokenizer = ranker.postokenizer = postokenizer
    return ranker


def textrank_zh(text: str, ranker, top_k: int = 10) -> list[tuple[str, float]]:
    """jieba's TextRank keywords of ``text`` (ranker from ``make_zh_ranker``), best first."""
    return [(w, float(s)) for w, s in ranker.textrank(text, topK=top_k, withWeight=True, allowPOS=("ns", "n", "vn", "v", "nz", "a", "x"))]
