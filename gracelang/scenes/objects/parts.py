"""Part-labelled objects as unions of convex pieces, and the primitives that build them.

Every object is a list of convex pieces, each tagged with one part name. Convex pieces are what
PyBullet collides stably (a compound of convex hulls), and the same pieces give the part label of
any surface point: the piece whose hull is nearest. No file is read; everything is built in code.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field
from functools import cached_property
from typing import cast

import numpy as np
import trimesh
from scipy.spatial import ConvexHull

PART_VOCABULARY = ("handle", "blade", "head", "body", "shaft", "neck", "rim")


@dataclass(frozen=True)
class ConvexPiece:
    """One convex piece of an object, in the object frame, with the part it belongs to."""

    vertices: np.ndarray  # (V, 3) [m] points whose convex hull is the piece
    part: str

    @cached_property
    def hull(self) -> trimesh.Trimesh:
        """The piece as a closed convex triangle mesh."""
        return trimesh.convex.convex_hull(self.vertices)

    @cached_property
    def planes(self) -> np.ndarray:
        """(P, 4) outward face planes [n, d] with n·x + d = signed distance to the plane."""
        return ConvexHull(self.vertices).equations


@dataclass(frozen=True)
class PartedObject:
    """An object kind built from convex pieces, origin at the bottom centre of its bounding box."""

    kind: str
    pieces: tuple[ConvexPiece, ...]
    density: float = 600.0  # [kg/m^3] of the solid pieces
    params: dict[str, float] = field(default_factory=dict)

    @cached_property
    def part_names(self) -> tuple[str, ...]:
        """Part names in first-appearance order; part labels index this tuple."""
        return tuple(dict.fromkeys(p.part for p in self.pieces))

    @cached_property
    def piece_labels(self) -> np.ndarray:
        """(K,) part label of each piece."""
        return np.array([self.part_names.index(p.part) for p in self.pieces], dtype=np.int64)

    @cached_property
    def mesh(self) -> trimesh.Trimesh:
        """All pieces concatenated (not a boolean union; faces inside other pieces remain)."""
        return cast(trimesh.Trimesh, trimesh.util.concatenate([p.hull for p in self.pieces]))

    @cached_property
    def face_labels(self) -> np.ndarray:
        """(F,) part label of every face of `mesh`."""
        counts = [len(p.hull.faces) for p in self.pieces]
        return np.repeat(self.piece_labels, counts)

    @cached_property
    def vertex_labels(self) -> np.ndarray:
        """(V,) part label of every vertex of `mesh` (each vertex belongs to one piece)."""
        counts = [len(p.hull.vertices) for p in self.pieces]
        return np.repeat(self.piece_labels, counts)

    @property
    def labelled(self) -> bool:
        """True: its clouds carry part labels (every library object has parts)."""
        return True

    @cached_property
    def visual_parts(self) -> tuple[str, ...]:
        """Part names that own at least one piece, in `part_names` order (one visual each)."""
        present = {p.part for p in self.pieces}
        return tuple(n for n in self.part_names if n in present)

    @property
    def mass(self) -> float:
        """[kg] density times the summed piece volumes, kept in a graspable range."""
        volume = sum(p.hull.volume for p in self.pieces)
        return float(np.clip(self.density * volume, 0.01, 1.0))

    @cached_property
    def center_of_mass(self) -> np.ndarray:
        """(3,) [m] volume-weighted centre of the pieces, in the object frame."""
        volumes = np.array([p.hull.volume for p in self.pieces])
        centers = np.array([p.hull.center_mass for p in self.pieces])
        return (volumes[:, None] * centers).sum(axis=0) / volumes.sum()

    def part_meshes(self) -> dict[str, trimesh.Trimesh]:
        """One concatenated mesh per part name (for colouring and docs)."""
        return {
            name: cast(
                trimesh.Trimesh,
                trimesh.util.concatenate([p.hull for p in self.pieces if p.part == name]),
            )
            for name in self.visual_parts
        }

    def piece_distances(self, points_object: np.ndarray) -> np.ndarray:
        """(N, K) signed distance bound of each point to each piece (<= 0 inside) [m]."""
        out = np.empty((len(points_object), len(self.pieces)))
        for k, piece in enumerate(self.pieces):  # loop over pieces (a dozen), not points
            planes = piece.planes
            out[:, k] = (points_object @ planes[:, :3].T + planes[:, 3]).max(axis=1)
        return out

    def label_points(self, points_object: np.ndarray) -> np.ndarray:
        """(N,) part label of each point (object frame): the label of the nearest piece."""
        nearest = np.abs(self.piece_distances(points_object)).argmin(axis=1)
        return self.piece_labels[nearest]

    def surface_distance(self, points_object: np.ndarray) -> np.ndarray:
        """(N,) approximate distance of each point to the object's surface [m]."""
        d = self.piece_distances(points_object)
        inside = d.min(axis=1) <= 0
        # Inside some piece: depth under that piece's surface; outside: distance to nearest hull.
        return np.where(inside, np.abs(d.min(axis=1)), np.abs(d).min(axis=1))


