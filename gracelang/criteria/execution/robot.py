"""An arm from its robot description, loaded with Pinocchio, as a batched torch chain.

Pinocchio reads the description's URDF (joint placements, axes, limits, frames); the joints not
on the arm's chain (fingers, other branches) are locked, and `SerialChain` copies the chain from
the arm's `base_link` to the gripper's base (the flange placed by the mount) into torch tensors,
so that forward kinematics and Jacobians run over a whole batch of configurations at once. The
IK targets are gripper bases: T_base_grasp · T_grasp_base (`geometry.gripper_model`). The tests
check the chain against `pinocchio.forwardKinematics` / `computeFrameJacobian`.
"""

from __future__ import annotations

import functools
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import torch

from gracelang.criteria.execution import kinematics
from gracelang.criteria.execution.chain import SerialChain
from gracelang.errors import BackendError, BackendUnavailableError, require_module
from gracelang.geometry.gripper import gripper_model
from gracelang.robots import Robot, RobotError, file_hash, resolve_robot

BACKEND = "execution.reach"
PANDA_URDF = "example-robot-data/robots/panda_description/urdf/panda.urdf"
_AXES = {"RX": 0, "RY": 1, "RZ": 2}  # the joints the compiled kernel models
MOUNT_TOLERANCE = 1e-6  # a gripper frame of the arm's URDF must agree with the mount this well
REACH_MARGIN = 0.04  # [m] added to the farthest sampled TCP distance from the shoulder
REACH_ROUNDING = 0.05  # [m] the reach sphere's radius is rounded up to a multiple of this
REACH_SAMPLES = 4096  # configurations sampled (seeded) to find how far the chain stretches


def _share_dirs() -> list[Path]:
    """Candidate `cmeel.prefix/share` folders: beside pinocchio, under sys.prefix, site dirs."""
    dirs: list[Path] = []
    try:
        import pinocchio

        # .../cmeel.prefix/lib/python3.X/site-packages/pinocchio/__init__.py -> .../cmeel.prefix
        dirs.append(Path(pinocchio.__file__).resolve().parents[4] / "share")
    except ImportError:
        pass
    for base in (sys.prefix, *sys.path):
        for sub in (
            "cmeel.prefix/share",
            "share",
            f"lib/python{sys.version_info[0]}."
            f"{sys.version_info[1]}/site-packages/cmeel.prefix/share",
        ):
            dirs.append(Path(base) / sub)
    return dirs


def find_panda_urdf() -> Path:
    """The example-robot-data Panda URDF, or BackendUnavailableError saying how to get it."""
    for share in _share_dirs():
        candidate = share / PANDA_URDF
        if candidate.is_file():
            return candidate
    raise BackendUnavailableError(
        BACKEND,
        "the Panda URDF of example-robot-data was not found",
        "pip install example-robot-data pin",
    )


@dataclass(frozen=True)
class ArmModel:
    """The Pinocchio model of the arm's chain (other joints locked), its data, the torch chain
    to the gripper's base, the ready pose, and a sphere no target outside of can be reached."""

    name: str  # the robot's name
    model: Any  # pinocchio.Model, the chain's joints only
    data: Any  # pinocchio.Data
    chain: SerialChain
    urdf: Path
    ready: tuple[float, ...]  # [rad] the description's ready configuration
    shoulder: tuple[float, float, float]  # [m] the second joint's origin in the base frame
    max_reach: float  # [m] shoulder to gripper base, fully stretched, plus a margin
    T_grasp_base: torch.Tensor  # (4, 4) the gripper's base in the grasp frame: IK targets

    @property
    def q_ready(self) -> torch.Tensor:
        return torch.tensor(self.ready, dtype=torch.float64)


def _se3_matrix(placement: Any) -> np.ndarray:
    return np.asarray(placement.homogeneous, dtype=np.float64)


def _unsupported(robot: Robot, message: str) -> BackendError:
    return BackendError(BACKEND, f"robot {robot.name!r} ({robot.source}): {message}")


