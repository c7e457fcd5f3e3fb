"""Train the grasp-quality model (``saygrasp.grasp.learned``) on ``scripts/grasp_data.py`` files.

A fifth of the objects (not of the grasps) is held out for validation, drawn from ``--seed``;
the grids are flipped across both axes at random (the hand is the same turned half a turn about
its approach). Prints train and validation accuracy and AUC; writes the weights and, beside them,
a json with their sha256, the command, the seed, the data files' sha256 and the numbers.

    python scripts/train_grasp_quality.py --data data/*.npz --seed 0 --out src/saygrasp/grasp/quality_weights.pt
"""

from __future__ import annotations

import argparse
import hashlib
import json
import shlex
import sys
import time
from pathlib import Path

import numpy as np
import torch
from scipy.stats import rankdata

from saygrasp.grasp.learned import build_model, file_sha256


def auc(label: np.ndarray, p: np.ndarray) -> float:
    """Area under the ROC curve (Mann-Whitney U)."""
    pos, neg = label == 1, label == 0
    if not pos.any() or not neg.any():
        return float("nan")
    r = rankdata(p)
    return float((r[pos].sum() - pos.sum() * (pos.sum() + 1) / 2) / (pos.sum() * neg.sum()))


def load(paths: list[str]) -> dict[str, np.ndarray]:
    parts = [dict(np.load(p)) for p in paths]
    out = {}
    for k in ("grid", "scalars", "label", "object", "source"):
        out[k] = np.concatenate([d[k] for d in parts])
    # Objects of different files (seeds) are different objects.
    out["object"] = np.concatenate([d["object"].astype(np.int64) + 1_000_000 * i for i, d in enumerate(parts)])
    return out


def evaluate(model: torch.nn.Module, grid: torch.Tensor, scalars: torch.Tensor, label: np.ndarray) -> tuple[float, float]:
    model.eval()
    with torch.no_grad():
        p = torch.sigmoid(model(grid, scalars)).numpy()
    model.train()
    return float(((p > 0.5) == label).mean()), auc(label, p)


def train(data: dict[str, np.ndarray], seed: int, epochs: int, batch: int = 128, lr: float = 2e-3,
          log: bool = True) -> tuple[torch.nn.Module, dict[str, float]]:
    torch.manual_seed(seed)
    torch.use_deterministic_algorithms(True)
    rng = np.random.default_rng(seed)
    objects = np.unique(data["object"])
    val_objects = rng.choice(objects, size=max(1, len(objects) // 5), replace=False)
    val = np.isin(data["object"], val_objects)
    grid = torch.as_tensor(data["grid"].astype(np.float32))
    scalars = torch.as_tensor(data["scalars"].astype(np.float32))
    label = data["label"].astype(np.float32)
    y = torch.as_tensor(label)
    tr = np.nonzero(~val)[0]
    model = build_model()
    pos = label[tr].mean()
    loss_fn = torch.nn.BCEWithLogitsLoss(pos_weight=torch.tensor((1 - pos) / max(pos, 1e-3)))
    opt = torch.optim.AdamW(model.parameters(), lr=lr, weight_decay=1e-4)
    sched = torch.optim.lr_scheduler.CosineAnnealingLR(opt, epochs)
    for epoch in range(epochs):
        order = rng.permutation(tr)
        total = 0.0
        for s in range(0, len(order), batch):
            idx = torch.as_tensor(order[s:s + batch])
            g = grid[idx]
            flip = torch.as_tensor(rng.random(len(idx)) < 0.5)
            g = torch.where(flip[:, None, None, None], g.flip(2, 3), g)
            loss = loss_fn(model(g, scalars[idx]), y[idx])
            opt.zero_grad()
            loss.backward()
            opt.step()
            total += loss.item() * len(idx)
        sched.step()
        if log and (epoch % 5 == 4 or epoch == epochs - 1):
            va = evaluate(model, grid[val], scalars[val], label[val])
            print(f"epoch {epoch + 1}: loss {total / len(tr):.3f}, validation accuracy {va[0]:.3f} AUC {va[1]:.3f}",
                  flush=True)
    ta = evaluate(model, grid[~val], scalars[~val], label[~val])
    va = evaluate(model, grid[val], scalars[val], label[val])
    numbers = {"train_accuracy": ta[0], "train_auc": ta[1], "val_accuracy": va[0], "val_auc": va[1],
               "train_grasps": int((~val).sum()), "val_grasps": int(val.sum()), "train_lifted": float(label[~val].mean()),
               "val_lifted": float(label[val].mean()), "objects": int(len(objects)), "val_objects": int(len(val_objects))}
    return model, numbers


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--data", nargs="+", required=True)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--epochs", type=int, default=40)
    ap.add_argument("--out", required=True)
    args = ap.parse_args()
    torch.set_num_threads(1)
    t0 = time.perf_counter()
    data = load(sorted(args.data))
    print(f"{len(data['label'])} grasps of {len(np.unique(data['object']))} objects, {data['label'].mean():.1%} lifted")
    model, numbers = train(data, args.seed, args.epochs)
    print(", ".join(f"{k} {v:.3f}" if isinstance(v, float) else f"{k} {v}" for k, v in numbers.items()))
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    torch.save(model.state_dict(), out)
    card = {"sha256": file_sha256(out), "command": "python " + " ".join(shlex.quote(a) for a in sys.argv),
            "seed": args.seed, "epochs": args.epochs,
            "data": {Path(p).name: hashlib.sha256(Path(p).read_bytes()).hexdigest() for p in sorted(args.data)},
            "data_commands": [str(np.load(p)["command"]) for p in sorted(args.data) if "command" in np.load(p)],
            "torch": torch.__version__, "seconds": round(time.perf_counter() - t0, 1), **numbers}
    out.with_suffix(".json").write_text(json.dumps(card, indent=1) + "\n")
    print(f"{out} ({out.stat().st_size / 1024:.0f} KB), sha256 {card['sha256'][:16]}..., {card['seconds']} s")


if __name__ == "__main__":
    main()
