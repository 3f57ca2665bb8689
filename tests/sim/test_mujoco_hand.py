"""The MuJoCo floating hand: holds across the middle, drops beside, agrees with PyBullet there."""

from __future__ import annotations

import builtins
from pathlib import Path

import numpy as np
import pytest

from gracelang.errors import BackendUnavailableError
from gracelang.sim import GRASP_FAILURE, SUCCESS, FloatingHand
from gracelang.sim.assets import write_hand_urdf
from gracelang.sim.handgrasps import grasp_in_object
from gracelang.sim.mujoco_hand import bullet_friction, import_mujoco, urdf_contacts

ACROSS = {  # (kind, grasp): the fingers close across the object's middle
    "can": grasp_in_object((0, 0, 0.09), (0, 0, -1), (1, 0, 0)),
    "box": grasp_in_object((0, 0, 0.06), (1, 0, 0), (0, 1, 0)),
}
BESIDE = grasp_in_object((0.15, 0, 0.09), (0, 0, -1), (1, 0, 0))


@pytest.fixture(scope="module")
def labs():
    pytest.importorskip("mujoco")
    from gracelang.sim.mujoco_hand import MujocoHand

    made = {kind: (MujocoHand(kind), FloatingHand(kind)) for kind in ACROSS}
    yield made
    for pair in made.values():
        for lab in pair:
            lab.close()


@pytest.mark.parametrize("kind", sorted(ACROSS))
def test_a_grasp_across_the_middle_holds_firmly_in_both_engines(labs, kind):
    for lab in labs[kind]:
        outcome = lab.trial(ACROSS[kind])
        assert outcome.success and outcome.category == SUCCESS, (type(lab), outcome.detail)
        assert outcome.firm, (type(lab), outcome.grip)


def test_a_grasp_beside_the_can_drops_in_both_engines(labs):
    for lab in labs["can"]:
        outcome = lab.trial(BESIDE)
        assert outcome.category == GRASP_FAILURE and "dropped" in outcome.detail, type(lab)


def test_the_palm_into_the_can_is_a_collision_and_trials_repeat_exactly(labs):
    mujoco_lab = labs["can"][0]
    palm = mujoco_lab.trial(grasp_in_object((0, 0, 0.04), (0, 0, -1), (1, 0, 0)))
    assert palm.category == GRASP_FAILURE and "collision" in palm.detail
    first, again = mujoco_lab.trials(np.stack([ACROSS["can"], ACROSS["can"]]))
    assert first.grip == again.grip


def test_the_finger_contacts_sink_alike_in_both_engines_at_the_closing_force(labs):
    # both take the finger URDF's contact spring (30 kN/m): about 1 mm at 40 N
    sinks = []
    for lab in labs["box"]:
        lab.trial(ACROSS["box"])
        sinks.append(lab.last_sink)
    assert all(0.0005 < s < 0.002 for s in sinks), sinks


def test_a_contact_gets_pybullets_combined_friction():
    lateral, spinning, rolling = bullet_friction((1.5, 0.05, 0.0), (0.8, 0.002, 0.0005))
    assert lateral == pytest.approx(1.2)
    assert spinning == pytest.approx(0.05 * 0.8 + 1.5 * 0.002)
    assert rolling == pytest.approx(1.5 * 0.0005)


def test_the_panda_fingers_take_their_urdf_contact_spring(tmp_path):
    springs = urdf_contacts(Path(write_hand_urdf(tmp_path)))
    assert springs == {
        "panda_leftfinger": (30000.0, 1000.0),
        "panda_rightfinger": (30000.0, 1000.0),
    }


def test_without_mujoco_the_error_says_how_to_install_it(monkeypatch):
    real_import = builtins.__import__

    def no_mujoco(name, *args, **kwargs):
        if name == "mujoco" or name.startswith("mujoco."):
            raise ImportError("No module named 'mujoco'")
        return real_import(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", no_mujoco)
    with pytest.raises(BackendUnavailableError, match=r"pip install 'gracelang\[mujoco\]'"):
        import_mujoco()


def test_the_2f85_closes_its_linkage_on_a_can_and_drops_it_beside():
    pytest.importorskip("mujoco")
    from gracelang.sim.mujoco_hand import MujocoHand

    # grasp_in_object places the Panda's TCP: the 2F-85's pads reach 2.7 cm deeper
    with MujocoHand("can", "ur5e_2f85") as lab:
        across = lab.trial(grasp_in_object((0, 0, 0.125), (0, 0, -1), (1, 0, 0)))
        assert across.success and across.firm, (across.detail, across.grip)
        beside = lab.trial(grasp_in_object((0.15, 0, 0.125), (0, 0, -1), (1, 0, 0)))
        assert "dropped" in beside.detail
        joints = lab.gripper.robot.gripper.joints  # the actuated one first, then its mimics
        q = [lab.d.joint(j.name).qpos[0] for j in joints]
        assert q[0] == pytest.approx(0.8, abs=0.05)  # closed on nothing
        for joint, value in zip(joints[1:], q[1:], strict=True):
            assert value == pytest.approx(joint.multiplier * q[0] + joint.offset, abs=0.05)
