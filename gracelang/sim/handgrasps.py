"""Hand-placed reference grasps on the built-in scenes' targets (tests, pictures, benchmarks).

Each is given in the object's own frame (bottom centre of the library object), as the point the
TCP should reach, the approach direction and the closing direction, so it follows the object to
wherever it settled.
"""

from __future__ import annotations

import numpy as np

from gracelang.geometry.gripper import TCP_OFFSET

# (scene, target) -> list of (tcp point, approach axis, closing axis), object frame [m]
REFERENCE_GRASPS: dict[tuple[str, str], list[tuple[tuple, tuple, tuple]]] = {
    ("diner", "spatula"): [((-0.065, 0, 0.012), (0, 0, -1), (0, 1, 0))],
    ("diner", "pan"): [((-0.12, 0, 0.03), (0, 0, -1), (0, 1, 0))],
    ("diner", "fork_1"): [((-0.04, 0, 0.009), (0, 0, -1), (0, 1, 0))],
    ("diner_blocked", "fork"): [((-0.04, 0, 0.009), (0, 0, -1), (0, 1, 0))],
    ("diner_blocked", "scissors"): [((-0.05, 0, 0.0105), (0, 0, -1), (0, 1, 0))],
    ("shelf", "mug"): [((0.05, 0, 0.0475), (-1, 0, 0), (0, 1, 0))],
    ("shelf", "can"): [((0, 0, 0.06), (1, 0, 0), (0, 1, 0))],
    ("box", "screwdriver"): [((-0.05, 0, 0.018), (0, 0, -1), (0, 1, 0))],
    ("box", "mug"): [((-0.051, 0, 0.085), (0, 0, -1), (1, 0, 0))],
    ("bowl", "wooden_spoon"): [((-0.1, 0, 0.01), (0, 0, -1), (0, 1, 0))],
    ("bowl_knife", "knife"): [((-0.07, 0, 0.011), (0, 0, -1), (0, 1, 0))],
    ("bowl_screwdriver", "screwdriver"): [((-0.06, 0, 0.016), (0, 0, -1), (0, 1, 0))],
}


def grasp_in_object(point, approach, closing) -> np.ndarray:
    """(4, 4) T_object_grasp with the TCP at `point`, +z along `approach`, +x along `closing`."""
    z = np.asarray(approach, dtype=float)
    z /= np.linalg.norm(z)
    x = np.asarray(closing, dtype=float)
    x = x - x.dot(z) * z
    x /= np.linalg.norm(x)
    T = np.eye(4)
    T[:3, :3] = np.column_stack([x, np.cross(z, x), z])
    T[:3, 3] = np.asarray(point, dtype=float) - TCP_OFFSET * z
    return T


def topdown_in_world(T_world_object: np.ndarray, point_object, closing_object) -> np.ndarray:
    """(4, 4) T_world_grasp approaching straight down (world -z) onto a point of an object."""
    p = T_world_object[:3, :3] @ np.asarray(point_object, float) + T_world_object[:3, 3]
    x = T_world_object[:3, :3] @ np.asarray(closing_object, float)
    T_world_point = np.eye(4)
    T_world_point[:3, 3] = p
    return T_world_point @ grasp_in_object((0, 0, 0), (0, 0, -1), x)


def reference_grasps(scene: str, target: str, T_world_object: np.ndarray) -> np.ndarray:
    """(R, 4, 4) world-frame reference grasps for a built-in scene's target (R may be 0)."""
    rows = REFERENCE_GRASPS.get((scene, target), [])
    return np.array([T_world_object @ grasp_in_object(*row) for row in rows]).reshape(-1, 4, 4)
