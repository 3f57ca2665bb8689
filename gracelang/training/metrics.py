"""Accuracy and ROC AUC of a classifier's logits against 0/1 labels, and logits on a dataset."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
import torch
from scipy.stats import rankdata

if TYPE_CHECKING:
    from gracelang.criteria.base import Criterion
    from gracelang.training.dataset import StabilityData


def roc_auc(scores: np.ndarray, labels: np.ndarray) -> float:
    """Area under the ROC curve: P(score of a positive > score of a negative), ties count 1/2."""
    labels = np.asarray(labels).astype(bool)
    n_pos, n_neg = int(labels.sum()), int((~labels).sum())
    if n_pos == 0 or n_neg == 0:
        return float("nan")
    ranks = rankdata(np.asarray(scores, dtype=np.float64))
    return float((ranks[labels].sum() - n_pos * (n_pos + 1) / 2) / (n_pos * n_neg))


def accuracy(logits: np.ndarray, labels: np.ndarray, threshold: float = 0.0) -> float:
    """Fraction of grasps whose predicted class (logit > threshold) matches the label."""
    return float(((np.asarray(logits) > threshold) == np.asarray(labels).astype(bool)).mean())


def criterion_logits(criterion: Criterion, data: StabilityData, robot: str = "panda") -> np.ndarray:
    """Logits (G,) of a criterion on every grasp of a dataset, one batch per object instance,
    in contexts of `robot` (the one whose gripper labelled them)."""
    out = np.zeros(len(data.labels))
    for i in range(len(data.kinds)):
        g = data.grasps_of(i)
        if len(g):
            T = torch.from_numpy(np.asarray(data.T_object_grasp[g], dtype=np.float64))
            with torch.no_grad():
                out[g] = criterion.logits(T, data.context(i, robot)).numpy()
    return out
