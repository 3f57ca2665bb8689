"""Fixtures of the format tests: the known cube grasp, the camera, random rigid grasps."""

from __future__ import annotations

import numpy as np
import pytest
from io_testkit import CUBE_GRASP, T_WORLD_CAM
from scipy.spatial.transform import Rotation


@pytest.fixture
def cube_grasp() -> np.ndarray:
    return CUBE_GRASP.copy()


@pytest.fixture
def camera() -> np.ndarray:
    return T_WORLD_CAM.copy()


@pytest.fixture
def random_grasps() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """200 random rigid grasps (200, 4, 4) within 1 m, scores in [0, 1], widths in [0, 8 cm]."""
    rng = np.random.default_rng(15)
    T = np.zeros((200, 4, 4))
    T[:, :3, :3] = Rotation.random(200, random_state=15).as_matrix()
    T[:, :3, 3] = rng.uniform(-1.0, 1.0, (200, 3))
    T[:, 3, 3] = 1.0
    return T, rng.uniform(0.0, 1.0, 200), rng.uniform(0.0, 0.08, 200)
