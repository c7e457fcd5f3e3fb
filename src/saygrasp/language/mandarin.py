"""Mandarin command parser on jieba tokens.

Mandarin puts every modifier before the noun ("马克杯左边的那个红色的苹果"), so
the target region is scanned left to right: colours, sizes, ordinals and
superlatives wait for the next object noun; a direction word after a noun
("马克杯左边") turns that noun into the reference of a relation. The
ba-construction "把 X 放在 Y" splits target X from destination Y.

Rambling text (several clauses) is parsed clause by clause and the clause to
act on is chosen with jieba's TextRank keywords, as in the second paper.

The parts: ``regions_zh`` (a stretch of tokens to noun phrases and relations), ``clauses_zh``
(actions, target and destination, exclusions cut out), ``pieces_zh`` (regions to ``Pieces``).
This module tokenises, splits clauses, applies corrections and chooses the clause to act on.
"""

from __future__ import annotations

import logging
import re
from collections.abc import Sequence

from saygrasp.core import lexicon as L
from saygrasp.core.command import Command
from saygrasp.language.assemble import Issue, Pieces, finish
from saygrasp.language.clauses_zh import ACTIONS, Token, content_words, cut_exclusions, parse_clause
from saygrasp.language.grounding import Grounder
from saygrasp.language.pieces_zh import add_exclusions, assemble
from saygrasp.language.regions_zh import ZNP, Region, RegionReader
from saygrasp.language.textrank import make_zh_ranker, textrank_zh

log = logging.getLogger(__name__)

# 、 (the list comma) joins nouns rather than clauses, and Whisper writes it between a
# colour and its noun ("黄色、香蕉"): it is no clause boundary.
_CLAUSE_SPLIT = re.compile(r"[，,。.！!？?；;\s]+|" + "|".join(L.CLAUSE_WORDS_ZH))
# Corrections that are a clause of their own even without a comma around them ("拿起苹果不对香蕉").
_INLINE_CORRECTION = re.compile("(不对不对|不对|说错了|我是说|等一下)")
_CORRECTIONS = frozenset({"不对", "不是", "错了", "等等", "我是说", "不对不对", "不", "说错了", "哦不", "等一下"})

Parsed = tuple[Pieces, Region, Region | None]  # one clause: its pieces, target region, destination region


