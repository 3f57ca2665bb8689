"""The network weights of a gripper: shipped inside the package, else trained into the user cache.

Weights are keyed by the gripper part's content hash (`robots.file_hash(robot, "gripper")`), so
robots that share a gripper (the UR5e and the xArm7 with their 2F-85) share its weights, and an
edited gripper file is never scored with stale ones. The Panda hand's are `SHIPPED`; other
shipped grippers' are in `SHIPPED_GRIPPERS`; `gracec train stability --robot NAME|FILE` writes a
gripper's into `cache_folder()`. Weights are a plain state dict of tensors read with
`torch.load(weights_only=True)`, which refuses pickled code; the JSON card beside them gives the
architecture.
"""

from __future__ import annotations

import functools
import json
from pathlib import Path

import torch

from gracelang.cache import cache_root
from gracelang.criteria.stability.model import StabilityNet
from gracelang.errors import BackendError
from gracelang.geometry.gripper import gripper_model
from gracelang.robots import DEFAULT_ROBOT, Robot, file_hash, resolve_robot
from gracelang.robots.shipped import FOLDER as SHIPPED_ROBOTS

SHIPPED = Path(__file__).parent / "weights" / "stability_net.pt"  # the Panda hand's
SHIPPED_GRIPPERS = Path(__file__).parent / "weights" / "grippers"  # {gripper hash}.pt


def card_path(weights: Path) -> Path:
    return weights.with_suffix(".json")


def cache_folder() -> Path:
    """Where `gracec train stability` keeps a gripper's weights: `stability` in the user cache."""
    return cache_root() / "stability"


@functools.lru_cache(maxsize=16)
def gripper_key(robot: Robot) -> str:
    """The gripper part's content hash: the name of its weights."""
    return file_hash(robot, "gripper")


def train_command(robot: Robot) -> str:
    """The command that trains weights for `robot`'s gripper."""
    shipped = robot.source.parent == SHIPPED_ROBOTS
    return f"gracec train stability --robot {robot.name if shipped else robot.source}"


def weights_for(robot: Robot) -> Path:
    """The weights file of `robot`'s gripper: shipped, else cached; BackendError naming the
    command that trains them when there are none."""
    key = gripper_key(robot)
    if key == gripper_key(resolve_robot(DEFAULT_ROBOT)):
        return SHIPPED
    for folder in (SHIPPED_GRIPPERS, cache_folder()):
        path = folder / f"{key}.pt"
        if path.is_file():
            return path
    raise BackendError(
        "stability.net",
        f"no weights for the gripper of robot {robot.name!r} ({robot.source}); train them "
        f"with `{train_command(robot)}` (under 15 minutes on 2 cores), or use "
        "stability.antipodal, which needs none",
    )


@functools.lru_cache(maxsize=8)
def load_network(path: str = "", double: bool = False, robot: Robot | None = None) -> StabilityNet:
    """The network in eval mode with its weights loaded; `path` empty means the shipped (Panda)
    weights, `robot` the gripper whose geometry the network places its points by (the Panda's
    by default).

    `double` gives a float64 copy (gradient checks); the criterion runs in float32.
    """
    weights = Path(path) if path else SHIPPED
    try:
        card = json.loads(card_path(weights).read_text())
        state = torch.load(weights, map_location="cpu", weights_only=True)
        hand = gripper_model(robot if robot is not None else DEFAULT_ROBOT)
        model = StabilityNet(**card["architecture"], hand=hand)
        model.load_state_dict(state)
    except (OSError, ValueError, KeyError, RuntimeError) as e:
        raise BackendError("stability.net", f"cannot load weights {weights}: {e}") from e
    model.eval()
    if double:
        model.double()
    for parameter in model.parameters():
        parameter.requires_grad_(False)  # gradients flow to the grasps, never to the weights
    return model
