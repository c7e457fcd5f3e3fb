"""What the robot asks back when a command is ambiguous, in the language the user spoke.

The stages explain ambiguity in English, with the numbers behind it (that stays
in ``PipelineResult.reason``). A Mandarin speaker is asked in Mandarin: the
object as they named it, and the kinds of answer that settle it.
"""

from __future__ import annotations

from typing import Any

# The answers that settle "which one?": a side, or a reference object.
_ZH_EXAMPLES = "比如说“左边的那个”，或者“杯子旁边的那个”"


def ask_back_question(command: Any, stage: str, english: str) -> str:
    """The question to show and speak: ``english`` unless the command was Mandarin."""
    if command is None or getattr(command, "language", "en") != "zh":
        return english
    target = getattr(command, "target", None)
    named = (getattr(target, "words", "") or getattr(target, "head", "")) if target is not None else ""
    if stage == "perception" and named:
        return f"我看到不止一个{named}，你要哪一个？{_ZH_EXAMPLES}。"
    if stage == "perception":
        return f"我看到好几个可能的东西，你要哪一个？{_ZH_EXAMPLES}。"
    return "我没听明白你要哪一个，请说得具体一点，比如“把左边的红色苹果给我”。"