def _build(robot: Robot) -> ArmModel:
    """The kinematic model alone: `buildModelsFromUrdf` would also read every collision and
    visual mesh into geometry models that nothing here uses."""
    pin = require_module("pinocchio", BACKEND, "pin")
    arm = robot.arm
    try:
        full = pin.buildModelFromUrdf(str(arm.urdf))
    except Exception as e:  # pinocchio raises plain RuntimeError/ValueError
        raise BackendUnavailableError(BACKEND, f"pinocchio could not load {arm.urdf}: {e}") from e
    names = [j.name for j in arm.joints]
    locked = [j for j in range(1, full.njoints) if full.names[j] not in names]
    model = pin.buildReducedModel(full, locked, pin.neutral(full)) if locked else full
    if [model.names[j] for j in range(1, model.njoints)] != names:
        raise _unsupported(robot, f"the URDF's joints are not the chain {names}")
    axes = []
    for j in range(1, model.njoints):
        kind = model.joints[j].shortname().replace("JointModel", "")
        if kind not in _AXES or model.parents[j] != j - 1:
            raise _unsupported(
                robot,
                f"joint {model.names[j]} ({kind}) is not supported: the arm's kinematics model "
                "serial chains of revolute joints about a frame axis (RX, RY, RZ)",
            )
        axes.append(_AXES[kind])
    placements = np.stack([_se3_matrix(model.jointPlacements[j]) for j in range(1, model.njoints)])
    base = model.frames[model.getFrameId(arm.base_link)]
    T_universe_base = _se3_matrix(base.placement)
    if base.parentJoint != 0:
        raise _unsupported(robot, f"arm.base_link {arm.base_link!r} moves with the chain")
    if not np.array_equal(T_universe_base, np.eye(4)):  # a base_link below the URDF's root
        placements[0] = np.linalg.inv(T_universe_base) @ placements[0]
    T_last_frame = _gripper_base(robot, model)
    chain = SerialChain(
        placements=torch.from_numpy(placements),
        axes=tuple(axes),
        T_last_frame=torch.from_numpy(T_last_frame),
        lower=torch.from_numpy(np.array(model.lowerPositionLimit, dtype=np.float64)),
        upper=torch.from_numpy(np.array(model.upperPositionLimit, dtype=np.float64)),
    )
    shoulder = placements[0, :3, 3] + placements[0, :3, :3] @ placements[1, :3, 3]
    if len(axes) < 2:
        raise _unsupported(robot, "the chain needs at least two joints")
    return ArmModel(
        name=robot.name,
        model=model,
        data=model.createData(),
        chain=chain,
        urdf=arm.urdf,
        ready=tuple(float(v) for v in arm.ready),
        shoulder=(float(shoulder[0]), float(shoulder[1]), float(shoulder[2])),
        max_reach=_max_reach(chain, shoulder),
        T_grasp_base=torch.from_numpy(gripper_model(robot).T_grasp_base),
    )


def _gripper_base(robot: Robot, model: Any) -> np.ndarray:
    """(4, 4) the gripper's base in the last joint's frame: the URDF's own frame where the
    gripper is part of the arm's file (checked against the mount), else tip · mount."""
    arm, gripper = robot.arm, robot.gripper
    tip = model.frames[model.getFrameId(arm.tip_link)]
    if tip.parentJoint != model.njoints - 1:
        raise _unsupported(robot, f"arm.tip_link {arm.tip_link!r} is not after the last joint")
    T_tip_base = np.array(arm.T_flange_gripper, dtype=np.float64)
    mounted = _se3_matrix(tip.placement) @ T_tip_base
    if gripper.urdf == arm.urdf and gripper.base_link and model.existFrame(gripper.base_link):
        frame = model.frames[model.getFrameId(gripper.base_link)]
        own = _se3_matrix(frame.placement)
        if frame.parentJoint == model.njoints - 1 and np.allclose(
            own, mounted, atol=MOUNT_TOLERANCE
        ):
            return own
        raise _unsupported(
            robot, f"arm.mount disagrees with the URDF's placement of {gripper.base_link!r}"
        )
    return mounted


def _max_reach(chain: SerialChain, shoulder: np.ndarray) -> float:
    """[m] How far the gripper's base gets from the shoulder, at the farthest of seeded samples
    plus `REACH_MARGIN`, rounded up to `REACH_ROUNDING`: targets beyond are not retried."""
    gen = torch.Generator().manual_seed(0)
    u = torch.rand(REACH_SAMPLES, chain.dof, generator=gen, dtype=torch.float64)
    q = chain.lower + (chain.upper - chain.lower) * u
    with torch.no_grad():
        p = kinematics.fk(chain, q)[:, :3, 3]
    far = float((p - torch.from_numpy(shoulder)).norm(dim=-1).max()) + REACH_MARGIN
    return round(float(np.ceil(far / REACH_ROUNDING)) * REACH_ROUNDING, 6)


_MODELS: dict[tuple[object, ...], ArmModel] = {}


@functools.lru_cache(maxsize=16)
def load_arm(robot: Robot) -> ArmModel:
    """The arm of a robot description, built once per content (`robots.file_hash` of the arm,
    and the gripper's base and grasp frame, which the chain ends at and its targets use)."""
    key = (file_hash(robot, "arm"), robot.gripper.base_link, robot.gripper.T_base_grasp)
    if key not in _MODELS:
        _MODELS[key] = _build(robot)
    return _MODELS[key]


def load_panda() -> ArmModel:
    """The shipped Panda's arm."""
    return load_arm(resolve_robot("panda"))


def arm_for(robot: str | Robot, backend: str) -> ArmModel:
    """The arm model of a context's `robot` (a shipped name, a description file or a Robot);
    a bad description or an arm the kinematics cannot model is a BackendError of `backend`."""
    try:
        return load_arm(resolve_robot(robot))
    except RobotError as e:
        raise BackendError(backend, str(e)) from e
    except BackendUnavailableError:
        raise
    except BackendError as e:
        if e.backend == backend:
            raise
        raise BackendError(backend, str(e).removeprefix(f"{e.backend}: ")) from e
