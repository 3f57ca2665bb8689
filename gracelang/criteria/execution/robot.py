"""The Panda arm from example-robot-data, loaded with Pinocchio, as a batched torch chain.

Pinocchio reads the URDF (joint placements, axes, limits, frames); `SerialChain` copies the
kinematic tree of the arm (fingers locked) into torch tensors so that forward kinematics and
Jacobians run over a whole batch of configurations at once. The tests check the chain against
`pinocchio.forwardKinematics` / `computeFrameJacobian`.
"""

from __future__ import annotations

import functools
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import torch

from gracelang.criteria.requires import require_module
from gracelang.errors import BackendUnavailableError

BACKEND = "execution.reach"
PANDA_URDF = "example-robot-data/robots/panda_description/urdf/panda.urdf"
HAND_FRAME = "panda_hand"  # the grasp-frame origin: T_world_panda_hand = T_world_grasp · Rz(-π/2)
TCP_FRAME = "panda_hand_tcp"
FINGER_JOINTS = ("panda_finger_joint1", "panda_finger_joint2")
Q_READY = (0.0, -0.785398, 0.0, -2.356194, 0.0, 1.570796, 0.785398)  # [rad] a well-conditioned pose
_AXES = {"RX": 0, "RY": 1, "RZ": 2}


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
class SerialChain:
    """A chain of revolute joints: placements (n, 4, 4) relative to the parent joint, axes (n,)."""

    placements: torch.Tensor  # (n, 4, 4) parent joint frame -> joint frame at q = 0
    axes: tuple[int, ...]  # joint axis index (0 x, 1 y, 2 z) in its own frame
    T_last_frame: torch.Tensor  # (4, 4) last joint -> target frame (panda_hand)
    lower: torch.Tensor  # (n,) [rad]
    upper: torch.Tensor  # (n,) [rad]

    @property
    def dof(self) -> int:
        return len(self.axes)


@dataclass(frozen=True)
class PandaModel:
    """The Pinocchio model (fingers locked), its data, and the torch chain to `panda_hand`."""

    model: Any  # pinocchio.Model, 7 arm joints
    data: Any  # pinocchio.Data
    hand_frame_id: int
    tcp_frame_id: int
    chain: SerialChain
    urdf: Path

    @property
    def q_ready(self) -> torch.Tensor:
        return torch.tensor(Q_READY, dtype=torch.float64)


def _se3_matrix(placement: Any) -> np.ndarray:
    return np.asarray(placement.homogeneous, dtype=np.float64)


@functools.lru_cache(maxsize=1)
def load_panda() -> PandaModel:
    """Load the Panda once per process with `pinocchio.buildModelFromUrdf`.

    The kinematic model alone: `buildModelsFromUrdf` also reads every collision and visual
    mesh (0.5 s of CPU) into geometry models that nothing here uses; the model is the same.
    """
    pin = require_module("pinocchio", BACKEND, "pin")
    urdf = find_panda_urdf()
    try:
        full = pin.buildModelFromUrdf(str(urdf))
    except Exception as e:  # pinocchio raises plain RuntimeError/ValueError
        raise BackendUnavailableError(BACKEND, f"pinocchio could not load {urdf}: {e}") from e
    locked = [full.getJointId(name) for name in FINGER_JOINTS if full.existJointName(name)]
    model = pin.buildReducedModel(full, locked, pin.neutral(full))
    hand = model.getFrameId(HAND_FRAME)
    frame = model.frames[hand]
    axes = []
    for j in range(1, model.njoints):
        kind = model.joints[j].shortname().replace("JointModel", "")
        if kind not in _AXES or model.parents[j] != j - 1:
            raise BackendUnavailableError(BACKEND, f"joint {model.names[j]} ({kind}) unsupported")
        axes.append(_AXES[kind])
    placements = np.stack([_se3_matrix(model.jointPlacements[j]) for j in range(1, model.njoints)])
    chain = SerialChain(
        placements=torch.from_numpy(placements),
        axes=tuple(axes),
        T_last_frame=torch.from_numpy(_se3_matrix(frame.placement)),
        lower=torch.from_numpy(np.array(model.lowerPositionLimit, dtype=np.float64)),
        upper=torch.from_numpy(np.array(model.upperPositionLimit, dtype=np.float64)),
    )
    if frame.parentJoint != model.njoints - 1:
        raise BackendUnavailableError(BACKEND, f"{HAND_FRAME} is not attached to the last joint")
    return PandaModel(model, model.createData(), hand, model.getFrameId(TCP_FRAME), chain, urdf)


def panda_for(robot: str, backend: str) -> PandaModel:
    """The Panda model for a context's `robot`, the only arm with a built-in model."""
    if robot != "panda":
        raise BackendUnavailableError(
            backend,
            f"no kinematic model for robot {robot!r}",
            "the built-in model is 'panda' (example-robot-data)",
        )
    return load_panda()
