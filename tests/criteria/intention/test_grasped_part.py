"""`grasped_part`: which part lies between the finger pads of a grasp."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from gracelang.context import ObjectCloud
from gracelang.criteria.intention import grasped_part, grasped_part_counts
from gracelang.geometry.gripper import TCP_OFFSET


def _rod_cloud() -> ObjectCloud:
    """A rod along world x: handle for x < 0, blade for x > 0, 1 mm spacing."""
    x = np.linspace(-0.1, 0.1, 201)
    points = np.stack([x, np.zeros_like(x), np.zeros_like(x)], axis=1)  # (201, 3) [m]
    labels = (x > 0).astype(np.int64)
    return ObjectCloud(points, None, labels, ("handle", "blade"), "knife")


def _top_down(x: float, z_tcp: float = 0.0, yaw: float = 0.0) -> np.ndarray:
    """A grasp approaching down -z whose TCP sits at (x, 0, z_tcp), closing across the rod."""
    c, s = np.cos(yaw), np.sin(yaw)
    R = np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]])  # x->y, z->-z
    R = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]]) @ R
    T = np.eye(4)
    T[:3, :3] = R
    T[:3, 3] = np.array([x, 0.0, z_tcp]) - R[:, 2] * TCP_OFFSET
    return T


def test_grasps_on_either_side_name_their_part() -> None:
    cloud = _rod_cloud()
    T = np.stack([_top_down(-0.05), _top_down(0.05)])
    assert grasped_part(T, cloud) == ["handle", "blade"]
    counts = grasped_part_counts(T, cloud)
    # the finger width (2.2 cm) along the rod at 1 mm spacing: about 22 points, all one part
    assert counts.shape == (2, 2)
    assert 18 <= counts[0, 0] <= 24 and counts[0, 1] == 0
    assert counts[1, 0] == 0 and 18 <= counts[1, 1] <= 24


def test_a_grasp_beside_the_object_holds_nothing() -> None:
    cloud = _rod_cloud()
    lifted = _top_down(-0.05, z_tcp=0.03)  # fingertips 2 cm above the rod
    assert grasped_part(lifted[None], cloud) == [None]
    # grown by 3 cm the region reaches the rod again
    assert grasped_part(lifted[None], cloud, margin=0.03) == ["handle"]


def test_straddling_grasp_takes_the_majority() -> None:
    cloud = _rod_cloud()
    along = _top_down(0.02, yaw=np.pi / 2)  # closing along the rod: 8 cm, mostly blade
    counts = grasped_part_counts(along[None], cloud)[0]
    assert counts[0] > 0 and counts[1] > counts[0]
    assert grasped_part(torch.as_tensor(along[None]), cloud) == ["blade"]


def test_unlabelled_cloud_is_an_error() -> None:
    cloud = ObjectCloud(np.zeros((3, 3)), None, None, (), None)
    with pytest.raises(ValueError, match="part labels"):
        grasped_part(np.eye(4)[None], cloud)


def test_hold_task_asks_only_that_the_fingers_close_on_the_object() -> None:
    """`intention.region(task = "hold")`, the stand-in for stability in rules/*_holds.grace."""
    from gracelang.context import Context
    from gracelang.criteria.intention import RegionIntention

    cloud = _rod_cloud()
    context = Context.from_arrays(
        cloud.points,
        part_labels=cloud.part_labels,
        part_names=cloud.part_names,
        object_kind="knife",
    )
    holds = RegionIntention(task="hold", radius=0.001, sharpness=1000.0)
    T = torch.as_tensor(
        np.stack([_top_down(-0.05), _top_down(0.05), _top_down(-0.05, z_tcp=0.02)])
    )  # on the handle, on the blade, fingertips 1 cm above the rod
    p = torch.sigmoid(holds.logits(T, context))
    assert p[0] > 0.99 and p[1] > 0.99
    assert p[2] < 0.01


def test_the_region_is_the_grippers_the_criterion_models() -> None:
    """The 2F-85's fingers reach 4.8 cm deeper than the Panda's: a grasp with the rod in the
    middle of the Panda's fingers (8.6 cm along the approach) holds nothing with the 2F-85's
    region (10.3 .. 16.4 cm), and intention.region on a UR5e context measures from it."""
    from gracelang.context import Context
    from gracelang.criteria.intention.region import RegionIntention
    from gracelang.geometry.gripper import gripper_model

    cloud = _rod_cloud()
    T = _top_down(-0.05, z_tcp=-0.0177)[None]  # the rod 8.57 cm along the approach
    deep = gripper_model("ur5e_2f85").finger_region()
    assert grasped_part(T, cloud) == ["handle"]
    assert grasped_part(T, cloud, region=deep) == [None]
    criterion = RegionIntention(task="handover")
    d = {}
    for robot in ("panda", "ur5e_2f85"):
        context = Context.from_arrays(
            cloud.points, part_labels=cloud.part_labels, part_names=cloud.part_names,
            object_kind="knife", robot=robot,
        )  # fmt: skip
        with torch.no_grad():
            d[robot] = float(criterion.distances(torch.as_tensor(T), context).object[0])
    assert d["panda"] < 0.0 and d["ur5e_2f85"] > 0.015
