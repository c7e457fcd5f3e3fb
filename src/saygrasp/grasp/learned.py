"""A grasp-quality model the project learns itself, as the second paper's GQCNN did: a small CNN
over what the camera saw around a grasp (``features.py``), trained on floating-hand physics
trials of grasps planned on procedurally generated objects seen with no model
(``scripts/grasp_data.py``, ``scripts/train_grasp_quality.py``).

``quality_weights.pt`` ships in the package with ``quality_weights.json`` beside it: its sha256
(checked on load), the command and seed that made it, and its validation numbers.
``rank`` gives each grasp the probability that the hand lifts the object with it.

torch is imported on first use only: planning with the analytic score never loads it.
"""

from __future__ import annotations

import hashlib
import json
from functools import lru_cache
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from saygrasp.core.errors import GraspError
from saygrasp.core.grasp import Grasp
from saygrasp.core.gripper import GripperGeometry
from saygrasp.grasp.features import CELLS, CHANNELS, N_SCALARS, grasp_features

WEIGHTS = Path(__file__).with_name("quality_weights.pt")
CARD = WEIGHTS.with_suffix(".json")


def build_model() -> Any:
    """The network: three conv + pool stages over the grid, the scalars joined before two dense layers."""
    import torch
    from torch import nn

    class QualityNet(nn.Module):
        def __init__(self) -> None:
            super().__init__()
            self.conv = nn.Sequential(
                nn.Conv2d(CHANNELS, 16, 5, padding=2), nn.ReLU(), nn.MaxPool2d(2),
                nn.Conv2d(16, 32, 3, padding=1), nn.ReLU(), nn.MaxPool2d(2),
                nn.Conv2d(32, 32, 3, padding=1), nn.ReLU(), nn.MaxPool2d(2),
                nn.Flatten(),
            )
            flat = 32 * (CELLS // 8) ** 2
            self.head = nn.Sequential(nn.Linear(flat + N_SCALARS, 64), nn.ReLU(), nn.Linear(64, 1))

        def forward(self, grid: torch.Tensor, scalars: torch.Tensor) -> torch.Tensor:
            return self.head(torch.cat([self.conv(grid), scalars], dim=1)).squeeze(1)

    return QualityNet()


def file_sha256(path: str | Path) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def load_quality_model(path: str | Path | None = None, card: str | Path | None = None) -> Any:
    """The trained model (eval mode) from ``path`` (default the package's), its sha256 checked
    against the card beside it; ``GraspError`` if either is missing or they disagree."""
    import torch

    path = Path(path) if path is not None else WEIGHTS
    card = Path(card) if card is not None else path.with_suffix(".json")
    if not path.is_file() or not card.is_file():
        raise GraspError(f"the grasp-quality weights are missing ({path} and {card.name})",
                         "run scripts/train_grasp_quality.py, or plan with GraspOptions(quality='analytic')")
    want = json.loads(card.read_text())["sha256"]
    got = file_sha256(path)
    if got != want:
        raise GraspError(f"the grasp-quality weights {path.name} are not the ones pinned: sha256 {got[:12]}..., "
                         f"{card.name} says {want[:12]}...", "restore the file or retrain it with the command in "
                         f"{card.name}")
    model = build_model()
    model.load_state_dict(torch.load(path, map_location="cpu", weights_only=True))
    model.eval()
    return model


@lru_cache(maxsize=1)
def _package_model() -> Any:
    return load_quality_model()


def predict(model: Any, grid: NDArray[np.float32], scalars: NDArray[np.float32]) -> NDArray[np.float64]:
    """Lift probabilities for feature batches."""
    import torch

    if not len(grid):
        return np.zeros(0)
    with torch.no_grad():
        logits = model(torch.as_tensor(np.asarray(grid, dtype=np.float32)),
                       torch.as_tensor(np.asarray(scalars, dtype=np.float32)))
    return torch.sigmoid(logits).double().numpy()


def rank(grasps: list[Grasp], scene_points_world: NDArray[np.float64], gripper: GripperGeometry,
         table_height: float = 0.0, model: Any = None) -> NDArray[np.float64]:
    """(G,) the probability in [0, 1] that each grasp lifts its object (the package model unless
    ``model`` is given). Trained with the Panda hand: another gripper is ranked as if it were one."""
    del gripper  # the features are the Panda hand's; kept in the signature for the planner's call
    if not grasps:
        return np.zeros(0)
    T = np.array([g.T_world_tcp for g in grasps])
    grid, scalars = grasp_features(T, np.array([g.opening for g in grasps]), scene_points_world, table_height)
    return predict(model if model is not None else _package_model(), grid, scalars)
