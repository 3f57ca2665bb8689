"""The arm search: it keeps looking past colliding IK solutions, reports the furthest failure when
none is free, and its seeds are reproducible; in simulation, a post where the first solution's
elbow would be and a board just above a can (slow)."""

from __future__ import annotations

import numpy as np
import pybullet as pb
import pytest
from test_execute import BOX_ON_TABLE

from gracelang.geometry.gripper import PREGRASP_DISTANCE, T_GRASP_PANDA_HAND
from gracelang.scenes import parse_scene
from gracelang.sim import GRASP_FAILURE, SUCCESS, World, execute_grasp
from gracelang.sim.armsearch import (
    APPROACH_HIT,
    FREE,
    NO_PREGRASP_IK,
    PREGRASP_HIT,
    RANDOM_SEEDS,
    ArmSearch,
    Choice,
    translate,
)
from gracelang.sim.handgrasps import grasp_in_object, topdown_in_world


class FakeRobot:
    home = np.zeros(7)
    lower, upper = -np.ones(7), np.ones(7)


def fake_search(
    stages: list[int], seed: int = 0, hint: np.ndarray | None = None
) -> tuple[ArmSearch, list[tuple]]:
    """An ArmSearch whose k-th candidate gets to stages[k] (NO_PREGRASP_IK after the list);
    the list it returns fills with the (grasp twin, IK seed) of each candidate tried."""
    search = ArmSearch.__new__(ArmSearch)
    search.robot, search.rng = FakeRobot(), np.random.default_rng(seed)  # type: ignore[assignment]
    search.q_pre_hint = hint
    seen: list[tuple] = []

    def fake_try(T: np.ndarray, q_seed: np.ndarray) -> Choice:
        seen.append((T, q_seed))
        stage = stages[len(seen) - 1] if len(seen) <= len(stages) else NO_PREGRASP_IK
        return Choice(T, stage, None if stage == FREE else f"stage {stage}", q_seed)

    search._try = fake_try  # type: ignore[method-assign]
    return search, seen


def test_the_first_free_candidate_is_taken_after_colliding_ones():
    search, seen = fake_search([PREGRASP_HIT, APPROACH_HIT, FREE, FREE])
    choice = next(search.choices(np.eye(4)))
    assert choice.stage == FREE and choice.tried == 3 and len(seen) == 3
    # home first, for the grasp and for its twin
    assert seen[0][1] == pytest.approx(FakeRobot.home)
    assert seen[1][1] == pytest.approx(FakeRobot.home)


def test_the_criteria_hint_is_the_first_seed_then_home():
    hint = np.full(7, 0.25)
    search, seen = fake_search([PREGRASP_HIT, FREE], hint=hint)
    choice = next(search.choices(np.eye(4)))
    assert choice.tried == 2
    assert seen[0][1] == pytest.approx(hint) and np.array_equal(seen[0][0], np.eye(4))
    assert seen[1][1] == pytest.approx(FakeRobot.home)


def test_without_a_free_candidate_the_furthest_one_is_kept():
    search, seen = fake_search([NO_PREGRASP_IK, PREGRASP_HIT, APPROACH_HIT, PREGRASP_HIT])
    assert next(search.choices(np.eye(4)), None) is None
    assert search.best.stage == APPROACH_HIT and search.best.tried == 3
    assert len(seen) == 2 * (1 + RANDOM_SEEDS)  # every seed of both twins


def test_the_seeds_repeat_for_the_same_generator_and_alternate_the_twins():
    runs = []
    for _ in range(2):
        search, seen = fake_search([])
        list(search.choices(np.eye(4)))
        runs.append(seen)
    assert all(np.allclose(a[1], b[1]) for a, b in zip(*runs, strict=True))
    twins = [T for T, _ in runs[0]]
    assert np.allclose(twins[0], np.eye(4)) and not np.allclose(twins[1], np.eye(4))
    assert all(np.allclose(T, twins[k % 2]) for k, T in enumerate(twins))
    random_seeds = [q for _, q in runs[0][2:]]
    assert len({tuple(q) for q in random_seeds}) == len(random_seeds)  # each one new


