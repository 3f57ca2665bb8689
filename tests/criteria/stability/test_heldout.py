"""The shipped weights on the shipped held-out set (object kinds never seen in training)."""

from __future__ import annotations

import numpy as np

from gracelang.criteria.stability import AntipodalStability, NetStability
from gracelang.criteria.stability.weights import SHIPPED
from gracelang.training.dataset import StabilityData, load_packed
from gracelang.training.metrics import criterion_logits, roc_auc


def every_third_object() -> StabilityData:
    data = load_packed(SHIPPED.parent / "heldout.npz")
    keep = np.arange(0, len(data.kinds), 3)
    grasp = np.isin(data.instance, keep)
    renumber = np.full(len(data.kinds), -1)
    renumber[keep] = np.arange(len(keep))
    return StabilityData(
        data.kinds[keep],
        data.points[keep],
        data.normals[keep],
        data.T_object_grasp[grasp],
        data.labels[grasp],
        renumber[data.instance[grasp]],
    )


def test_heldout_kinds_are_not_training_kinds():
    import json

    card = json.loads(SHIPPED.with_suffix(".json").read_text())
    heldout = set(load_packed(SHIPPED.parent / "heldout.npz").kinds)
    assert heldout.isdisjoint(card["dataset"]["train_kinds"])


def test_both_classifiers_rank_heldout_grasps_and_the_network_ranks_better():
    data = every_third_object()
    assert 0.2 < data.labels.mean() < 0.8
    net = roc_auc(criterion_logits(NetStability(), data), data.labels)
    analytic = roc_auc(criterion_logits(AntipodalStability(), data), data.labels)
    assert analytic > 0.7
    assert net > 0.85
    assert net > analytic
