"""What the robot asks back when a command is ambiguous, in the language the user spoke.

The stages explain ambiguity in English, with the numbers behind it (that stays
in ``PipelineResult.reason``). A Mandarin speaker is asked in Mandarin: the
object as they named it, and the kinds of answer that settle it.
"""

from __future__ import annotations

from saygrasp.core.command import Command
from saygrasp.core.lexicon import COLOURS_ZH

# The answers that settle "which one?": a side, or a reference object.
_ZH_EXAMPLES = "比如说“左边的那个”，或者“杯子旁边的那个”"


def ask_back_question(command: Command | None, stage: str, english: str, seen_colours: tuple[str, ...] = (),
                      heard: str = "", language: str = "") -> str:
    """The question to show and speak: ``english`` unless the command was Mandarin.
    ``seen_colours``: the named object is in view only in these colours (not the one said);
    ``heard``: what the recogniser heard, when the command rests on its guesses (``app.plausibility``);
    ``language``: the speaker's, where there is no command yet (the recogniser doubted what it heard)."""
    if command is None and stage == "speech" and language == "zh":
        return "我不太确定听清了你说的话，请再说一遍。"
    if command is None or getattr(command, "language", "en") != "zh":
        return english
    if heard:
        return f"我不太确定听懂了：我听到的是“{heard.strip().rstrip('。.！!？?')}”。请再说一遍。"
    target = getattr(command, "target", None)
    named = (getattr(target, "words", "") or getattr(target, "head", "")) if target is not None else ""
    if stage == "perception" and seen_colours and target is not None:
        seen = "和".join(f"{_colour_zh(c)}的{target.head}" for c in seen_colours)
        ask = "你要的是它吗？" if len(seen_colours) == 1 else "你要哪一个？"
        return f"我没看到{named}，但是有{seen}，{ask}"
    if stage == "perception" and named:
        return f"我看到不止一个{named}，你要哪一个？{_ZH_EXAMPLES}。"
    if stage == "perception":
        return f"我看到好几个可能的东西，你要哪一个？{_ZH_EXAMPLES}。"
    return "我没听明白你要哪一个，请说得具体一点，比如“把左边的红色苹果给我”。"


def _colour_zh(colour: str) -> str:
    """A canonical (English) colour in Mandarin: the lexicon's first word for it ending in 色."""
    words = [w for w, c in COLOURS_ZH.items() if c == colour]
    return next((w for w in words if w.endswith("色")), words[0] if words else colour)
