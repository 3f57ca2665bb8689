"""A heuristic antipodal sampler: pairs of opposing surface points the fingers can straddle.

For a random surface point p1 with outward normal n1, the closing axis points into the object
(-n1); the first point p2 along that ray (within a thin cylinder) whose normal points along the
axis is the opposite contact. Grasps close on the midpoint of p1, p2 with approach directions
spun around the closing axis, at a depth that puts the contacts between the finger pads; those
whose palm or fingers would sit inside the object are dropped. The scans over the object's
points are compiled loops (`kernels`); the rest is batched in torch.

A point whose ray finds no opposite contact lies on a thin part seen from one side (a 4 mm
plate: its underside and its edges are hidden from the cameras or too thin for a normal).
There the sampler pinches across the part instead: it draws a closing axis in the tangent plane
of p1, spans the cloud's extent along that line (within the ray radius) and, if the span fits
the hand, closes on its midpoint with the surface just behind the fingertips, so the finger
pads take the part's edges and the tips do not reach far past it (into the table it lies on).

The hand is a robot's gripper (`AntipodalSampler.for_robot`, the Panda's by default): its
opening bounds the widths, its fingertips place the contacts (`CONTACT_BEHIND_TIP`,
`PINCH_BEHIND_TIP`), its palm, fingers and wrist are the boxes the object must stay out of.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import torch

from gracelang.context import ObjectCloud
from gracelang.geometry import gripper
from gracelang.geometry.gripper import GripperModel, RobotLike
from gracelang.sampling import kernels
from gracelang.sampling.base import SamplingError
from gracelang.sampling.normals import estimate_normals

SCREEN_STRIDE = 8  # the coarse collision pass of `_hand_clear` uses every 8th object point
WIDTH_MARGIN = 0.008  # [m] the widest span taken is the gripper's max opening less this
# [m] how far behind the fingertips (along -z) a contact midpoint lies, and a pinched surface
# (the fingertips end 1-4 mm past it); tuned on the Panda, whose fingertips are 0.1122 m from
# its hand base, as those depths: 0.092 .. 0.104 m and 0.108 .. 0.111 m
_PANDA_TIP = 0.1122
CONTACT_BEHIND_TIP = (_PANDA_TIP - 0.092, _PANDA_TIP - 0.104)
PINCH_BEHIND_TIP = (_PANDA_TIP - 0.108, _PANDA_TIP - 0.111)


def _behind(tip: float, behind: tuple[float, float]) -> tuple[float, float]:
    return (tip - behind[0], tip - behind[1])


@dataclass(frozen=True)
class AntipodalSampler:
    """Antipodal grasps on an object cloud (see module doc). Lengths in m, angles in rad.

    `max_width`, `depth` and `pinch_depth` left None come from `hand`: its max opening less
    `WIDTH_MARGIN`, and its fingertips' depth closed (`grip_tip_depth`) less
    `CONTACT_BEHIND_TIP` / `PINCH_BEHIND_TIP`.
    """

    hand: GripperModel = field(default=gripper.DEFAULT, repr=False, compare=False)
    # None below: from `hand` (see the class doc)
    max_width: float = None  # type: ignore[assignment]  # widest object span taken
    min_width: float = 0.002
    ray_radius: float = 0.004  # radius of the cylinder that finds p2
    cone: float = math.radians(25.0)  # how far n2 may deviate from the closing axis
    approaches: int = 8  # approach directions per contact pair
    depth: tuple[float, float] = None  # type: ignore[assignment]  # base to contact midpoint
    pinch_depth: tuple[float, float] = None  # type: ignore[assignment]  # base to pinched surface
    pinch_thickness: float = 0.015  # thickest part pinched across (thicker: sides are seen)
    pinch_tilt: float = math.radians(10.0)  # largest tilt of a pinch's approach off the face
    pinch_approaches: int = 2  # tilts per pinch: it has one way in, onto its face
    face_radius: float = 0.015  # the face a pinch spans, for its normal
    pinch_lines: int = 4  # closing lines tried per pinch point; the narrowest that fits wins
    max_points: int = 2048  # object points used (a seeded subsample)
    rounds: int = 6  # candidate rounds (doubling) before giving up on reaching n
    chunk: int = 128  # pinch points handled at once

    def __post_init__(self) -> None:
        tip = self.hand.grip_tip_depth
        if self.max_width is None:
            object.__setattr__(self, "max_width", self.hand.max_opening - WIDTH_MARGIN)
        if self.depth is None:
            object.__setattr__(self, "depth", _behind(tip, CONTACT_BEHIND_TIP))
        if self.pinch_depth is None:
            object.__setattr__(self, "pinch_depth", _behind(tip, PINCH_BEHIND_TIP))

    @classmethod
    def for_robot(cls, robot: RobotLike, **values: object) -> AntipodalSampler:
        """The sampler for a robot's gripper (a shipped name, a description file or a
        `Robot`); `values` set the other fields."""
        return cls(hand=gripper.gripper_model(robot), **values)  # type: ignore[arg-type]

    def sample(self, cloud: ObjectCloud, n: int, seed: int) -> torch.Tensor:
        """Up to `n` grasps (n', 4, 4) float64 in the world frame; raises SamplingError if none."""
        gen = torch.Generator().manual_seed(seed)
        points, normals = self._cloud(cloud, gen)
        found: list[torch.Tensor] = []
        m = max(n, 16)  # contact points: about one per grasp kept, so the grasps spread out
        tried = 0
        for _ in range(self.rounds):  # wide or sparse objects: more candidates each round
            found.append(self._candidates(points, normals, m, gen))
            tried, have = tried + m, sum(len(f) for f in found)
            if have >= n:
                break
            m = _next_round(m, n - have, have / tried)
        grasps = torch.cat(found)
        if len(grasps) == 0:
            raise SamplingError(
                f"no antipodal grasp found on the object cloud ({len(points)} points); it may be "
                f"wider than {self.max_width * 100:.1f} cm everywhere or too sparse",
                tried=n,
            )
        keep = torch.randperm(len(grasps), generator=gen)[:n]
        return grasps[keep]

    def _cloud(self, cloud: ObjectCloud, gen: torch.Generator) -> tuple[torch.Tensor, torch.Tensor]:
        normals = cloud.normals if cloud.normals is not None else estimate_normals(cloud.points)
        points = torch.as_tensor(cloud.points)  # (N, 3) [m]
        unit = torch.as_tensor(np.asarray(normals, dtype=np.float64))
        if len(points) > self.max_points:
            pick = torch.randperm(len(points), generator=gen)[: self.max_points]
            points, unit = points[pick], unit[pick]
        return points, torch.nn.functional.normalize(unit, dim=-1)

    def _candidates(
        self, points: torch.Tensor, normals: torch.Tensor, m: int, gen: torch.Generator
    ) -> torch.Tensor:
        first = torch.randint(len(points), (m,), generator=gen)
        p1, n1 = points[first], normals[first]  # (m, 3); the closing axis points into: -n1
        p2, ok = self._opposite(points, normals, p1, -n1)
        pinches = [
            self._across(points, normals, p, n, gen)
            for p, n in zip(p1[~ok].split(self.chunk), n1[~ok].split(self.chunk), strict=True)
        ]  # chunks bound memory at (chunk · pinch_lines, N, 3)
        center, x, face, pinched = (torch.cat(t) for t in zip(*pinches, strict=True))
        grasps = torch.cat(
            [
                self._spun((p1[ok] + p2[ok]) / 2, _unit(p2[ok] - p1[ok]), gen),
                self._face_on(center[pinched], x[pinched], face[pinched], gen),
            ]
        )
        return grasps[self._hand_clear(grasps, points)]

    def _opposite(
        self, points: torch.Tensor, normals: torch.Tensor, p1: torch.Tensor, axis: torch.Tensor
    ) -> tuple[torch.Tensor, torch.Tensor]:
        """The nearest point along each ray whose normal points along it, and which rays had one
        (`kernels.opposite`, on points and p1 centred on the cloud)."""
        pts, p1c = _about_centre(points, p1)
        found = torch.from_numpy(
            kernels.opposite(
                pts.numpy(), normals.numpy(), p1c.numpy(), axis.contiguous().numpy(),
                self.min_width, self.max_width, self.ray_radius, math.cos(self.cone),
            )
        )  # fmt: skip
        return points[found.clamp_min(0)], found >= 0

    def _spun(self, center: torch.Tensor, x: torch.Tensor, gen: torch.Generator) -> torch.Tensor:
        """Antipodal grasps (m·A, 4, 4): closing axis x, approaches spun evenly around it."""
        m, k = len(center), self.approaches
        theta = (torch.arange(k, dtype=x.dtype) * 2 * math.pi / k)[None] + (
            torch.rand(m, 1, generator=gen, dtype=x.dtype) * 2 * math.pi / k
        )  # (m, k)
        return self._frames(center, x, *_tangents(x), theta, self.depth, gen)

    def _face_on(
        self, center: torch.Tensor, x: torch.Tensor, n1: torch.Tensor, gen: torch.Generator
    ) -> torch.Tensor:
        """Pinches (m·A, 4, 4): onto the pinched face (along -n1), tilted about x at random.

        Coming at a thin part edge-on or from under it only pushes it or meets its support.
        """
        theta = (
            2 * torch.rand(len(center), self.pinch_approaches, generator=gen) - 1
        ) * self.pinch_tilt
        down = -n1  # (m, 3), perpendicular to x
        side = torch.linalg.cross(x, down, dim=-1)
        return self._frames(center, x, down, side, theta.to(x.dtype), self.pinch_depth, gen)

    def _frames(
        self,
        center: torch.Tensor,
        x: torch.Tensor,
        a: torch.Tensor,
        b: torch.Tensor,
        theta: torch.Tensor,
        depths: tuple[float, float],
        gen: torch.Generator,
    ) -> torch.Tensor:
        """Grasp frames (m·k, 4, 4): closing axis x (m, 3), approach cos θ a + sin θ b (m, k)."""
        m, k = theta.shape
        z = torch.cos(theta)[..., None] * a[:, None] + torch.sin(theta)[..., None] * b[:, None]
        x = x[:, None].expand(m, k, 3)
        y = torch.linalg.cross(z, x, dim=-1)
        low, high = depths
        depth = low + (high - low) * torch.rand(m, k, 1, generator=gen, dtype=x.dtype)
        T = torch.zeros(m, k, 4, 4, dtype=x.dtype)
        T[..., :3, 0], T[..., :3, 1], T[..., :3, 2] = x, y, z
        T[..., :3, 3] = center[:, None] - depth * z
        T[..., 3, 3] = 1.0
        return T.reshape(m * k, 4, 4)

    def _across(
        self,
        points: torch.Tensor,
        normals: torch.Tensor,
        p1: torch.Tensor,
        n1: torch.Tensor,
        gen: torch.Generator,
    ) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor, torch.Tensor]:
        """Pinches across thin parts: centres, closing axes, face normals (m, 3), which fit (m,).

        Of `pinch_lines` lines through p1 in the face, the pinch takes the narrowest that fits:
        the span along it fits the hand and nothing under it lies deeper than
        `pinch_thickness` below p1 (else it is the corner of a big body).
        """
        m, k = len(p1), self.pinch_lines
        n1 = self._face_normal(points, normals, p1, n1).repeat_interleave(k, dim=0)  # (m·k, 3)
        a, b = _tangents(n1)
        theta = torch.arange(k, dtype=p1.dtype) + torch.rand(m, 1, generator=gen, dtype=p1.dtype)
        theta = (theta * math.pi / k).reshape(-1, 1)  # (m·k, 1) evenly round the half turn
        x = torch.cos(theta) * a + torch.sin(theta) * b  # (m·k, 3) in the face
        center, width, fits = self._span(points, p1.repeat_interleave(k, dim=0), n1, x)
        best = torch.where(fits, width, math.inf).reshape(m, k).argmin(dim=1) + k * torch.arange(m)
        return center[best], x[best], n1[best], fits[best]

    def _span(
        self, points: torch.Tensor, p1: torch.Tensor, n1: torch.Tensor, x: torch.Tensor
    ) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
        """Midpoint (m, 3), width (m,) [m] of the cloud along each line, and whether it fits:
        it spans more than `min_width` and less than `max_width`, and nothing under it, as wide
        as a finger, lies deeper than `pinch_thickness` (a big body's sides go deeper than a
        thin part). The scan is `kernels.spans`, on points and p1 centred on the cloud."""
        pts, p1c = _about_centre(points, p1)
        low, high, deep = (
            torch.from_numpy(a)
            for a in kernels.spans(
                pts.numpy(), p1c.numpy(), n1.contiguous().numpy(), x.contiguous().numpy(),
                self.ray_radius, self.hand.finger_width / 2, self.pinch_thickness,
            )
        )  # fmt: skip
        width = high - low
        fits = (width > self.min_width) & (width < self.max_width) & ~deep
        return p1 + (low + high)[:, None] / 2 * x, width, fits

    def _face_normal(
        self, points: torch.Tensor, normals: torch.Tensor, p1: torch.Tensor, n1: torch.Tensor
    ) -> torch.Tensor:
        """(m, 3) normal of the face round each p1: the plane of the points within
        `face_radius` whose normals lie within `cone` of n1 (the same face, not its edges).

        Point normals on a thin part are tilted by its edges; a pinch tilted with them would
        drive one fingertip down into whatever the part lies on. The weighted covariance comes
        from products with the (N, 3) and (N, 9) moments, not an (m, N, 3) difference.
        """
        pts, p1c = _about_centre(points, p1)
        dist2 = _squared_distances(pts, p1c)
        w = (dist2 < self.face_radius**2) & (n1 @ normals.T > math.cos(self.cone))  # (m, N)
        w = w.to(p1.dtype) / w.sum(1, keepdim=True)  # p1 itself counts: never empty
        mean = w @ pts  # (m, 3)
        second = (w @ (pts[:, :, None] * pts[:, None, :]).reshape(-1, 9)).reshape(-1, 3, 3)
        cov = second - mean[:, :, None] * mean[:, None, :]
        spread, axes = torch.linalg.eigh(cov)  # ascending variances (m, 3) [m²]
        # a face needs a second direction of spread (2 mm rms); too few points: keep n1
        normal = torch.where(spread[:, 1:2] > 0.002**2, axes[..., 0], n1)  # least spread
        return normal * torch.where((normal * n1).sum(-1, keepdim=True) < 0, -1.0, 1.0)

    def _hand_clear(self, grasps: torch.Tensor, points: torch.Tensor) -> torch.Tensor:
        """(K,) True where no object point lies inside the palm or an open finger.

        Most candidates collide, so a coarse pass over every `SCREEN_STRIDE`-th point rejects
        them cheaply first; the survivors are checked against all points (the same answer as a
        single full pass).
        """
        centers, halves = self.hand.box_arrays(None, padding=0.0, wrist=True)
        R = grasps[:, :3, :3].contiguous().numpy()
        t = grasps[:, :3, 3].contiguous().numpy()
        pts = points.numpy()
        clear = kernels.clear_of_points(R, t, pts[::SCREEN_STRIDE].copy(), centers, halves)
        survivors = np.nonzero(clear)[0]
        clear[survivors] = kernels.clear_of_points(R[survivors], t[survivors], pts, centers, halves)
        return torch.from_numpy(clear)


