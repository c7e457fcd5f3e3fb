"""Shape words in noun phrases, both languages: which words say a shape, and the classes they say.

A shape word ("round", "boxy", "圆柱形", "扁的") is a modifier like a colour or a size ("the round
blue thing", "蓝色的圆柱形的东西"; "the round" is "the round one", as "the red" is). A shape noun
("the cylinder", "拿起圆柱") that stands where the noun goes and is no word of the library names no
library object, only a shape (``NounPhrase.unlisted``). A shape word the library knows keeps its library meaning ("the box" is a
cereal box or the wide box, "the cube" and "方块" a toy block).
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

from saygrasp.core import lexicon as L

# The shape words that are nouns: where the noun goes they are the noun; the other shape words are
# adjectives, modifiers wherever they stand before the noun.
SHAPE_NOUNS_EN = frozenset({"box", "cube", "cuboid", "square", "cylinder", "tube", "sphere", "disc", "disk", "slab"})
SHAPE_NOUNS_ZH = frozenset({"方形", "方块", "长方形", "立方体", "圆柱", "圆柱形", "圆筒", "筒", "球形", "圆球", "圆形"})
# The English word said for the classes of a noun phrase in messages ("the round thing").
_ADJECTIVES_EN = {"box": "boxy", "cylinder": "cylindrical", "sphere": "spherical", "flat": "flat",
                  "irregular": "irregular"}  # sphere and cylinder together: "round"


def merge_shapes(said: Iterable[Sequence[str]]) -> tuple[str, ...]:
    """The classes of all the shape words said, in order of first mention, without duplicates."""
    said = [tuple(s) for s in said if s]
    if not said:
        return ()
    union = tuple(dict.fromkeys(c for s in said for c in s))
    # Rule: the classes common to all words ("round cylindrical": cylinder), else their union ("round flat").
    common = tuple(c for c in union if all(c in s for s in said))
    return common or union


def shape_en(tok: str) -> tuple[str, ...]:
    """The classes an English shape word says ("round" -> sphere, cylinder), () for any other word;
    a plural shape noun ("cylinders") says its singular's."""
    if tok in L.SHAPE_WORDS_EN:
        return L.SHAPE_WORDS_EN[tok]
    if len(tok) > 3 and tok.endswith("s") and tok[:-1] in L.SHAPE_WORDS_EN:
        return L.SHAPE_WORDS_EN[tok[:-1]]
    return ()


def shape_compound_en(toks: Sequence[str], i: int) -> tuple[tuple[str, ...], int]:
    """(classes, tokens read) of "box shaped" / "ball shaped" (the tokenizer splits "box-shaped") at ``i``,
    else ((), 0)."""
    if i + 1 < len(toks) and toks[i + 1] == "shaped":
        classes = L.SHAPE_WORDS_EN.get(f"{toks[i]}-shaped") or L.SHAPE_WORDS_EN.get(toks[i], ())
        if classes:
            return classes, 2
    return (), 0


def is_shape_noun_en(head: Sequence[str], object_words: set[str]) -> bool:
    """The head words are all shape words and none is a word of the library ("the cylinder", not "the box")."""
    return bool(head) and all(shape_en(w) and w not in object_words and w.rstrip("s") not in object_words for w in head)


def shape_zh(words: Sequence[str], i: int) -> tuple[tuple[str, ...], int]:
    """(classes, tokens read) of a Mandarin shape word at ``i`` ("圆柱形"; "方的", which jieba cuts into
    方 + 的, is read with its 的), else ((), 0)."""
    w = words[i]
    if i + 1 < len(words) and words[i + 1] == "的" and w + "的" in L.SHAPE_WORDS_ZH and w not in L.SHAPE_WORDS_ZH:
        return L.SHAPE_WORDS_ZH[w + "的"], 2
    return L.SHAPE_WORDS_ZH.get(w, ()), 1 if w in L.SHAPE_WORDS_ZH else 0


def shape_adjective(shapes: Sequence[str], head: str = "") -> str:
    """The English word for ``shapes`` in a message ("round"), or "" when none were said or the head
    says just them ("the cylinder"; not "the cylinder, not the round one": a round cylinder)."""
    said = merge_shapes(shape_en(w) for w in head.split()) if head.isascii() else L.SHAPE_WORDS_ZH.get(head, ())
    if not shapes or tuple(shapes) == said:
        return ""
    round_ = {"sphere", "cylinder"} <= set(shapes)
    words = ["round" if round_ and c in ("sphere", "cylinder") else _ADJECTIVES_EN.get(c, c) for c in shapes]
    return " or ".join(dict.fromkeys(words))
