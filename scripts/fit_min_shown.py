"""How much of the named model the chosen target shows, when recognition did not take it for the named kind,
for right and wrong choices: the evidence for ``perception.doubt.MIN_SHOWN_UNRECOGNISED``.

    python scripts/fit_min_shown.py REPORT.json [REPORT.json ...]

Each report is a ``saygrasp bench`` clutter report made without the rule (a commit before it whose records
carry ``pose_shown`` and ``looks_like``: the rule changes which targets are chosen). A turn counts
when perception chose a target (``chosen``) that recognition took for another kind than the one named. What
the rule would cost is the right choices that were then lifted (a right one refused anyway loses nothing);
what it buys is the wrong ones. The threshold printed is the highest that stops at most ``--budget`` of the
right choices (half way between the two values it separates), and what it stops of the wrong ones; wrong
choices are too few to fit on (3 in 110 dev rounds), so the cost is what is bounded.
"""

from __future__ import annotations

import argparse
import json

import numpy as np


def turns(paths: list[str]) -> tuple[np.ndarray, np.ndarray]:
    """(shown, right) over the registration-only choices of these reports: right is the target chosen and
    lifted, wrong another object chosen (right choices not lifted are left out)."""
    shown, right = [], []
    for path in paths:
        with open(path) as fh:
            records = json.load(fh)["records"]
        for record in records:
            for turn in record.get("turns", []):
                if turn.get("chosen") is None or turn.get("pose_shown") is None:
                    continue
                if (turn.get("looks_like") or "").replace("_", " ") in turn["command"]:
                    continue  # recognition named it: known as it however little shows
                if turn["chosen"] == turn["target"] and not turn["success"]:
                    continue
                shown.append(turn["pose_shown"])
                right.append(turn["chosen"] == turn["target"])
    return np.array(shown, dtype=float), np.array(right, dtype=bool)


def threshold_within(shown: np.ndarray, right: np.ndarray, budget: float) -> tuple[float, float, float]:
    """(threshold, share of wrong choices below it, share of right ones below it): the highest threshold that
    stops at most ``budget`` of the right choices."""
    kept = np.sort(shown[right])
    k = int(np.floor(budget * len(kept)))  # right choices it may stop
    t = float((kept[k - 1] + kept[k]) / 2) if 0 < k < len(kept) else float(kept[0] - 1e-3)
    return t, float((shown[~right] < t).mean()) if (~right).any() else 0.0, float((shown[right] < t).mean())


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("reports", nargs="+")
    ap.add_argument("--budget", type=float, default=0.05, help="share of right choices the rule may stop")
    args = ap.parse_args()
    shown, right = turns(args.reports)
    print(f"{len(shown)} choices recognition did not name: {int(right.sum())} right and lifted, "
          f"{int((~right).sum())} wrong")
    for label, sel in (("right", right), ("wrong", ~right)):
        print(f"  {label}: shown " + ", ".join(f"{x:.3f}" for x in np.sort(shown[sel])[:12])
              + (" ..." if sel.sum() > 12 else ""))
    if right.any():
        t, w, r = threshold_within(shown, right, args.budget)
        print(f"threshold {t:.3f}: stops {100 * w:.0f} % of the wrong choices and {100 * r:.0f} % of the right ones")


if __name__ == "__main__":
    main()
