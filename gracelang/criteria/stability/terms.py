"""The analytic grasp terms on object points in the grasp frame, all smooth and in [0, 1].

Shared by `stability.antipodal` (which multiplies them into a score) and `stability.net` (which
reads them as extra inputs beside its point features). Points and normals are (B, K, 3) in the
grasp frame: +z approach, +x closing; the left finger sits at +x.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import torch

from gracelang.geometry.gripper import DEFAULT, GripperModel

FILL_POINTS = 3.0  # soft count of points in the region at which fill reaches 1 - 1/e
COLLISION_POINTS = 2.0  # soft count of points inside the hand at which collision reaches 1 - 1/e
CONTACT_SOFTNESS = 0.002  # [m] temperature of the soft arg-max that finds each side's contact
NAMES = ("fill", "opposition", "centring", "depth", "collision")


@dataclass(frozen=True)
class TermSettings:
    """Parameters of the terms (the criterion's schema values, SI) and the gripper they model;
    `opening` and `approach` left None are the gripper's max opening and pre-grasp distance."""

    friction: float = 0.5  # Coulomb μ of the friction-cone test
    opening: float | None = None  # [m] pad-to-pad opening before closing
    softness: float = 0.002  # [m] width of the soft box boundaries
    cone_softness: float = 0.05  # width of the soft friction-cone test, in cosine units
    approach: float | None = None  # [m] the hand's boxes are swept back (0: hand only)
    hand: GripperModel = field(default=DEFAULT, compare=False)

    @property
    def width(self) -> float:
        """[m] the opening the hand closes from."""
        return self.hand.max_opening if self.opening is None else self.opening

    @property
    def sweep(self) -> float:
        """[m] how far back the hand's boxes are swept."""
        return self.hand.pregrasp_distance if self.approach is None else self.approach


def soft_inside(
    p: torch.Tensor, center: torch.Tensor, half: torch.Tensor, s: float
) -> torch.Tensor:
    """(B, K) smooth indicator of points p (B, K, 3) inside an axis-aligned box."""
    u = (p - center) / s
    h = half / s
    return (torch.sigmoid(h - u) * torch.sigmoid(h + u)).prod(-1)


def region_weights(p: torch.Tensor, cfg: TermSettings) -> torch.Tensor:
    """(B, K) membership of the closing region: between the finger pads' inner faces."""
    region = cfg.hand.finger_region(cfg.width)
    center, half = p.new_tensor(region.center), p.new_tensor(region.half_extents)
    return soft_inside(p, center, half, cfg.softness)


def collision_count(p: torch.Tensor, cfg: TermSettings) -> torch.Tensor:
    """(B,) soft count of points inside the palm and fingers, swept back by `approach`."""
    total = p.new_zeros(p.shape[:-1])
    back = p.new_tensor([0.0, 0.0, cfg.sweep / 2])
    for box in cfg.hand.hand_boxes(cfg.width):  # three boxes, not a loop over grasps
        center = p.new_tensor(box.center) - back
        half = p.new_tensor(box.half_extents) + back
        total = total + soft_inside(p, center, half, cfg.softness)
    return total.sum(-1)


def grasp_terms(p: torch.Tensor, n: torch.Tensor, cfg: TermSettings) -> dict[str, torch.Tensor]:
    """The five terms (B,) each in [0, 1], see `NAMES` and docs/stability.md.

    fill: is there object between the fingers; opposition: do the normals at the two contacts
    (the outermost region points on each side, found by a soft arg-max) lie inside the friction
    cone of the closing axis (|n·x| ≥ cos atan μ, unsigned so flipped PCA normals pass);
    centring: is the mid-point of the contacts near x = 0; depth: do the region points sit deeper
    than half a pad length from the tips; collision: does the swept hand contain object points.
    """
    w = region_weights(p, cfg)  # (B, K)
    mass = w.sum(-1)  # (B,)
    log_w = torch.log(w.clamp_min(1e-30))
    x = p[..., 0]
    left = torch.softmax(log_w + x / CONTACT_SOFTNESS, -1)  # (B, K) the contact facing +x
    right = torch.softmax(log_w - x / CONTACT_SOFTNESS, -1)
    cos_cone = (1.0 + cfg.friction**2) ** -0.5
    in_cone = torch.sigmoid((n[..., 0].abs() - cos_cone) / cfg.cone_softness)  # (B, K)
    q_left, q_right = (left * in_cone).sum(-1), (right * in_cone).sum(-1)
    mid = 0.5 * ((left * x).sum(-1) + (right * x).sum(-1))
    z_mean = (w * p[..., 2]).sum(-1) / (mass + 1e-9)
    hand = cfg.hand
    z_tip = hand.fingertip_at(cfg.width)  # [m] the fingertips along +z, closed to the width
    return {
        "fill": 1.0 - torch.exp(-mass / FILL_POINTS),
        "opposition": q_left * q_right,
        "centring": torch.exp(-((mid / (0.25 * cfg.width)) ** 2)),
        "depth": torch.sigmoid((z_tip - 0.5 * hand.pad_length - z_mean) / 0.004),
        "collision": 1.0 - torch.exp(-collision_count(p, cfg) / COLLISION_POINTS),
    }


def stack_terms(terms: dict[str, torch.Tensor]) -> torch.Tensor:
    """(B, 5) the terms in `NAMES` order."""
    return torch.stack([terms[k] for k in NAMES], -1)
