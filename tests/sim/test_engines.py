"""The engines' disagreement cause on synthetic outcomes, and a scene object's mass and
friction in both floating labs."""

from __future__ import annotations

import numpy as np
import pybullet as pb
import pytest

from gracelang.geometry.gripper import DEFAULT, gripper_model
from gracelang.sim.engines import disagreement, pad_depth
from gracelang.sim.grip import Grip
from gracelang.sim.outcome import GRASP_FAILURE, SUCCESS, TrialOutcome

FIRM = Grip(None, 0.01, 0.001)
TURNED = Grip(None, float(np.radians(30)), 0.001)
HELD = TrialOutcome(True, SUCCESS, "held through the shake", grip=FIRM)
LOOSE = TrialOutcome(True, SUCCESS, "held through the shake", grip=TURNED)
DROPPED = TrialOutcome(False, GRASP_FAILURE, "dropped during the shake", grip=TURNED)
HIT = TrialOutcome.failed(GRASP_FAILURE, "collision on the approach", {})


def test_agreeing_engines_have_no_cause():
    assert disagreement((HELD, HELD)) is None
    assert disagreement((HIT, DROPPED)) is None  # both not held, neither firm


def test_each_disagreement_names_the_engine_and_the_measurement():
    assert disagreement((HIT, HELD)) == "approach: a collision in pybullet only"
    assert disagreement((DROPPED, HELD)) == "held: in mujoco only"
    assert disagreement((HELD, LOOSE)) == "firm: in pybullet only; turned in mujoco"
    assert disagreement((LOOSE, HELD), ("a", "b")) == "firm: in b only; turned in a"


def test_the_pybullet_lab_takes_the_scene_object_s_mass_and_friction():
    from gracelang.sim.floating import FloatingHand

    with FloatingHand("can", mass=0.75, friction=0.3) as lab:
        mass, lateral = pb.getDynamicsInfo(lab.object, -1, physicsClientId=lab.client)[:2]
        assert (mass, lateral) == pytest.approx((0.75, 0.3))


def test_the_mujoco_lab_takes_the_scene_object_s_mass_and_friction():
    pytest.importorskip("mujoco")
    from gracelang.sim.mujoco_hand import PAD, MujocoHand, bullet_friction

    with MujocoHand("can", mass=0.75, friction=0.3) as lab:
        geoms = lab._object_geoms
        assert float(lab.m.body_mass[lab._object]) == pytest.approx(0.75)
        assert lab.m.geom_friction[geoms[0]][0] == pytest.approx(0.3)
        pad = lab._finger_geoms[0][0]
        assert lab.m.geom_friction[pad][0] == pytest.approx(bullet_friction(PAD, (0.3, 0, 0))[0])


def test_pad_depth_is_how_far_the_object_reaches_from_the_fingertips():
    tip = DEFAULT.grip_tip_depth
    slab = np.array([[x, y, z] for x in (-0.01, 0.01) for y in (-0.05, 0.05) for z in (0.0, 0.02)])
    grid = np.array(
        [[x, y, z] for x in (-0.01, 0.01) for y in (-0.005, 0.005) for z in (0.0, 0.02)]
    )
    points = np.vstack([slab, grid])
    T = np.eye(4)
    T[:3, :3] = np.diag([1.0, -1.0, -1.0])  # approach down onto the slab's top (z = 0.02)
    T[2, 3] = 0.02 + tip - 0.003  # the fingertips 3 mm below its top
    assert pad_depth(points, T) == pytest.approx(0.003)
    T[2, 3] = 0.02 + tip + 0.01  # 1 cm above it: nothing between the pads
    assert pad_depth(points, T) == 0.0


def test_a_linkage_s_depth_is_taken_from_its_tips_closed_onto_the_object():
    points = np.array([(0.0, 0.0, 0.0), (0.0, 0.0, 0.1)])  # a needle along the approach
    T = np.eye(4)
    T[2, 3] = -gripper_model("ur5e_2f85").grip_tip_depth + 0.002  # its tip 2 mm past the tips
    assert pad_depth(points, T, "ur5e_2f85") == pytest.approx(0.002)
