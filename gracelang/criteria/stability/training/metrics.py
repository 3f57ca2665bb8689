"""Accuracy and ROC AUC of a classifier's logits against 0/1 labels (numpy, no extra deps)."""

from __future__ import annotations

import numpy as np
from scipy.stats import rankdata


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
