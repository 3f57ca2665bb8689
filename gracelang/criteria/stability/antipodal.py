"""`stability.antipodal`: an analytic antipodal-grasp classifier on the object cloud."""

from __future__ import annotations

from typing import TYPE_CHECKING

import torch

from gracelang.criteria.base import Criterion
from gracelang.criteria.catalog import builtin_params
from gracelang.criteria.hand import context_hand, hand_opening, or_hand
from gracelang.criteria.registry import register
from gracelang.criteria.stability.features import object_pool, select_in_grasp_frame
from gracelang.criteria.stability.terms import NAMES, TermSettings, grasp_terms
from gracelang.criteria.stability.threads import one_thread
from gracelang.geometry.validate import require_grasps

if TYPE_CHECKING:
    from gracelang.context import Context

CHUNK = 4096  # grasps per batch slice (bounds memory at B x points x 3 per term)


@register("stability.antipodal")
class AntipodalStability(Criterion):
    """Analytic stability: object between the fingers, opposing normals inside the friction cone.

    From the `points` cloud points nearest the closing region, in the grasp frame, five smooth
    terms in [0, 1] (`terms.grasp_terms`): fill F, opposition O (friction-cone test with μ =
    `friction` at both contacts), centring C, depth D and collision K. The score

        s = F · O · (1 - K) · (1/2 + C/4 + D/4)

    gates on the necessary conditions and lets centring and depth refine it; the logit is
    `sharpness · (s - threshold)`. No training; every number is a parameter or a documented
    constant (docs/stability.md). The default threshold and sharpness were read off the
    training split's scores (best accuracy; p ≈ 0.05 at s = 0), never off the held-out kinds.
    Gradients by autograd through the point coordinates.
    """

    params = builtin_params("stability.antipodal")

    def term_settings(self, context: Context) -> TermSettings:
        """The terms' settings for the context robot's gripper (its max opening and pre-grasp
        distance where `opening` and `approach` are left out)."""
        s = self.settings
        hand = context_hand(context)
        return TermSettings(
            friction=s["friction"],
            opening=hand_opening(self.name, s["opening"], hand),
            softness=s["softness"],
            approach=or_hand(s["approach"], hand.pregrasp_distance),
            hand=hand,
        )

    def terms(self, T_world_grasp: torch.Tensor, context: Context) -> dict[str, torch.Tensor]:
        """The five terms, each (B,), for inspection (`explain`, docs) and for `logits`."""
        require_grasps(T_world_grasp, self.name)
        pool_p, pool_n = object_pool(
            context, self.settings["points"], self.settings["seed"], self.name
        )
        cfg = self.term_settings(context)
        centre = torch.from_numpy(cfg.hand.closing_region(cfg.width).center)
        parts = {k: [T_world_grasp.new_zeros(0)] for k in NAMES}
        for T in T_world_grasp.split(CHUNK):
            p, n = select_in_grasp_frame(T, pool_p, pool_n, self.settings["points"], centre)
            for k, v in grasp_terms(p, n, cfg).items():
                parts[k].append(v)
        return {k: torch.cat(v) for k, v in parts.items()}

    def score(self, T_world_grasp: torch.Tensor, context: Context) -> torch.Tensor:
        """s (B,) in [0, 1], computed on one thread (`threads.py`)."""

        def combine(T: torch.Tensor) -> torch.Tensor:
            t = self.terms(T, context)
            refine = 0.5 + 0.25 * t["centring"] + 0.25 * t["depth"]
            return t["fill"] * t["opposition"] * (1.0 - t["collision"]) * refine

        return one_thread(combine, T_world_grasp)

    def logits(self, T_world_grasp: torch.Tensor, context: Context) -> torch.Tensor:
        s = self.score(T_world_grasp, context)
        return self.settings["sharpness"] * (s - self.settings["threshold"])
