"""Exact distance engines behind `collision.coal`: coal (default) and python-fcl.

Both expose the same three calls: build gripper pieces (boxes), build scene objects (boxes,
triangle meshes, and for coal an octree of the environment cloud), and the signed distance of one
(piece at a pose, scene object) pair with its two witness points. The engines disagree on which
witness comes first for some shape pairs (coal's shape-octree distance swaps them), so callers get
the witnesses sorted as (on the gripper, on the scene) by `DistanceEngine.distance`.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from gracelang.errors import BackendUnavailableError, require_module

BACKEND = "collision.coal"


class DistanceEngine:
    """The common interface; `pieces` and `objects` are engine-native geometry handles."""

    name = ""

    def box(self, half_extents: np.ndarray) -> Any:
        raise NotImplementedError

    def mesh(self, vertices: np.ndarray, faces: np.ndarray) -> Any:
        raise NotImplementedError

    def octree(self, points: np.ndarray, resolution: float) -> Any:
        raise BackendUnavailableError(
            BACKEND,
            f"engine {self.name!r} cannot build an octree from a point cloud",
            'use engine = "coal", or give the scene as boxes or meshes',
        )

    def raw_distance(self, piece: Any, T_piece: np.ndarray, obj: Any, T_obj: np.ndarray):
        """(signed distance [m], witness 1 (3,), witness 2 (3,)) in the world frame."""
        raise NotImplementedError


class CoalEngine(DistanceEngine):
    name = "coal"

    def __init__(self) -> None:
        coal = require_module("coal", BACKEND, "coal")
        self._coal = coal
        self._request = coal.DistanceRequest()
        self._request.enable_signed_distance = True
        self._result = coal.DistanceResult()
        self._object_tf: dict[int, tuple[Any, Any]] = {}

    def box(self, half_extents: np.ndarray) -> Any:
        return self._coal.Box(*(2.0 * np.asarray(half_extents, dtype=float)))

    def mesh(self, vertices: np.ndarray, faces: np.ndarray) -> Any:
        c = self._coal
        model = c.BVHModelOBBRSS()
        model.beginModel(len(faces), len(vertices))
        model.addVertices(np.asarray(vertices, dtype=float))
        model.addTriangles(np.asarray(faces, dtype=np.int64))
        model.endModel()
        return model

    def octree(self, points: np.ndarray, resolution: float) -> Any:
        return self._coal.makeOctree(np.asarray(points, dtype=float), float(resolution))

    def raw_distance(self, piece: Any, T_piece: np.ndarray, obj: Any, T_obj: np.ndarray):
        c = self._coal
        self._result.clear()
        tf1 = c.Transform3s(T_piece[:3, :3], T_piece[:3, 3])
        tf2 = self._object_tf.get(id(obj))
        if tf2 is None or tf2[0] is not obj:  # scene objects do not move: one transform each
            tf2 = (obj, c.Transform3s(T_obj[:3, :3], T_obj[:3, 3]))
            self._object_tf[id(obj)] = tf2
        d = c.distance(piece, tf1, obj, tf2[1], self._request, self._result)
        return d, self._result.getNearestPoint1(), self._result.getNearestPoint2()


class FclEngine(DistanceEngine):
    name = "fcl"

    def __init__(self) -> None:
        fcl = require_module("fcl", BACKEND, "python-fcl")
        self._fcl = fcl
        self._request = fcl.DistanceRequest(enable_nearest_points=True, enable_signed_distance=True)

    def box(self, half_extents: np.ndarray) -> Any:
        return self._fcl.CollisionObject(self._fcl.Box(*(2.0 * np.asarray(half_extents, float))))

    def mesh(self, vertices: np.ndarray, faces: np.ndarray) -> Any:
        model = self._fcl.BVHModel()
        model.beginModel(len(vertices), len(faces))
        model.addSubModel(np.asarray(vertices, dtype=float), np.asarray(faces, dtype=np.int64))
        model.endModel()
        return self._fcl.CollisionObject(model)

    def raw_distance(self, piece: Any, T_piece: np.ndarray, obj: Any, T_obj: np.ndarray):
        f = self._fcl
        piece.setTransform(f.Transform(T_piece[:3, :3], T_piece[:3, 3]))
        obj.setTransform(f.Transform(T_obj[:3, :3], T_obj[:3, 3]))
        result = f.DistanceResult()
        d = f.distance(piece, obj, self._request, result)
        return d, np.asarray(result.nearest_points[0]), np.asarray(result.nearest_points[1])


ENGINES = {"coal": CoalEngine, "fcl": FclEngine}


def make_engine(name: str) -> DistanceEngine:
    """An engine by name; BackendUnavailableError if its library is missing."""
    if name not in ENGINES:
        raise BackendUnavailableError(
            BACKEND, f"unknown engine {name!r}", f"one of {list(ENGINES)}"
        )
    return ENGINES[name]()
