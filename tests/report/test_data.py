"""Packing of a report's data: counts, the downsampling bound, colours, one entry per grasp."""

from __future__ import annotations

import base64
import json

import numpy as np
import pytest

from gracelang.geometry.gripper import MAX_OPENING, TCP_OFFSET, hand_boxes
from gracelang.report import DrawnGrasps, Outcome, ReportError, SceneCloud
from gracelang.report.data import downsample, first_failing, pack_cloud, pack_grasps
from gracelang.report.demo import demo_cloud, demo_grasps


def decode(text: str, dtype: type) -> np.ndarray:
    return np.frombuffer(base64.b64decode(text), dtype=dtype)


def small_set(p: np.ndarray, levels: tuple[int, ...] = (0, 1, 1)) -> DrawnGrasps:
    n = len(p)
    holds = np.stack([p[:, np.array(levels) == k].prod(axis=1) > 0.5 for k in range(2)], 1)
    satisfied = np.cumprod(holds, axis=1).sum(axis=1)  # levels that hold from the top
    return DrawnGrasps(
        "a",
        np.tile(np.eye(4), (n, 1, 1)),
        -np.arange(1, n + 1, dtype=float),
        ("s", "e", "c"),
        levels,
        p,
        satisfied,
        {0: Outcome(True, "success")},
    )


@pytest.mark.parametrize("n, budget", [(50, 100), (5_000, 1_000), (200_000, 30_000)])
def test_downsample_keeps_at_most_the_budget_and_every_label(n: int, budget: int) -> None:
    rng = np.random.default_rng(0)
    labels = rng.choice(4, n, p=[0.9, 0.08, 0.015, 0.005])
    keep = downsample(labels, budget)
    assert len(keep) <= budget and len(np.unique(keep)) == len(keep)
    assert np.all(np.diff(keep) > 0)
    assert set(labels[keep]) == set(labels)  # even the 0.5 % label is still there
    if n > budget:
        assert len(keep) > 0.95 * budget  # the budget is used, not wasted


def test_focus_labels_are_kept_densest() -> None:
    labels = np.repeat([0, 1], [100_000, 4_000])
    keep = downsample(labels, 10_000, focus=np.array([False, True]))
    assert (labels[keep] == 1).sum() == 4_000  # the target whole, the rest thinned


def test_pack_cloud_counts_positions_and_colours_per_part() -> None:
    cloud = demo_cloud(20_000)
    packed = pack_cloud(cloud, max_points=5_000)
    positions = decode(packed["positions"], np.float32).reshape(-1, 3)
    labels = decode(packed["labels"], np.uint16)
    assert packed["count"] == len(positions) == len(labels) <= 5_000
    assert packed["total"] == 20_000
    assert [e["name"] for e in packed["legend"]] == list(cloud.names)
    colours = [e["color"] for e in packed["legend"]]
    assert len(set(colours)) == len(colours)  # one colour per object or part
    assert sum(e["count"] for e in packed["legend"]) == packed["count"]
    # the packed points are original points of their label
    handle = cloud.points_world[cloud.labels == 3]
    packed_handle = positions[labels == 3]
    assert (
        len(packed_handle)
        and np.abs(packed_handle[:, None] - handle[None]).sum(-1).min(1).max() < 1e-6
    )


def test_one_entry_per_grasp_with_the_first_failing_criterion() -> None:
    p = np.array([[0.9, 0.9, 0.9], [0.9, 0.2, 0.9], [0.3, 0.9, 0.9], [0.9, 0.6, 0.6]])
    grasps = small_set(p)
    packed = pack_grasps(grasps)
    entries = packed["grasps"]
    assert [g["rank"] for g in entries] == [1, 2, 3, 4]
    assert [g["fails"] for g in entries] == [None, "e", "s", "e"]  # 0.6 * 0.6 fails as a level
    assert entries[0]["outcome"] == {
        "success": True,
        "category": "success",
        "detail": "",
        "firm": False,
        "grip": "",
    }
    assert entries[1]["outcome"] is None
    assert packed["levels"] == [["s"], ["e", "c"]]
    assert np.allclose(np.reshape(entries[2]["T"], (4, 4)), np.eye(4))
    assert first_failing(grasps).tolist() == [-1, 1, 0, 1]


def test_pack_grasps_caps_the_count_and_draws_the_gripper_model() -> None:
    grasps = demo_grasps(80)
    packed = pack_grasps(grasps, max_grasps=50)
    assert len(packed["grasps"]) == 50 and packed["total"] == 80
    boxes = packed["hand"]["boxes"]
    model = hand_boxes(MAX_OPENING)
    assert [b["name"] for b in boxes] == [b.name for b in model]
    for packed_box, box in zip(boxes, model, strict=True):
        assert np.allclose(packed_box["center"], box.center)
        assert np.allclose(packed_box["half"], box.half_extents)
    json.dumps(packed, allow_nan=False)  # valid JSON, no NaN


def test_the_page_draws_the_robots_own_gripper() -> None:
    """A UR5e run's page draws the 2F-85 (its boxes, 8.6 cm open, TCP 13 cm out), not the Panda
    hand."""
    from dataclasses import replace

    from gracelang.geometry.gripper import gripper_model

    hand = gripper_model("ur5e_2f85")
    packed = pack_grasps(replace(demo_grasps(5), hand=hand))["hand"]
    assert packed["tcp"] == hand.tcp_offset != TCP_OFFSET
    assert packed["opening"] == hand.max_opening
    for packed_box, box in zip(packed["boxes"], hand.hand_boxes(), strict=True):
        assert np.allclose(packed_box["center"], box.center)
        assert np.allclose(packed_box["half"], box.half_extents)


def test_mismatched_inputs_name_what_is_wrong() -> None:
    with pytest.raises(ReportError, match="labels for"):
        SceneCloud(np.zeros((3, 3)), np.zeros(2), ("a",))
    with pytest.raises(ReportError, match="index"):
        SceneCloud(np.zeros((2, 3)), np.array([0, 1]), ("a",))
    with pytest.raises(ReportError, match="probability columns"):
        DrawnGrasps(
            "a", np.tile(np.eye(4), (2, 1, 1)), [-1, -1], ("s",), (0,), np.ones((2, 2)), [1, 1]
        )
    with pytest.raises(ReportError, match="utility needs 2"):
        DrawnGrasps("a", np.tile(np.eye(4), (2, 1, 1)), [-1], ("s",), (0,), np.ones((2, 1)), [1, 1])
