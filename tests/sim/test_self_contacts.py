"""The arm's self-collision check measures only the pairs whose bounding boxes meet, and finds
what measuring every SRDF pair finds."""

from __future__ import annotations

import numpy as np
import pybullet as pb

from gracelang.sim import build_world


def every_pair(robot, margin: float) -> list[tuple[int, int, float]]:  # type: ignore[no-untyped-def]
    return [
        (a, b, c[8])
        for a, b in robot.self_pairs
        for c in pb.getClosestPoints(
            robot.body, robot.body, margin, a, b, physicsClientId=robot.client
        )
    ]


def test_self_contacts_equal_a_check_of_every_pair_on_random_configurations() -> None:
    with build_world("shelf", seed=0) as world:
        robot = world.robot
        assert robot is not None and robot.self_pairs
        rng = np.random.default_rng(7)
        colliding = 0
        for _ in range(150):
            robot.set_arm(robot.lower + rng.random(len(robot.lower)) * (robot.upper - robot.lower))
            for margin in (0.0, 0.02):
                found = robot.self_contacts(margin)
                assert found == every_pair(robot, margin)
            colliding += bool(robot.self_contacts(0.0))
        assert 0 < colliding < 150  # both cases were met
