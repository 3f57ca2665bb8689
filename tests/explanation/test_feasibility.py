"""What a run says before executing when no grasp satisfies every level."""

from __future__ import annotations

import numpy as np
import torch

from gracelang.compiler.evaluation import Evaluation
from gracelang.explanation.feasibility import infeasibility
from gracelang.optim.result import OptimizationResult
from gracelang.report import SceneCloud

CRITERIA = ("stable", "reachable", "clear")


def _result(p: list[list[float]]) -> OptimizationResult:
    logits = torch.logit(torch.tensor(p, dtype=torch.float64))
    evaluation = Evaluation(CRITERIA, logits, (0, 1, 1), 2)
    grasps = torch.eye(4, dtype=torch.float64).repeat(len(p), 1, 1)
    return OptimizationResult("grace", {}, grasps, evaluation, evaluation, ())


def test_names_the_level_no_grasp_reaches_and_the_criterion_that_blocks() -> None:
    result = _result([[0.9, 0.9, 0.2], [0.9, 0.95, 0.004], [0.1, 0.9, 0.9]])
    text = infeasibility(result)
    assert text is not None
    assert text.startswith("no grasp reaches level 2 (reachable & clear): `clear` (best p 0.20)")
    assert "among the 2 grasps that satisfy level 1" in text
    assert infeasibility(_result([[0.9, 0.9, 0.2], [0.9, 0.9, 0.9]])) is None


def test_names_the_body_the_hand_of_the_best_grasp_touches() -> None:
    result = _result([[0.9, 0.9, 0.2]])
    board = np.array([[0.0, 0.0, 0.03], [0.5, 0.5, 0.5]])  # one point inside the palm
    target = np.zeros((1, 3))
    cloud = SceneCloud(
        np.concatenate([board, target]), np.array([0, 0, 1]), ("board", "mug: body"), (False, True)
    )
    text = infeasibility(result, cloud)
    assert text is not None and text.endswith("the hand of grasp 1 comes within 0 mm of `board`")
    far = SceneCloud(board[1:] + 1.0, np.array([0]), ("board",), (False,))
    assert "the hand" not in (infeasibility(result, far) or "")


def test_the_hand_is_the_robot_s_and_its_closing_sweep_counts() -> None:
    """A point 1 cm in front of the 2F-85's open fingertips, 2 cm off the closing axis, is in
    the space its tips sweep as the linkage closes (1.4 cm deep there): the UR5e's hand
    reaches it; the Panda's parallel fingers, 3.6 cm shorter, do not come within 2 cm."""
    from gracelang.geometry.gripper import gripper_model

    hand = gripper_model("ur5e_2f85")  # the hand of the robot the text is asked for
    point = np.array([[0.02, 0.0, hand.fingertip_at() + 0.01]])
    cloud = SceneCloud(
        np.concatenate([point, np.zeros((1, 3))]),
        np.array([0, 1]),
        ("table", "fork"),
        (False, True),
    )
    result = _result([[0.9, 0.9, 0.2]])
    text = infeasibility(result, cloud, "ur5e_2f85")
    assert text is not None and text.endswith("comes within 0 mm of `table`")
    assert "the hand" not in (infeasibility(result, cloud) or "")  # the Panda's
