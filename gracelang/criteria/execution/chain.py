"""A serial chain of revolute joints as torch tensors: what forward kinematics, the Jacobians
and the IK solvers run on (`robot.load_arm` builds it from a robot description's URDF)."""

from __future__ import annotations

from dataclasses import dataclass

import torch


@dataclass(frozen=True)
class SerialChain:
    """A chain of revolute joints: placements (n, 4, 4) relative to the parent joint, axes (n,)."""

    placements: torch.Tensor  # (n, 4, 4) parent joint frame -> joint frame at q = 0
    axes: tuple[int, ...]  # joint axis index (0 x, 1 y, 2 z) in its own frame
    T_last_frame: torch.Tensor  # (4, 4) last joint -> target frame (the gripper's base)
    lower: torch.Tensor  # (n,) [rad]
    upper: torch.Tensor  # (n,) [rad]

    @property
    def dof(self) -> int:
        return len(self.axes)
