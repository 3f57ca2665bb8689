"""Every registered criterion backend's gradient against central differences (`gradcheck`).

Each family has one fixture: a small realistic context, built once per module and robot, and
grasps at which every backend of the family is smooth. A backend is checked in its family's
context; a backend whose family has no fixture fails, so a new family cannot go unchecked.
No schema declares a backend non-differentiable (`Criterion.logits` promises the gradient), so
none is exempt.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np
import pytest
import torch
from gradcheck import assert_tangent_gradients
from stability_testkit import box_cloud, good_grasp, grasp, poor_grasps, tensor

from gracelang.context import Box, Context, ObjectCloud, SceneGeometry
from gracelang.criteria.base import Criterion
from gracelang.criteria.execution import kinematics
from gracelang.criteria.execution.robot import arm_for
from gracelang.criteria.registry import REGISTRY
from gracelang.criteria.stability import NetStability
from gracelang.geometry import se3
from gracelang.geometry.gripper import gripper_model
from gracelang.robots import shipped_names
from tests.criteria.collision.collision_scenes import grasps_near_object, shelf_boxes, shelf_cloud
from tests.criteria.intention.intent_testkit import stick_cloud, top_down_grasps

ROBOTS = tuple(shipped_names())  # the robots the families' contexts are built for
TOLERANCE = 1e-4  # of each grasp's gradient scale, unless a family says otherwise
MARGIN = 1e-3  # [m] a selected grasp's distances stay this far from a threshold


@dataclass(frozen=True)
class Family:
    """A family's context and grasps (B, 4, 4), and where a backend is checked otherwise."""

    context: Context
    grasps: torch.Tensor
    tolerances: Mapping[str, float] = field(default_factory=dict)  # backend -> tolerance
    classes: Mapping[str, type[Criterion]] = field(default_factory=dict)  # backend -> class

    def criterion(self, name: str) -> Criterion:
        """The backend with its default settings."""
        return self.classes.get(name, REGISTRY.get(name))()


class Float64Net(NetStability):
    """stability.net computed in float64: in float32 central differences are noise."""

    double = True


@pytest.fixture(scope="module", params=ROBOTS)
def robot(request: pytest.FixtureRequest) -> str:
    return request.param


@pytest.fixture(scope="module")
def stability_gradients(robot: str) -> Family:
    """A carton's cloud with normals; a grasp across it, one off-centre and tilted, and one
    closing 45° off its faces (outside the friction cone, where the score still slopes), each
    moved back along its approach so that the robot's closed fingertips are where the Panda's
    are (as the sampler places them)."""
    points, normals = box_cloud()
    context = Context.from_arrays(points, object_normals=normals, object_kind="box", robot=robot)
    shifted = grasp([0.012, 0.004, 0.045], [0.1, 0, -1], [1, 0.2, 0])
    back = np.eye(4)
    back[2, 3] = -(gripper_model(robot).grip_tip_depth - gripper_model("panda").grip_tip_depth)
    grasps = tensor(np.stack([good_grasp(), shifted, poor_grasps()[2]]) @ back)
    return Family(context, grasps, classes={"stability.net": Float64Net})


@pytest.fixture(scope="module")
def execution_gradients(robot: str) -> Family:
    """Grasps the arm reaches at configurations around its ready pose (IK converges: the
    solution is an implicit function of the grasp), on a base turned and moved in the world,
    with a wall beyond them that the arm's paths to some of them pass near (execution.plan).

    execution.reach and execution.plan: the pre-grasp's solution, found from the grasp's,
    follows it in the self-motion null space to first order only (DLS does not land exactly on
    the nearest solution): 1 % and 0.2 % of the gradient at the worst of these grasps.
    """
    model = arm_for(robot, "execution.reach")
    gen = torch.Generator().manual_seed(1)
    spread = 2 * torch.rand(6, model.chain.dof, generator=gen, dtype=torch.float64) - 1
    q = model.q_ready + 0.4 * spread
    q = torch.minimum(torch.maximum(q, model.chain.lower), model.chain.upper)
    T_world_base = se3.exp(torch.tensor([-0.4, 0.1, 0.02, 0.0, 0.0, 0.3], dtype=torch.float64))
    T_hand_grasp = se3.inverse(model.T_grasp_base[None])
    T_base_hand = kinematics.fk(model.chain, q)
    grasps = T_world_base @ T_base_hand @ T_hand_grasp
    wall = _wall_beyond(T_base_hand[:, :3, 3], T_world_base)
    context = Context(T_world_base=T_world_base.numpy(), environment_points=wall, robot=robot)
    return Family(context, grasps, tolerances={"execution.reach": 2e-2, "execution.plan": 1e-2})


def _wall_beyond(hands_base: torch.Tensor, T_world_base: torch.Tensor) -> np.ndarray:
    """(N, 3) [m] world points of a wall 1 cm apart, across the base frame's x 12 cm beyond the
    farthest hand (B, 3): execution.plan's paths pass within its horizon of it."""
    y, z = np.mgrid[-0.6:0.6:0.01, -0.2:1.2:0.01].reshape(2, -1)
    wall_base = np.stack((np.full_like(y, float(hands_base[:, 0].max()) + 0.12), y, z), 1)
    T = T_world_base.numpy()
    return wall_base @ T[:3, :3].T + T[:3, 3]