class MandarinParser:
    def __init__(self, grounder: Grounder) -> None:
        # Deferred: importing jieba's tagger takes ~1.7 s and opencc's tables load with it; only a
        # Mandarin command needs them (``Parser`` builds this parser on the first one).
        import jieba
        import jieba.posseg
        import opencc

        logging.getLogger("jieba").setLevel(logging.WARNING)
        self.g = grounder
        self.regions = RegionReader(grounder)
        self.tokenizer = jieba.Tokenizer()
        self.tokenizer.initialize()
        words = {**{w: "n" for w in grounder.zh_index}, **{w: "a" for w in L.COLOURS_ZH if len(w) > 1},
                 **{w: "f" for w in L.RELATIONS_ZH if len(w) > 1}, **{w: "v" for w, _ in ACTIONS if len(w) > 1},
                 "最大": "a", "最小": "a", "最高": "a", "最矮": "a", "最长": "a", "最近": "a", "最远": "a",
                 "最左边": "f", "最右边": "f", "最前面": "f", "最后面": "f"}
        for w, tag in words.items():
            self.tokenizer.add_word(w, 200000, tag)
        self.postok = jieba.posseg.POSTokenizer(self.tokenizer)
        # Typed (or recognised) Traditional characters are read as Simplified.
        self._t2s = opencc.OpenCC("t2s").convert
        self.ranker = make_zh_ranker(self.postok)

    def tokens(self, text: str) -> list[Token]:
        return [(p.word, p.flag) for p in self.postok.cut(text, HMM=False) if p.word.strip()]

    def parse(self, text: str) -> Command:
        original, text = text, self._t2s(text)
        clauses = [part for c in _CLAUSE_SPLIT.split(text) if c and c.strip()
                   for part in _INLINE_CORRECTION.split(c) if part and part.strip()]
        if not clauses:
            return finish(Pieces(issues=[Issue("rejected", "the command is empty; say e.g. '给我一个红色的苹果'")]), "zh", text)
        # "拿起苹果，不对，香蕉": the clause after a correction replaces the one before it.
        kept: list[str] = []
        correcting = False
        for c in clauses:
            if c.strip() in _CORRECTIONS:
                correcting = bool(kept)
                continue
            if correcting:
                before = kept.pop()
                verb = next((w for w, _ in ACTIONS if before.startswith(w)), "")
                if not any(c.startswith(w) for w, _ in ACTIONS) and not c.startswith("把"):
                    c = verb + c
            kept.append(c)
            correcting = False
        clauses = kept or clauses
        spans: list[list[tuple[str, str]]] = []
        negated = False
        kept_toks = []
        for c in clauses:
            toks, cut, neg = cut_exclusions(self.g, self.tokens(c))
            spans += cut
            negated = negated or neg
            if toks:
                kept_toks.append(toks)
        if not kept_toks:  # only what not to take was said
            return finish(add_exclusions(self.regions, Pieces(), spans, negated), "zh", original)
        parsed = [parse_clause(self.regions, t) for t in kept_toks]
        parsed = self._merge_appositives(parsed)
        if len(parsed) == 1:
            p, region, dest = parsed[0]
            p = add_exclusions(self.regions, assemble(self.g, p, region, dest), spans, negated)
            p.content = content_words(kept_toks[0], self.g.is_object_zh) if len(kept_toks) == 1 else ()
            return finish(p, "zh", original)
        return self._rambling(text, parsed, original, spans, negated)

    @staticmethod
    def _merge_appositives(parsed: list[Parsed]) -> list[Parsed]:
        """"拿起马克杯，蓝色的那个": a clause of modifiers only describes the object before it."""
        out = []
        for p, region, dest in parsed:
            free = [n for n in region.nps if not n.used and n.kind not in ("location", "speaker")]
            if out and p.has_verb and not free and p.action in ("give", "place") and not p.issues:
                # "拿起苹果然后递给我": a verb-only clause says what to do with the object before.
                prev_p, prev_region, prev_dest = out[-1]
                prev_p.action = p.action
                out[-1] = (prev_p, prev_region, dest if p.action == "place" else prev_dest)
                continue
            if out and not p.has_verb and not p.issues and len(free) == 1 and free[0].kind == "wildcard":
                prev_region = out[-1][1]
                prev_obj = [n for n in prev_region.nps if not n.used and n.kind in ("noun", "unknown")]
                if prev_obj:
                    w = free[0]
                    prev_obj[-1].colours = prev_obj[-1].colours + w.colours
                    prev_obj[-1].sizes = prev_obj[-1].sizes + w.sizes
                    prev_obj[-1].shapes = prev_obj[-1].shapes + w.shapes
                    prev_obj[-1].selector = prev_obj[-1].selector or w.selector
                    prev_region.relations += region.relations
                    continue
            out.append((p, region, dest))
        return out

    def _rambling(self, text: str, parsed: list[Parsed], original: str, spans: Sequence[list[Token]] = (),
                  negated: bool = False) -> Command:
        ranked = textrank_zh(text, self.ranker)
        rank = dict(ranked)
        keywords = tuple(w for w, _ in ranked[:8])
        # "拿起苹果然后把它放到盘子上": "它" is the object of the clause before.
        for k in range(1, len(parsed)):
            p, region, dest = parsed[k]
            free = [n for n in region.nps if not n.used and n.kind not in ("location", "speaker")]
            if free and free[-1].kind == "pronoun":
                prev_region = parsed[k - 1][1]
                prev_obj = [n for n in prev_region.nps if not n.used and n.kind in ("noun", "unknown")]
                if prev_obj:
                    region.nps = [n for n in region.nps if n.kind != "pronoun"] + prev_obj[-1:]
                    region.relations = prev_region.relations + region.relations
                    parsed[k - 1] = (Pieces(), Region(), None)

        def target_of(region: Region) -> ZNP | None:
            free = [n for n in region.nps if not n.used and n.kind in ("noun", "unknown", "wildcard", "pronoun")]
            return free[-1] if free else None

        cands = [(p, r, d) for p, r, d in parsed if target_of(r) is not None]
        known = [(p, r, d) for p, r, d in cands if target_of(r).kind != "unknown"]
        acted = [c for c in known if c[0].has_verb]
        for tier in (acted, known, cands):
            if tier:
                best = max(tier, key=lambda c: (c[0].has_verb, rank.get(target_of(c[1]).word, 0.0)))
                p, region, dest = best
                return finish(add_exclusions(self.regions, assemble(self.g, p, region, dest, keywords), list(spans), negated), "zh", original)
        if spans:
            return finish(add_exclusions(self.regions, Pieces(keywords=keywords), list(spans), negated), "zh", original)
        return finish(Pieces(keywords=keywords, issues=[Issue("rejected", "I could not find an object in the command; say e.g. '给我一个红色的苹果'")]), "zh", original)