BLOCK_ON_TABLE = {**BOX_ON_TABLE, "scene": {**BOX_ON_TABLE["scene"], "name": "post_over_block"}}
ELBOW = 3  # panda_link3, the elbow of the home-seeded solution


@pytest.mark.slow
def test_a_post_at_the_first_solutions_elbow_is_avoided_by_another_solution():
    with World(parse_scene(BLOCK_ON_TABLE, "test:block")) as world:
        G = topdown_in_world(world.object_pose("block"), (0, 0, 0.02), (1, 0, 0))
        robot = world.robot
        assert robot is not None
        T_pre = translate(G, (0, 0, -PREGRASP_DISTANCE)) @ T_GRASP_PANDA_HAND
        q_first = robot.ik(T_pre, [robot.home])
        robot.set_arm(q_first)
        elbow = pb.getLinkState(robot.body, ELBOW, physicsClientId=world.client)[4]
    post = {"name": "post", "type": "block", "position": list(elbow), "size": [0.1] * 3}
    scene = parse_scene({**BLOCK_ON_TABLE, "fixture": [*BLOCK_ON_TABLE["fixture"], post]}, "t")
    with World(scene) as world:
        robot = world.robot
        assert robot is not None
        robot.set_arm(q_first)
        assert robot.contacts([world.fixture_bodies[-1]]), "the first solution hits the post"
        outcome = execute_grasp(world, G, "block")
    assert outcome.category == SUCCESS, outcome.detail


def can_under_board(gap: float) -> World:
    """A can on a shelf board with the next board `gap` [m] above its top."""
    can_top = 0.3 + 0.12
    shelf = {
        "name": "shelf",
        "type": "shelf",
        "position": [0.66, 0, 0],
        "size": [0.3, 0.8, 0.86],
        "thickness": 0.02,
        "boards": [0.3, can_top + gap + 0.02],
    }
    scene = {
        "scene": {"name": "can_under_board", "targets": ["can"], "floor_z": 0},
        "robot": {"position": [0, 0, 0], "home": [0, -0.6, 0, -2.2, 0, 1.7, 0.785]},
        "fixture": [shelf],
        "object": [{"name": "can", "kind": "can", "position": [0.6, 0.12, 0.301]}],
    }
    return World(parse_scene(scene, "test:can_under_board"))


@pytest.mark.slow
def test_a_can_under_a_board_is_lifted_short_of_it_and_retreated_not_lifted_straight():
    with can_under_board(0.04) as world:
        T_world_can = world.object_pose("can")
        G = T_world_can @ grasp_in_object((0, 0, 0.06), (1, 0, 0), (0, 1, 0))  # from the front
        old = execute_grasp(world, G, "can", extraction="lift")
        assert old.category == GRASP_FAILURE and "rose only" in old.detail
        new = execute_grasp(world, G, "can", keep_final_state=True)
        assert new.category == SUCCESS, new.detail
        assert "retreat" in new.motion and new.moved > 0.1
        # out of the shelf, in the hand, touching nothing else
        assert world.object_pose("can")[0, 3] < T_world_can[0, 3] - 0.1
        assert new.detail.startswith("lifted and held: moved")


def test_self_collision_is_a_collision(worlds):
    world = worlds("diner")
    search = ArmSearch(
        world, world.objects[world.scene.target].body, np.random.default_rng(0), "lift"
    )
    robot = world.robot
    assert search.is_free(robot.home)
    folded = robot.home.copy()
    folded[3], folded[5] = -3.1, 0.0  # the elbow folded fully, the wrist straight: the forearm
    robot.set_arm(folded)  # (panda_link5, panda_link6) lies on the upper arm (panda_link1)
    hit = search.collision(allow_target=0.0)
    assert hit is not None and hit.startswith("itself (")
