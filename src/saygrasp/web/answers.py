"""The clickable answers to a question the session asked back.

A click sends its ``say`` text as the next utterance, exactly as if it had been typed, so the dialogue
(app/dialogue.py) reads it like any answer: one button per candidate, named by where it was seen from
the speaker's side ("the left one" / "the right one" when they lie side by side, "the front one" /
"the back one" when one is behind the other), "yes" / "no, the other one" for a question that offers
its best guess, and always "cancel"; in Mandarin when the question is ("左边的那个", "另一个", "取消").
"""

from __future__ import annotations

import re

import numpy as np

from saygrasp.core.spatial import SpeakerFrame

# A question that offers one reading to accept or not: "do you mean the yellow banana?", "... Shall I?
# (yes / no)", "你要的是它吗？" ("which one do you mean?" is not one).
_OFFERS = re.compile(r"\b(do|did) you mean the\b|\bshall i\b|\(yes ?/ ?no\)|吗", re.IGNORECASE)
_CJK = re.compile(r"[\u4e00-\u9fff]")
# A Mandarin question gets Mandarin answers (the words app/dialogue.py reads: 另一个, 取消, 是, 不).
_ZH = {"the left one": "左边的那个", "the right one": "右边的那个", "the front one": "前面的那个",
       "the back one": "后面的那个", "the leftmost one": "最左边的那个", "the rightmost one": "最右边的那个",
       "the frontmost one": "最前面的那个", "the backmost one": "最后面的那个", "yes": "是", "no": "不",
       "no, the other one": "另一个", "cancel": "取消"}


def answers_for(result: dict, speaker: SpeakerFrame | None = None) -> list[dict[str, str]]:
    """[{"label", "say"}] for an asked turn's ``to_dict()``; [] for any other turn."""
    if result.get("status") != "asked":
        return []
    speaker = speaker or SpeakerFrame()
    out: list[dict[str, str]] = []
    positions = [c["position"] for c in result.get("candidates") or [] if c.get("position") is not None]
    if len(positions) >= 2:
        out += _by_place(np.asarray(positions, dtype=float), speaker)
    if _OFFERS.search(result.get("question") or ""):
        out.append({"label": "yes", "say": "yes"})
        out.append({"label": "no, the other one", "say": "no, the other one"} if len(positions) >= 2
                   else {"label": "no", "say": "no"})
    out.append({"label": "cancel", "say": "cancel"})
    if _CJK.search(result.get("question") or ""):
        out = [{"label": _ZH[a["say"]], "say": _ZH[a["say"]]} for a in out]
    return out


def _by_place(points: np.ndarray, speaker: SpeakerFrame) -> list[dict[str, str]]:
    """The two extreme candidates along the axis they are most spread on, from the speaker's side
    (the session asks about its best guess and the runner-up, so there are two)."""
    left, front = speaker.leftness(points), speaker.frontness(points)
    if np.ptp(left) >= np.ptp(front):
        names = ("the left one", "the right one") if len(points) == 2 else ("the leftmost one", "the rightmost one")
    else:
        names = ("the front one", "the back one") if len(points) == 2 else ("the frontmost one", "the backmost one")
    return [{"label": name, "say": name} for name in names]
