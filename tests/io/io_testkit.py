"""Known poses the format tests share: one grasp of a cube and the camera that sees it."""

from __future__ import annotations

import numpy as np

# A 5 cm cube centred at (0.5, 0.1, 0.025) on a table; a top-down grasp closing along world x with
# the TCP (0.1034 m along the approach) at the cube's centre: approach z = -z_world, closing
# x = +x_world, y = z × x = -y_world; the hand base 0.1034 m above the centre, at z = 0.1284.
CUBE_GRASP = np.array(
    [
        [1.0, 0.0, 0.0, 0.5],
        [0.0, -1.0, 0.0, 0.1],
        [0.0, 0.0, -1.0, 0.1284],
        [0.0, 0.0, 0.0, 1.0],
    ]
)
# An OpenCV camera (x right, y down, z forward) 0.8 m above the table at (0.4, 0, 0.8), looking
# straight down: z_cam = -z_world, x_cam = +x_world, y_cam = z × x = -y_world.
T_WORLD_CAM = np.array(
    [
        [1.0, 0.0, 0.0, 0.4],
        [0.0, -1.0, 0.0, 0.0],
        [0.0, 0.0, -1.0, 0.8],
        [0.0, 0.0, 0.0, 1.0],
    ]
)
