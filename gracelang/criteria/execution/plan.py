"""`execution.plan`: whether a collision-free motion from the ready pose to the pre-grasp exists.

The executor plans that motion (a checked straight line, else RRT-Connect) in the simulator; a
planner is far too slow for an optimizer that scores thousands of grasps a second. This
criterion checks a few short joint paths instead, at the pre-grasp IK solution that
`execution.arm` already solved for `execution.reach`: the straight line and two paths through a
via configuration that moves the hand up or down halfway. The arm's spheres are measured along
each path with `collision.arm_clearance` (the same obstacles, culling and gradient as
`collision.robot`), and the logistic in the best path's clearance is calibrated against the
planner (`benchmarks/bench_plan.py`).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import torch

from gracelang.criteria.catalog import builtin_params
from gracelang.criteria.collision import arm_clearance
from gracelang.criteria.collision.culling import KEEP
from gracelang.criteria.execution import kinematics
from gracelang.criteria.execution.robot import ArmModel
from gracelang.criteria.registry import register
from gracelang.geometry.validate import require_grasps

if TYPE_CHECKING:
    from gracelang.context import Context

SATURATION = 10.0  # logit at which the horizon sits: p = 0.99995, where a path is sure
VIAS = ("up", "down")  # the via configurations (`_via`)
VIA_DAMPING = 0.05  # λ of the damped pseudo-inverse that moves the hand to the via [m]


@register("execution.plan")
class PlanCriterion(arm_clearance.ArmClearanceCriterion):
    """Path existence: p = σ(C (d_path - clearance)), d_path the clearance of the best path.

    Paths run from the ready pose q_r to the pre-grasp's IK solution q* (the grasp's when
    `pregrasp` is 0), each sampled at 2 m states (m = `states`), the last one q*:
    the straight line q_r + s (q* - q_r), and, with `lift` > 0, the two segments
    q_r → q_v± → q* through q_v± = q_m + J⁺(q_m) (0, 0, ±lift), q_m the straight line's middle
    and J⁺ the damped pseudo-inverse of the hand's linear Jacobian in the base frame (the hand
    raised or lowered halfway). A path's clearance is the smooth minimum over its states of the
    arm spheres' signed distances to the obstacles (`collision.arm_clearance`); d_path is the
    smooth maximum over the paths, τ log Σ exp(d/τ) - τ log P, a lower bound of the hard maximum.
    A failed IK solution is measured as it stands (its p is `execution.reach`'s concern).

    Gradient: through the spheres' forward kinematics at every state, which depend on q* (and
    through J⁺(q_m) on it again), and the implicit IK solution q*(g) (`execution.arm`), nearest
    points held fixed, for the spheres within KEEP·τ of their state's least distance.
    """

    params = builtin_params("execution.plan")
    saturation = SATURATION

    def distances(self, T_world_grasp: torch.Tensor, context: Context) -> torch.Tensor:
        """d_path (B,) [m], differentiable w.r.t. the grasps."""
        require_grasps(T_world_grasp, self.name)
        arm_model, solution = self.solve(T_world_grasp, context)
        s = self.settings
        goal = solution.pregrasp if solution.pregrasp is not None else solution.grasp
        paths = self.paths(arm_model, goal.q_star)  # (P, B, M, n)
        P, B, _, n = paths.shape
        tau = float(s["smoothing"])
        clearance = arm_clearance.for_context(context, self.horizon, tau)
        q = paths.reshape(-1, n)
        measured = clearance.measure(arm_model, q)
        d = clearance.differentiable(arm_model, q, measured, _least(measured.d, P, B, tau))
        d_path = clearance.smooth_min(d.reshape(P * B, -1)).reshape(P, B)
        return tau * (torch.logsumexp(d_path / tau, 0) - math.log(P))

    def paths(self, arm_model: ArmModel, q_goal: torch.Tensor) -> torch.Tensor:
        """(P, B, M, n) [rad] the states of each path to q_goal (B, n), M = 2 `states`: the
        straight line, then one path through each of VIAS (none when `lift` is 0)."""
        m = int(self.settings["states"])
        q_ready = arm_model.q_ready.expand_as(q_goal)
        out = [_segment(q_ready, q_goal, 2 * m)]
        lift = float(self.settings["lift"])
        if lift > 0:
            for via in VIAS:
                q_via = _via(via, arm_model, q_ready, q_goal, lift)
                out.append(torch.cat((_segment(q_ready, q_via, m), _segment(q_via, q_goal, m)), 1))
        return torch.stack(out)


def _via(
    name: str, arm_model: ArmModel, q_ready: torch.Tensor, q_goal: torch.Tensor, lift: float
) -> torch.Tensor:
    """(B, n) the via configuration `name` (VIAS) between q_ready and q_goal (B, n): the
    straight line's middle with the hand `lift` higher ("up") or lower ("down")."""
    return _moved_up(arm_model, 0.5 * (q_ready + q_goal), lift if name == "up" else -lift)


def _least(d: torch.Tensor, P: int, B: int, tau: float) -> torch.Tensor:
    """(P·B·M, 1) [m] what each state's spheres (P·B·M, S) are compared with to be
    differentiated: its path's least distance, or -inf on a path that falls KEEP·τ short of
    the best path's smooth minimum (it weighs less than e^-KEEP in the maximum). A path's
    smooth minimum lies within τ log(M·S + 1) below its least distance."""
    per_path = d.numel() // (P * B)  # M·S
    path_min = d.reshape(P, B, -1).amin(-1)  # (P, B)
    behind = path_min < path_min.amax(0) - tau * (KEEP + math.log(per_path + 1))
    least = torch.where(behind, -torch.inf, path_min)
    return least[:, :, None].expand(P, B, d.shape[0] // (P * B)).reshape(-1, 1)


def _segment(a: torch.Tensor, b: torch.Tensor, states: int) -> torch.Tensor:
    """(B, states, n) the states a + s (b - a) at s = 1/states .. 1 of a → b (B, n) each."""
    s = torch.arange(1, states + 1, dtype=a.dtype) / states
    return a[:, None] + s[None, :, None] * (b - a)[:, None]


def _moved_up(arm_model: ArmModel, q: torch.Tensor, height: float) -> torch.Tensor:
    """(B, n) q (B, n) plus the damped least-squares step that moves the hand `height` [m]
    along the base frame's z."""
    axes, origins, T_base_hand = kinematics.forward(arm_model.chain, q)
    J = kinematics.jacobian_world_aligned(axes, origins, T_base_hand)[:, :3]  # (B, 3, n)
    JJt = J @ J.transpose(1, 2) + VIA_DAMPING**2 * torch.eye(3, dtype=q.dtype)
    up = torch.tensor([0.0, 0.0, height], dtype=q.dtype).expand(len(q), 3)
    return q + (J.transpose(1, 2) @ torch.linalg.solve(JJt, up[:, :, None]))[:, :, 0]
