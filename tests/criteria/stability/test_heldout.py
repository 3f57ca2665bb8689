"""The shipped weights on the shipped held-out set (object kinds never seen in training)."""

from __future__ import annotations

import numpy as np
import pytest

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


def test_the_2f85_weights_rank_the_2f85_s_heldout_grasps():
    """The 2F-85's held-out split (its floating-hand labels, kinds never trained on), as the
    weights' card reports it."""
    import json

    from gracelang.criteria.stability.weights import SHIPPED_GRIPPERS, gripper_key
    from gracelang.robots import resolve_robot

    key = gripper_key(resolve_robot("ur5e_2f85"))
    data = load_packed(SHIPPED_GRIPPERS / f"{key}_heldout.npz")
    card = json.loads((SHIPPED_GRIPPERS / f"{key}.json").read_text())
    assert set(data.kinds).isdisjoint(card["dataset"]["train_kinds"])
    auc = roc_auc(criterion_logits(NetStability(), data, "xarm7_2f85"), data.labels)
    assert auc >= 0.9
    assert auc == pytest.approx(card["heldout"]["auc"], abs=1e-3)