def build(kind: str, pieces: list[ConvexPiece], density: float, **params: float) -> PartedObject:
    """Centre the pieces (bounding box centre in xy, bottom at z = 0) and wrap them."""
    allv = np.concatenate([p.vertices for p in pieces])
    lo, hi = allv.min(axis=0), allv.max(axis=0)
    shift = -np.array([(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, lo[2]])
    moved = tuple(ConvexPiece(p.vertices + shift, p.part) for p in pieces)
    return PartedObject(kind, moved, density, dict(params))


def box(part: str, size: tuple[float, float, float], center=(0.0, 0.0, 0.0)) -> ConvexPiece:
    """An axis-aligned box of full `size` [m] centred at `center`."""
    half = np.asarray(size) / 2
    corners = np.array(np.meshgrid([-1, 1], [-1, 1], [-1, 1], indexing="ij")).reshape(3, -1).T
    return ConvexPiece(corners * half + np.asarray(center, dtype=float), part)


def _circle(radius: float, sections: int, phase: float = 0.0) -> np.ndarray:
    angles = phase + np.linspace(0, 2 * np.pi, sections, endpoint=False)
    return np.stack([radius * np.cos(angles), radius * np.sin(angles)], axis=1)  # (S, 2)


def frustum(
    part: str, r0: float, r1: float, z0: float, z1: float, sections: int = 16, center=(0.0, 0.0)
) -> ConvexPiece:
    """A truncated cone along z from radius r0 at z0 to r1 at z1 (r0 = r1: a cylinder)."""
    ring0 = np.column_stack([_circle(r0, sections), np.full(sections, z0)])
    ring1 = np.column_stack([_circle(r1, sections), np.full(sections, z1)])
    offset = np.array([center[0], center[1], 0.0])
    return ConvexPiece(np.concatenate([ring0, ring1]) + offset, part)


def rod(
    part: str, radius: float, x0: float, x1: float, z: float, sections: int = 6, y: float = 0.0
) -> ConvexPiece:
    """A prism of `sections` sides along x (hexagonal by default, so it rests without rolling)."""
    # Two vertices at 270° ± 180°/n make the bottom side flat.
    phase = (1.5 * np.pi - np.pi / sections) % (2 * np.pi / sections)
    yz = _circle(radius, sections, phase) + np.array([y, z])
    a = np.column_stack([np.full(sections, x0), yz])
    b = np.column_stack([np.full(sections, x1), yz])
    return ConvexPiece(np.concatenate([a, b]), part)


def ellipsoid(
    part: str, radii: tuple[float, float, float], center=(0.0, 0.0, 0.0), z_cut: float | None = None
) -> ConvexPiece:
    """An ellipsoid (icosphere scaled), optionally cut flat below z = z_cut (object frame)."""
    sphere = trimesh.creation.icosphere(subdivisions=2).vertices * np.asarray(radii)
    points = sphere + np.asarray(center, dtype=float)
    if z_cut is not None:
        points[:, 2] = np.maximum(points[:, 2], z_cut)
    return ConvexPiece(points, part)


def plate(part: str, outline_xy: np.ndarray, z0: float, z1: float) -> ConvexPiece:
    """A flat prism over a convex 2-D outline (S, 2), from z0 to z1."""
    outline = np.asarray(outline_xy, dtype=float)
    low = np.column_stack([outline, np.full(len(outline), z0)])
    high = np.column_stack([outline, np.full(len(outline), z1)])
    return ConvexPiece(np.concatenate([low, high]), part)


def ring(
    part: str,
    r_in: float,
    r_out: float,
    z0: float,
    z1: float,
    segments: int = 12,
    r_in_top: float | None = None,
    r_out_top: float | None = None,
    arc: tuple[float, float] = (0.0, 2 * np.pi),
    center=(0.0, 0.0),
) -> list[ConvexPiece]:
    """An annular wall around z split into convex sectors; radii may flare towards the top."""
    r_in_top = r_in if r_in_top is None else r_in_top
    r_out_top = r_out if r_out_top is None else r_out_top
    edges = np.linspace(arc[0], arc[1], segments + 1)
    pieces = []
    for a0, a1 in itertools.pairwise(edges):
        corners = []
        for a in (a0, a1):
            c, s = np.cos(a), np.sin(a)
            for r, z in ((r_in, z0), (r_out, z0), (r_in_top, z1), (r_out_top, z1)):
                corners.append((center[0] + r * c, center[1] + r * s, z))
        pieces.append(ConvexPiece(np.array(corners), part))
    return pieces


def loop_xz(
    part: str,
    r_in: float,
    r_out: float,
    width: float,
    segments: int,
    arc: tuple[float, float],
    center_xz: tuple[float, float],
) -> list[ConvexPiece]:
    """A loop in the xz plane (a mug handle), width along y, split into convex sectors."""
    pieces = ring(part, r_in, r_out, -width / 2, width / 2, segments, arc=arc)
    # ring() builds in xy with thickness along z: swap y and z, then move.
    out = []
    for piece in pieces:
        v = piece.vertices[:, [0, 2, 1]] + [center_xz[0], 0.0, center_xz[1]]
        out.append(ConvexPiece(v, part))
    return out
