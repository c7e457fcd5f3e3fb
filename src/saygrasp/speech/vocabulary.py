"""The recogniser's vocabulary prompt, built from the object library.

Whisper's ``initial_prompt`` acts as preceding context: listing the object
names, colours and spatial words the user is likely to say makes the decoder
prefer them ("mug" over "mog", "苹果" over "品我"). On synthetic commands it took
word error rate from 0.29 to 0.05 (GUIDE.md section 4). Whisper keeps only the
last ~223 prompt tokens, so the prompt stays short: names first, one synonym
each at most.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import TYPE_CHECKING, Literal

if TYPE_CHECKING:
    from saygrasp.objects.library import ObjectEntry, ObjectLibrary

Language = Literal["en", "zh"]

COLOUR_ZH = {
    "red": "红色", "green": "绿色", "yellow": "黄色", "blue": "蓝色", "orange": "橙色",
    "white": "白色", "black": "黑色", "grey": "灰色", "gray": "灰色", "purple": "紫色",
    "pink": "粉色", "brown": "棕色", "silver": "银色",
}
# Example commands after the word lists. Whisper treats the prompt as the text
# that came before, so whole sentences set the style (no "Pick up," comma
# lists) and the relation words; a word list alone measured worse (WER 0.23 vs
# 0.15 English, CER 1.75 vs 0.30 Mandarin on a 24-command probe). When the
# decoder is unsure it may copy one of these; the recogniser checks for that.
EXAMPLES_EN = "Pick up the one to the left of it. Give me the second one from the right, please."
EXAMPLES_ZH = "给我一个。把桌子上的那个放在它的左边。"

# Stand-in vocabulary (the agreed built-in object names of the interfaces file),
# used only when the object library cannot be imported at all.
STANDIN_OBJECTS: tuple[tuple[str, str], ...] = (
    ("apple", "苹果"), ("banana", "香蕉"), ("orange", "橙子"), ("lemon", "柠檬"), ("mug", "马克杯"),
    ("cup", "杯子"), ("bowl", "碗"), ("plate", "盘子"), ("bottle", "瓶子"), ("can", "易拉罐"),
    ("whiteboard marker", "白板笔"), ("pen", "笔"), ("cereal box", "麦片盒"), ("toy block", "积木"),
    ("sponge", "海绵"), ("ball", "球"), ("book", "书"), ("phone", "手机"), ("remote", "遥控器"),
    ("spoon", "勺子"), ("scissors", "剪刀"), ("toy figure", "玩偶"), ("soda bottle", "汽水瓶"),
    ("wide box", "大盒子"),
)
STANDIN_COLOURS = ("red", "green", "yellow", "blue", "orange", "white", "black")


def _unique(items: Iterable[str]) -> list[str]:
    seen: dict[str, None] = {}
    for item in items:
        item = item.strip()
        if item and item not in seen:
            seen[item] = None
    return list(seen)


def _entries(library: ObjectLibrary | None) -> list[ObjectEntry]:
    return list(library) if library is not None else []


def vocabulary_prompt(library: ObjectLibrary | None = None, language: Language = "en") -> str:
    """A Whisper ``initial_prompt`` naming the library's objects, colours and relations.

    ``library`` is an ``ObjectLibrary`` (or any iterable of ``ObjectEntry``);
    None uses the stand-in list of built-in names.
    """
    entries = _entries(library)
    if language == "zh":
        if entries:
            names = _unique(e.synonyms_zh[0] for e in entries if e.synonyms_zh)
            colours = _unique(COLOUR_ZH.get(c, "") for e in entries for c in e.colours)
        else:
            names = [zh for _, zh in STANDIN_OBJECTS]
            colours = _unique(COLOUR_ZH[c] for c in STANDIN_COLOURS)
        return f"{'、'.join(names)}；{'、'.join(colours)}。{EXAMPLES_ZH}"
    if language != "en":
        raise ValueError(f"vocabulary_prompt: language must be 'en' or 'zh', not {language!r}")
    if entries:
        words: list[str] = []
        for e in entries:
            words.append(e.name.replace("_", " ").removesuffix(" large"))
            # One extra name per object: the first synonym that differs from the name.
            words.extend([s for s in e.synonyms_en if s.replace(" ", "_") != e.name][:1])
        names = _unique(words)
        colours = _unique(c for e in entries for c in e.colours)
    else:
        names = [en for en, _ in STANDIN_OBJECTS]
        colours = list(STANDIN_COLOURS)
    return f"{', '.join(names)}; {', '.join(colours)}. {EXAMPLES_EN}"


class VocabularyPrompts(dict):
    """language -> prompt, plus the ``library`` they came from, so that the
    recogniser can also correct the transcript against that library's command
    vocabulary (``speech/correction.py``) and parse both languages' readings."""

    def __init__(self, prompts: dict[str, str], library: ObjectLibrary | None = None) -> None:
        super().__init__(prompts)
        self.library = library


def vocabulary_prompts(library: ObjectLibrary | None = None) -> VocabularyPrompts:
    """Both prompts, for ``Recognizer.transcribe(prompt=...)`` when the language is not known in advance."""
    return VocabularyPrompts({lang: vocabulary_prompt(library, lang) for lang in ("en", "zh")}, library)