def _about_centre(points: torch.Tensor, p: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
    """points (N, 3) and p (m, 3) relative to the cloud's centre: the (m, 3) × (3, N) products
    that replace (m, N, 3) differences then keep their rounding small."""
    centre = points.mean(0)
    return points - centre, p - centre


def _squared_distances(pts: torch.Tensor, p: torch.Tensor) -> torch.Tensor:
    """(m, N) [m²] |pts_n - p_m|² from one product."""
    return (pts * pts).sum(-1)[None] - 2 * p @ pts.T + (p * p).sum(-1, keepdim=True)


def _next_round(m: int, missing: int, per_point: float) -> int:
    """Contact points for the next round: twice what the yield so far says the missing grasps
    need (yields vary by round), at least 32 and at most twice the last round (a doubling)."""
    if per_point <= 0:
        return 2 * m
    return min(2 * m, max(32, math.ceil(2 * missing / per_point)))


def _unit(v: torch.Tensor) -> torch.Tensor:
    return torch.nn.functional.normalize(v, dim=-1)


def _tangents(axis: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
    """Two unit vectors (m, 3) that make a right-handed orthonormal frame with each unit axis."""
    helper = torch.where(
        (axis[:, :1].abs() < 0.9),
        torch.tensor([1.0, 0, 0], dtype=axis.dtype),
        torch.tensor([0, 1.0, 0], dtype=axis.dtype),
    )
    a = _unit(torch.linalg.cross(axis, helper, dim=-1))
    return a, torch.linalg.cross(axis, a, dim=-1)
