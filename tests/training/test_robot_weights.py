"""stability.net for any gripper: weights by the gripper's hash, `gracec train stability` into
the user cache, the message when there are none, and the floating hands that label for it."""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np
import pybullet as pb
import pytest
import torch
from stability_testkit import box_context, good_grasp

from gracelang.cli import main
from gracelang.criteria.stability import NetStability
from gracelang.criteria.stability.weights import (
    SHIPPED,
    SHIPPED_GRIPPERS,
    cache_folder,
    gripper_key,
    weights_for,
)
from gracelang.errors import BackendError
from gracelang.robots import resolve_robot
from gracelang.sim import FloatingHand
from gracelang.sim.handgrasps import grasp_in_object
from tests.robots.box_gripper import write_box_robot


@pytest.fixture
def boxes(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """A Panda arm with a box gripper, and an empty user cache."""
    monkeypatch.setenv("GRACELANG_CACHE", str(tmp_path / "cache"))
    return write_box_robot(tmp_path)


def _grasps() -> torch.Tensor:
    return torch.from_numpy(good_grasp())[None]


def test_a_gripper_without_weights_fails_naming_the_command(boxes: Path) -> None:
    context = box_context()
    context.robot = str(boxes)
    with pytest.raises(BackendError, match=f"gracec train stability --robot {boxes}"):
        NetStability().logits(_grasps(), context)


def test_a_tiny_training_run_writes_weights_that_stability_net_loads(boxes: Path) -> None:
    out = io.StringIO()
    argv = ["train", "stability", "--robot", str(boxes), "--train", "2", "--heldout", "1"]
    code = main([*argv, "--grasps", "4", "--epochs", "1", "--workers", "0"], out, io.StringIO())
    assert code == 0, out.getvalue()
    key = gripper_key(resolve_robot(boxes))
    assert (cache_folder() / f"{key}.pt").is_file() and (cache_folder() / f"{key}.json").is_file()
    assert "labelled" in out.getvalue() and "ROC AUC" in out.getvalue()
    assert weights_for(resolve_robot(boxes)) == cache_folder() / f"{key}.pt"
    context = box_context()
    context.robot = str(boxes)
    assert torch.isfinite(NetStability().logits(_grasps(), context)).all()


def test_firm_labels_are_kept_apart_and_named_in_the_card(boxes: Path) -> None:
    import json

    from gracelang.training.robot_weights import data_folder

    out = io.StringIO()
    argv = ["train", "stability", "--robot", str(boxes), "--train", "2", "--heldout", "1"]
    argv += ["--grasps", "4", "--epochs", "1", "--workers", "0", "--label", "firm"]
    assert main(argv, out, io.StringIO()) == 0, out.getvalue()
    key = gripper_key(resolve_robot(boxes))
    manifest = json.loads((data_folder(key) / "firm" / "manifest.json").read_text())
    assert "firm: turned < 15°" in manifest["labeller"]
    assert json.loads((cache_folder() / f"{key}.json").read_text())["label"] == "firm"
    err = io.StringIO()
    assert main([*argv[:-1], "tight"], io.StringIO(), err) == 2
    assert "--label must be one of firm, held" in err.getvalue()


def test_the_panda_keeps_its_weights_and_both_2f85_robots_share_theirs() -> None:
    assert weights_for(resolve_robot("panda")) == SHIPPED
    ur5e, xarm7 = resolve_robot("ur5e_2f85"), resolve_robot("xarm7_2f85")
    assert gripper_key(ur5e) == gripper_key(xarm7)
    assert weights_for(ur5e) == weights_for(xarm7) == SHIPPED_GRIPPERS / f"{gripper_key(ur5e)}.pt"


def test_the_floating_2f85_closes_its_linkage_with_the_mimic_joints_following() -> None:
    with FloatingHand("can", "ur5e_2f85") as lab:
        outcome = lab.trial(grasp_in_object((0.15, 0, 0.09), (0, 0, -1), (1, 0, 0)))  # beside
        assert "dropped" in outcome.detail
        linkage = lab._hand.linkage
        assert linkage is not None and len(linkage.mimics) == 5
        q = pb.getJointState(lab.hand, linkage.actuated, physicsClientId=lab.client)[0]
        assert q == pytest.approx(0.8, abs=0.02)  # closed on nothing
        for joint, multiplier, offset in linkage.mimics:
            value = pb.getJointState(lab.hand, joint, physicsClientId=lab.client)[0]
            assert value == pytest.approx(multiplier * q + offset, abs=0.01)


def test_the_floating_2f85_holds_a_can_across_and_drops_it_beside() -> None:
    # grasp_in_object places the Panda's TCP; the 2F-85's palm starts there, above the can's
    # 12 cm top, and its pads reach 2.7 cm deeper
    with FloatingHand("can", "ur5e_2f85") as lab:
        across = lab.trial(grasp_in_object((0, 0, 0.125), (0, 0, -1), (1, 0, 0)))
        assert across.success, across.detail
        beside = lab.trial(grasp_in_object((0.15, 0, 0.125), (0, 0, -1), (1, 0, 0)))
        assert not beside.success


def test_a_box_gripper_floats_and_holds_a_can_across(boxes: Path) -> None:
    with FloatingHand("can", boxes) as lab:
        held = lab.trial(grasp_in_object((0, 0, 0.1), (0, 0, -1), (1, 0, 0)))
        assert held.success, held.detail
        assert np.isfinite(held.timings["total"])
