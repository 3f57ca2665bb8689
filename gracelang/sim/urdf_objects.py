"""A user's URDF object: loaded as PyBullet loads it, its links as its parts.

PyBullet collides the URDF's own collision geometry. Perception needs a model of it in the object
frame (the base link's frame) for part labels and scene geometry: each collision shape of each
link becomes one convex piece tagged with the link's name, taken in the configuration the file
loads in (an articulated object is labelled at its zero joint positions).
"""

from __future__ import annotations

from typing import cast

import numpy as np
import pybullet as pb
import trimesh

from gracelang.errors import GraceRuntimeError
from gracelang.scenes.meshes import assemble
from gracelang.scenes.model import MeshSource, ObjectSpec
from gracelang.scenes.objects import PartedObject
from gracelang.sim.bodies import OBJECT_FRICTION, pose_to_pq, pq_to_pose


class UrdfError(GraceRuntimeError):
    """PyBullet could not load a user's URDF, or it has nothing to label."""


def add_urdf(client: int, spec: ObjectSpec) -> tuple[int, PartedObject]:
    """Load the spec's URDF at its pose; returns the body and its part-labelled model."""
    assert spec.source is not None
    position, quaternion = pose_to_pq(spec.T_world_object)
    try:
        body = pb.loadURDF(
            spec.source.path,
            position,
            quaternion,
            useFixedBase=spec.fixed,
            globalScaling=spec.source.scale,
            physicsClientId=client,
        )
    except pb.error as e:
        raise UrdfError(f"{spec.source.path}: PyBullet could not load the URDF ({e})") from e
    for link in range(-1, pb.getNumJoints(body, physicsClientId=client)):
        friction = OBJECT_FRICTION if spec.friction is None else spec.friction
        pb.changeDynamics(body, link, lateralFriction=friction, physicsClientId=client)
        if spec.mass is not None and link == -1:
            pb.changeDynamics(body, -1, mass=spec.mass, physicsClientId=client)
    key = (spec.source, spec.kind)
    if key not in _MODELS:  # worlds rebuild every trial; the model is made once per file
        _MODELS[key] = assemble(spec.kind, spec.source, _pieces(client, body, spec), None)
    return body, _MODELS[key]


_MODELS: dict[tuple[MeshSource, str], PartedObject] = {}


def _pieces(client: int, body: int, spec: ObjectSpec) -> list[tuple[str, np.ndarray]]:
    """(link name, (V, 3) vertices [m]) of every collision shape, in the object frame."""
    T_object_world = np.linalg.inv(urdf_pose(client, body))
    names = {-1: pb.getBodyInfo(body, physicsClientId=client)[0].decode()}
    for j in range(pb.getNumJoints(body, physicsClientId=client)):
        names[j] = pb.getJointInfo(body, j, physicsClientId=client)[12].decode()
    out = []
    for link, name in names.items():
        T_world_link = _com_pose(client, body, link)
        for shape in pb.getCollisionShapeData(body, link, physicsClientId=client):
            vertices = _shape_vertices(shape)
            if vertices is None:
                continue
            T = T_object_world @ T_world_link @ pq_to_pose(shape[5], shape[6])
            v = vertices @ T[:3, :3].T + T[:3, 3]
            out.append((name, v))
    if not out:
        where = spec.source.path if spec.source is not None else spec.name
        raise UrdfError(f"{where}: the URDF has no collision geometry to label")
    return out


def _com_pose(client: int, body: int, link: int) -> np.ndarray:
    if link == -1:
        return pq_to_pose(*pb.getBasePositionAndOrientation(body, physicsClientId=client))
    state = pb.getLinkState(body, link, physicsClientId=client)
    return pq_to_pose(state[0], state[1])


def urdf_pose(client: int, body: int) -> np.ndarray:
    """(4, 4) pose of the URDF's base link frame (PyBullet reports the inertial frame)."""
    T_world_com = _com_pose(client, body, -1)
    info = pb.getDynamicsInfo(body, -1, physicsClientId=client)
    return T_world_com @ np.linalg.inv(pq_to_pose(info[3], info[4]))


def _shape_vertices(shape: tuple) -> np.ndarray | None:
    """(V, 3) vertices of one collision shape in its own frame, or None for planes."""
    kind, dims, filename = shape[2], shape[3], shape[4]
    if kind == pb.GEOM_BOX:
        return trimesh.creation.box(extents=dims).vertices
    if kind == pb.GEOM_SPHERE:
        return trimesh.creation.icosphere(2, radius=dims[0]).vertices
    if kind in (pb.GEOM_CYLINDER, pb.GEOM_CAPSULE):
        make = trimesh.creation.cylinder if kind == pb.GEOM_CYLINDER else trimesh.creation.capsule
        return make(radius=dims[1], height=dims[0]).vertices
    if kind == pb.GEOM_MESH:
        mesh = cast(trimesh.Trimesh, trimesh.load(filename.decode(), force="mesh"))
        return np.asarray(mesh.convex_hull.vertices) * np.asarray(dims)
    return None