def _shelf_context(robot: str) -> Context:
    """A shelf as exact boxes and as a sensed cloud of its faces (2 mm noise), with a carton
    standing on its middle board."""
    rng = np.random.default_rng(0)
    boxes = []
    for centre, half in shelf_boxes():
        T_world_box = np.eye(4)
        T_world_box[:3, 3] = centre
        boxes.append(Box(T_world_box, half))
    cloud = shelf_cloud(20000, seed=0) + rng.normal(scale=0.002, size=(20000, 3))
    carton, _ = box_cloud(1500, seed=1)  # 4 × 8 × 12 cm, centred at the origin
    on_board = carton[:, [1, 0, 2]] + np.array([0.65, 0.0, 0.61 + 0.06])  # 4 cm across y
    return Context(
        object=ObjectCloud(on_board, kind="box"),
        environment_points=cloud,
        scene=SceneGeometry(boxes=tuple(boxes)),
        robot=robot,
    )


def _smooth_for_collision(context: Context, candidates: torch.Tensor) -> torch.Tensor:
    """(B,) which candidates suit every collision backend: IK reaches the grasp and its
    pre-grasp (the arm's solution is then an implicit function of the grasp), the distance of
    every backend with a horizon is short of it (beyond it the logit is capped: no gradient),
    and the arm is clear at the first IK solution (below its clearance collision.robot's
    `free_arm` may switch configurations)."""
    with torch.no_grad():
        solved = REGISTRY.create("execution.reach").solve(candidates, context)
        keep = (solved["grasp_distance"] < 1e-4) & (solved["pregrasp_distance"] < 1e-4)
        for name in (n for n in REGISTRY.names() if n.startswith("collision.")):
            criterion = REGISTRY.create(name)
            if not hasattr(criterion, "horizon"):
                continue
            d = criterion.distances(candidates, context)
            keep &= d < criterion.horizon - MARGIN
            if name == "collision.robot":
                # clear at the first IK solution: the free-arm search keeps it, and the
                # context's memory of searches cannot switch it between the differences
                first = type(criterion)(free_arm=False).distances(candidates, context)
                keep &= (d > criterion.settings["clearance"] + MARGIN) & (
                    first > criterion.settings["clearance"] + MARGIN
                )
    return keep


@pytest.fixture(scope="module")
def collision_gradients(robot: str) -> Family:
    """Grasps reaching into the shelf towards the carton, the first four of 64 at which every
    collision backend is smooth (`_smooth_for_collision`): the hand near or into the board and
    the carton, the arm a few centimetres from the shelf."""
    context = _shelf_context(robot)
    candidates = grasps_near_object(64, seed=2)
    chosen = candidates[_smooth_for_collision(context, candidates)][:4]
    assert len(chosen) == 4, "too few grasps suit every collision backend"
    return Family(context, chosen)


@pytest.fixture(scope="module")
def intention_gradients(robot: str) -> Family:
    """A knife's part-labelled cloud, the task "use" (the handle preferred); grasps on the
    handle, on the boundary between the parts and on the blade, 1 cm above the stick."""
    points, labels = stick_cloud()
    context = Context.from_arrays(
        points,
        part_labels=labels,
        part_names=("handle", "blade"),
        object_kind="knife",
        task="use",
        robot=robot,
    )
    grasps = top_down_grasps(np.array([-0.012, 0.004, 0.02]), height=0.01, yaw=0.2)
    return Family(context, grasps)


def family_of(name: str, request: pytest.FixtureRequest) -> Family:
    """The fixture `<family>_gradients` of backend `name`, or a failure that names it."""
    family = name.split(".")[0]
    try:
        return request.getfixturevalue(f"{family}_gradients")
    except pytest.FixtureLookupError:
        pytest.fail(
            f"backend {name!r} has no gradient check: its family {family!r} needs a fixture "
            f"`{family}_gradients` in tests/criteria/test_gradients.py",
            pytrace=False,
        )


@pytest.mark.parametrize("name", REGISTRY.names())
def test_gradient_matches_central_differences(
    name: str, robot: str, request: pytest.FixtureRequest
) -> None:
    family = family_of(name, request)
    criterion = family.criterion(name)
    assert_tangent_gradients(
        criterion, family.grasps, family.context, family.tolerances.get(name, TOLERANCE)
    )


def test_a_backend_of_a_family_without_a_fixture_fails_by_name(
    request: pytest.FixtureRequest,
) -> None:
    with pytest.raises(pytest.fail.Exception, match=r"'gripper\.suction'"):
        family_of("gripper.suction", request)


class DoubledHeight(Criterion):
    """logit = z whose autograd gradient is twice the true one: what the check must catch."""

    def logits(self, T_world_grasp: torch.Tensor, context: object) -> torch.Tensor:
        z = T_world_grasp[:, 2, 3]
        return z.detach() + 2 * (z - z.detach())


def test_the_check_catches_a_wrong_gradient() -> None:
    T = se3.exp(torch.tensor([[0.1, 0.2, 0.3, 0.4, -0.2, 0.1]], dtype=torch.float64))
    with pytest.raises(AssertionError, match="grasp 0: error"):
        assert_tangent_gradients(DoubledHeight(), T, Context())
