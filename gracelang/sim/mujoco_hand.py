"""Floating-hand trials in MuJoCo: the protocol and outcome of gracelang.sim.floating, in a
second physics engine, so that a label can be checked against another contact model.

The model is built per object from the project's own files: the gripper's URDF (the Panda
hand's of gracelang.sim.assets, or a described gripper's from gracelang.sim.robot_urdf),
compiled by MuJoCo, given a free joint and welded to a mocap body that the trial moves; the
object is the same convex pieces PyBullet collides, with the same mass and centre of mass.
Each finger joint is pushed closed by an actuator whose force is the gripper's closing force
(damped so that the fingers close in about the time PyBullet's do); a described gripper's
mimic joints follow the actuated one through MuJoCo's joint equalities.

Contacts are made alike where the two engines differ:

- friction: PyBullet combines a pair's coefficients by product (lateral) and cross products
  (spinning, rolling); MuJoCo takes the larger geom's unless one has priority. The hand's geoms
  get priority and the pair's PyBullet values, so each contact has the same coefficients;
- compliance: a link whose URDF `<contact>` gives a stiffness and damping (the Panda's
  fingers: 30 kN/m, 1 kN s/m) gets that spring in MuJoCo too, so the fingers sink about as
  deep at the closing force (about 1 mm at 40 N); other geoms are as stiff as MuJoCo allows;
- the hand's drive: PyBullet's constraint is force-limited and takes some 30 ms to follow a
  jump of its target; the weld's time constant is set to follow it alike.

MuJoCo is an optional dependency: `pip install 'gracelang[mujoco]'`.
"""

from __future__ import annotations

import shutil
import tempfile
import time
import weakref
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Any

import numpy as np

from gracelang.errors import require_module
from gracelang.geometry.gripper import DEFAULT, RobotLike, gripper_model
from gracelang.scenes.objects import PartedObject, make_object
from gracelang.sim import grip
from gracelang.sim.assets import write_hand_urdf
from gracelang.sim.bodies import (
    OBJECT_FRICTION,
    OBJECT_ROLLING_FRICTION,
    OBJECT_SPINNING_FRICTION,
)
from gracelang.sim.execute import CLOSE_FORCE, HELD_DISTANCE
from gracelang.sim.floating import (
    CLOSE_STEPS,
    PENETRATION,
    SHAKE_STEPS,
    approach_poses,
    shaken_pose,
)
from gracelang.sim.linkage import finger_drive, joint_curve
from gracelang.sim.outcome import GRASP_FAILURE, SIM_ERROR, SUCCESS, TrialOutcome
from gracelang.sim.robot import FINGER_FRICTION, FINGER_OPEN, FINGER_SPINNING_FRICTION
from gracelang.sim.world import TIME_STEP

BULLET_DEFAULT_FRICTION = 0.5  # PyBullet's lateral friction of a link nothing sets: the palm
SUBSTEPS = 4  # MuJoCo steps per protocol step (TIME_STEP): a stiffer, steadier contact
FINGER_SPEED = 0.4  # [m/s] the Panda's fingers' closing speed at the closing force
# in MuJoCo steps: the stiffest contacts and joint limits that stay stable (MuJoCo's solref
# guide), for the geoms of links whose URDF gives no contact stiffness
STIFFEST = 2.0
# [kg m²] on a linkage's joints, as MuJoCo's own gripper models have: without it the stiff
# mimic equalities on links of a few grams chatter and the fingers fly shut
LINKAGE_ARMATURE = 1e-3
IMPRATIO = 10.0  # friction as hard as the normal force: MuJoCo's advice for grasping
# [s] the weld's time constant: the hand follows a jump of its target as PyBullet's
# force-limited constraint makes it (80 % of the shake's first 2 cm step in 8 steps)
HAND_TIMECONST = 0.008
PANDA_JOINTS = ("panda_finger_joint1", "panda_finger_joint2")
PANDA_FINGERS = ("panda_leftfinger", "panda_rightfinger")
HAND, OBJECT, TARGET = "gracelang_hand", "gracelang_object", "gracelang_target"
# (lateral, spinning, rolling) as PyBullet has them: the pads' (gracelang.sim.robot.grip_pads),
# the rest of the hand's and the object's (gracelang.sim.bodies.add_object)
PAD = (FINGER_FRICTION, FINGER_SPINNING_FRICTION, 0.0)
PALM = (BULLET_DEFAULT_FRICTION, 0.0, 0.0)
THING = (OBJECT_FRICTION, OBJECT_SPINNING_FRICTION, OBJECT_ROLLING_FRICTION)


def import_mujoco() -> Any:
    """The mujoco module, or an error that says how to install it."""
    return require_module("mujoco", "mujoco", "'gracelang[mujoco]'", "MuJoCo is not installed")


def urdf_contacts(urdf: Path) -> dict[str, tuple[float, float]]:
    """(stiffness [N/m], damping [N s/m]) of each link whose URDF `<contact>` gives both
    (a PyBullet extension that MuJoCo's URDF compiler does not read)."""
    out = {}
    for link in ET.parse(urdf).getroot().iter("link"):
        stiffness = link.find("contact/stiffness")
        damping = link.find("contact/damping")
        if stiffness is not None and damping is not None:
            out[link.get("name", "")] = (
                float(stiffness.get("value", "0")),
                float(damping.get("value", "0")),
            )
    return out


def bullet_friction(a: tuple[float, float, float], b: tuple[float, float, float]) -> list[float]:
    """[sliding, torsional, rolling] of a contact between two PyBullet bodies whose (lateral,
    spinning, rolling) are `a` and `b`: Bullet's combination rules (btManifoldResult)."""
    lateral = min(a[0] * b[0], 10.0)
    spinning = min(a[1] * b[0] + a[0] * b[1], 10.0)
    rolling = min(a[2] * b[0] + a[0] * b[2], 10.0)
    return [lateral, spinning, rolling]


class MujocoHand:
    """One object and a robot's gripper (the Panda by default) in a MuJoCo model, reset
    exactly per trial: the interface of gracelang.sim.floating.FloatingHand (`mass` [kg] and
    `friction` too: a scene object's own, by default the model's mass and the library's)."""

    def __init__(
        self,
        obj: PartedObject | str,
        robot: RobotLike | None = None,
        *,
        mass: float | None = None,
        friction: float | None = None,
        **params: float,
    ):
        self.mj = import_mujoco()
        self.model = make_object(obj, **params) if isinstance(obj, str) else obj
        self.mass = self.model.mass if mass is None else mass
        self._thing = (OBJECT_FRICTION if friction is None else friction, *THING[1:])
        self.gripper = DEFAULT if robot is None else gripper_model(robot)
        self._folder = Path(tempfile.mkdtemp(prefix="gracelang_mujoco_"))
        weakref.finalize(self, shutil.rmtree, self._folder, ignore_errors=True)
        self.last_sink = 0.0  # [m] the deepest finger contact when the last trial closed
        self._T_grasp_body = self.gripper.T_grasp_base
        self._R_grasp_body = self._T_grasp_body[:3, :3]
        self.m = self._compile()
        self.d = self.mj.MjData(self.m)
        self._index()

    # -- the model ------------------------------------------------------------------------

    def _compile(self) -> Any:
        mj = self.mj
        g = self.gripper.robot.gripper
        self._panda = g == DEFAULT.robot.gripper
        if not self._panda and g.urdf is None:
            raise ValueError(f"{self.gripper.robot.name}: MuJoCo needs the gripper's URDF")
        if self._panda:
            urdf = Path(write_hand_urdf(self._folder))
        else:
            from gracelang.sim.robot_urdf import write_gripper_urdf

            urdf = write_gripper_urdf(self.gripper.robot, self._folder)
        spec = mj.MjSpec.from_file(str(urdf))
        spec.option.timestep = TIME_STEP / SUBSTEPS
        spec.option.integrator = mj.mjtIntegrator.mjINT_IMPLICITFAST
        spec.option.cone = mj.mjtCone.mjCONE_ELLIPTIC
        spec.option.impratio = IMPRATIO
        spec.option.gravity = [0.0, 0.0, 0.0]
        root = spec.worldbody.first_body()
        root.name = HAND
        root.add_freejoint()
        for joint in spec.joints:  # the fingers stop at their limits, not past them
            joint.solref_limit = [STIFFEST * spec.option.timestep, 1.0]
        self._add_fingers(spec)
        compliance = urdf_contacts(urdf)
        for geom in spec.geoms:  # the hand's (the URDF's collision geometry only)
            geom.contype, geom.conaffinity = 1, 0  # touches the object, not itself
            geom.priority, geom.condim = 1, 6
            geom.margin = geom.gap = 0.0
            spring = compliance.get(geom.parent.name)
            # MuJoCo's negative solref: a spring [N/m] and damper [N s/m], as Bullet's
            geom.solref = (
                [-spring[0], -spring[1]]
                if spring is not None
                else [STIFFEST * spec.option.timestep, 1.0]
            )
            geom.friction = bullet_friction(PALM, self._thing)  # the pads' are set once found
        self._add_object(spec)
        target = spec.worldbody.add_body(name=TARGET, mocap=True)
        target.name = TARGET
        weld = spec.add_equality(
            type=mj.mjtEq.mjEQ_WELD,
            objtype=mj.mjtObj.mjOBJ_BODY,
            name1=HAND,
            name2=TARGET,
        )
        weld.solref = [HAND_TIMECONST, 1.0]
        return spec.compile()

    def _add_fingers(self, spec: Any) -> None:
        """An actuator pushing each driven finger joint closed with the closing force; a
        described gripper's mimic joints follow its actuated one by the joint equalities
        MuJoCo's URDF compiler makes of `<mimic>` (held as stiff as the contacts)."""
        g = self.gripper.robot.gripper
        if self._panda:
            self._open = {j: FINGER_OPEN for j in PANDA_JOINTS}
            for j in PANDA_JOINTS:  # both close towards 0 along their own axis
                self._actuate(spec, j, CLOSE_FORCE, -1.0, CLOSE_FORCE / FINGER_SPEED)
            return
        actuated, *mimics = g.joints
        q_curve, opening_curve = joint_curve(g)
        per_newton, speed = finger_drive(q_curve, opening_curve)
        q_open = float(np.interp(g.max_opening, opening_curve[::-1], q_curve[::-1]))
        self._open = {actuated.name: q_open}
        self._open |= {m.name: m.multiplier * q_open + m.offset for m in mimics}
        effort = g.closing_force * per_newton
        closing = float(np.sign(actuated.closed - actuated.open))
        self._actuate(spec, actuated.name, effort, closing, effort / speed)
        for equality in spec.equalities:
            equality.solref = [STIFFEST * spec.option.timestep, 1.0]
        for joint in spec.joints:
            if joint.name in self._open:
                joint.armature = LINKAGE_ARMATURE

    def _actuate(
        self, spec: Any, joint: str, effort: float, closing: float, damping: float
    ) -> None:
        """Push `joint` towards its closed side (`closing`: ±1) with `effort` [N or N m],
        damped by `damping` (so at most effort / damping fast) and never more than `effort`."""
        mj = self.mj
        act = spec.add_actuator(name=f"close_{joint}", target=joint)
        act.trntype = mj.mjtTrn.mjTRN_JOINT
        act.gaintype = mj.mjtGain.mjGAIN_FIXED
        act.biastype = mj.mjtBias.mjBIAS_AFFINE
        act.gainprm[0] = closing * effort  # ctrl 1: the whole effort towards closed
        act.biasprm[2] = -damping
        act.forcelimited = True
        act.forcerange = [-effort, effort]
        act.ctrlrange = [0.0, 1.0]

    def _add_object(self, spec: Any) -> None:
        """The object's convex pieces as mesh geoms of one free body, each piece's share of
        the mass by volume (MuJoCo hulls each mesh, as PyBullet does each OBJ group)."""
        body = spec.worldbody.add_body(name=OBJECT)
        body.add_freejoint()
        volumes = np.array([p.hull.volume for p in self.model.pieces])
        for k, (piece, volume) in enumerate(zip(self.model.pieces, volumes, strict=True)):
            name = f"piece{k}"
            spec.add_mesh(name=name, uservert=np.asarray(piece.hull.vertices).ravel().tolist())
            geom = body.add_geom(name=name, type=self.mj.mjtGeom.mjGEOM_MESH, meshname=name)
            geom.mass = float(self.mass * volume / volumes.sum())
            geom.contype, geom.conaffinity = 0, 1
            geom.margin = geom.gap = 0.0
            geom.condim = 6
            geom.solref = [STIFFEST * TIME_STEP / SUBSTEPS, 1.0]
            geom.friction = list(self._thing)

    def _index(self) -> None:
        mj, m = self.mj, self.m
        body = {mj.mj_id2name(m, mj.mjtObj.mjOBJ_BODY, b): b for b in range(m.nbody)}
        self._hand, self._object = body[HAND], body[OBJECT]
        self._target = int(m.body_mocapid[body[TARGET]])
        self._object_geoms = [k for k in range(m.ngeom) if m.geom_bodyid[k] == self._object]
        in_hand = set(self._hand_bodies(body[HAND]))
        self._hand_geoms = [k for k in range(m.ngeom) if m.geom_bodyid[k] in in_hand]
        self._hand_qpos = int(m.jnt_qposadr[m.body_jntadr[self._hand]])
        self._open_qpos = {
            int(m.jnt_qposadr[mj.mj_name2id(m, mj.mjtObj.mjOBJ_JOINT, j)]): q
            for j, q in self._open.items()
        }
        self._fingers = (
            [body[n] for n in PANDA_FINGERS] if self._panda else self._pad_bodies(in_hand)
        )
        self._finger_geoms = [
            [k for k in self._hand_geoms if m.geom_bodyid[k] == f] for f in self._fingers
        ]
        for k in (k for geoms in self._finger_geoms for k in geoms):
            m.geom_friction[k] = bullet_friction(PAD, self._thing)

    def _pad_bodies(self, in_hand: set[int]) -> list[int]:
        """The bodies that hold the object, as gracelang.sim.linkage.pad_links picks them: on
        each side the one with geometry below a finger joint whose geometry's centre is
        nearest the pad centre (±max_opening / 2 along x at the TCP depth in the grasp frame),
        the fingers fully open and the grasp frame at the world's origin."""
        mj, m, d = self.mj, self.m, self.d
        g = self.gripper.robot.gripper
        mj.mj_resetData(m, d)
        self._place(self._T_grasp_body, teleport=True)
        for adr, q in self._open_qpos.items():
            d.qpos[adr] = q
        mj.mj_kinematics(m, d)
        below = {b for b in in_hand if m.body_jntnum[b] > 0 and b != self._hand}
        below = {b for b in in_hand if b in below or self._ancestor_in(b, below)}
        centre: dict[int, list[np.ndarray]] = {}
        for k in self._hand_geoms:
            b = int(m.geom_bodyid[k])
            if b in below:
                point = d.geom_xpos[k] + d.geom_xmat[k].reshape(3, 3) @ m.geom_aabb[k][:3]
                centre.setdefault(b, []).append(point)
        picked = []
        for side in (1.0, -1.0):
            pad = np.array([side * g.max_opening / 2, 0.0, g.tcp_depth])
            picked.append(
                min(centre, key=lambda b: np.linalg.norm(np.mean(centre[b], axis=0) - pad))
            )
        return picked

    def _ancestor_in(self, body: int, bodies: set[int]) -> bool:
        k = int(self.m.body_parentid[body])
        while k > 0:
            if k in bodies:
                return True
            k = int(self.m.body_parentid[k])
        return False

    def _hand_bodies(self, root: int) -> list[int]:
        parent = self.m.body_parentid
        out = []
        for b in range(self.m.nbody):
            k = b
            while k > 0 and k != root:
                k = parent[k]
            if k == root:
                out.append(b)
        return out

    # -- a trial --------------------------------------------------------------------------

    def trial(self, T_object_grasp: np.ndarray) -> TrialOutcome:
        """Label one grasp (4, 4), given in the object frame (bottom centre, as the library)."""
        start = time.perf_counter()
        try:
            outcome = self._run(np.asarray(T_object_grasp, dtype=float))
        except self.mj.FatalError as e:
            outcome = TrialOutcome.failed(SIM_ERROR, f"MuJoCo failed: {e}", {})
        outcome.timings["total"] = time.perf_counter() - start
        return outcome

    def trials(self, T_object_grasps: np.ndarray) -> list[TrialOutcome]:
        """Label a batch (B, 4, 4) of grasps, each from the same reset state."""
        return [self.trial(T) for T in np.asarray(T_object_grasps, dtype=float).reshape(-1, 4, 4)]

    def _run(self, T_object_grasp: np.ndarray) -> TrialOutcome:
        mj, m, d = self.mj, self.m, self.d
        mj.mj_resetData(m, d)
        m.opt.gravity[:] = 0.0
        for adr, q in self._open_qpos.items():
            d.qpos[adr] = q
        for T in approach_poses(T_object_grasp, self._T_grasp_body, self.gripper.pregrasp_distance):
            self._place(T, teleport=True)
            if self._penetration() > PENETRATION:
                return TrialOutcome.failed(GRASP_FAILURE, "collision on the approach", {})
        T_hand = T_object_grasp @ self._T_grasp_body
        d.ctrl[:] = 1.0
        self._steps(CLOSE_STEPS)
        closed = self._in_hand()
        self.last_sink = self._finger_sink()
        m.opt.gravity[:] = [0.0, 0.0, -9.81]
        for k in range(SHAKE_STEPS):
            self._place(shaken_pose(T_hand, k * TIME_STEP, self._R_grasp_body), teleport=False)
            self._steps(1)
        verdict = self._verdict()
        return TrialOutcome(
            verdict.success,
            verdict.category,
            verdict.detail,
            grip=grip.in_hand(*closed, *self._in_hand(), 0.0),
        )

    def _steps(self, n: int) -> None:
        for _ in range(n * SUBSTEPS):
            self.mj.mj_step(self.m, self.d)
        if self.d.warning[self.mj.mjtWarning.mjWARN_BADQACC].number:
            raise self.mj.FatalError("the simulation diverged")

    def _place(self, T_object_body: np.ndarray, teleport: bool) -> None:
        """The mocap target at the hand body's pose; `teleport` moves the hand there too."""
        quat = np.empty(4)
        self.mj.mju_mat2Quat(quat, np.ascontiguousarray(T_object_body[:3, :3]).ravel())
        self.d.mocap_pos[self._target] = T_object_body[:3, 3]
        self.d.mocap_quat[self._target] = quat
        if teleport:
            a = self._hand_qpos
            self.d.qpos[a : a + 3] = T_object_body[:3, 3]
            self.d.qpos[a + 3 : a + 7] = quat
            self.d.qvel[:] = 0.0
            self.mj.mj_forward(self.m, self.d)

    def _penetration(self) -> float:
        """[m] the deepest contact between the hand and the object now (0: none)."""
        d, deepest = self.d, 0.0
        hand, obj = set(self._hand_geoms), set(self._object_geoms)
        for c in d.contact[: d.ncon]:
            if {c.geom1, c.geom2} & hand and {c.geom1, c.geom2} & obj:
                deepest = max(deepest, -float(c.dist))
        return deepest

    def _finger_sink(self) -> float:
        """[m] how deep the finger contacts sink into the object, the deepest of them."""
        d, deepest = self.d, 0.0
        fingers = {k for geoms in self._finger_geoms for k in geoms}
        for c in d.contact[: d.ncon]:
            if {c.geom1, c.geom2} & fingers:
                deepest = max(deepest, -float(c.dist))
        return deepest

    def _distance(self, geoms: list[int], within: float) -> float:
        """[m] the nearest of `geoms` to the object, up to `within`."""
        best = within
        fromto = np.zeros(6)
        for a in geoms:
            for b in self._object_geoms:
                best = min(best, self.mj.mj_geomDistance(self.m, self.d, a, b, within, fromto))
        return best

    def _verdict(self) -> TrialOutcome:
        for geoms in self._finger_geoms:
            if self._distance(geoms, 2 * HELD_DISTANCE) > HELD_DISTANCE:
                return TrialOutcome.failed(GRASP_FAILURE, "dropped during the shake", {})
        return TrialOutcome(True, SUCCESS, "held through the shake", {})

    def _in_hand(self) -> tuple[np.ndarray, np.ndarray]:
        """(T_world_grip, T_world_object), each (4, 4): what gracelang.sim.grip compares."""
        T_world_hand = self._pose(self._hand)
        T_world_tcp = T_world_hand @ np.linalg.inv(self._T_grasp_body) @ self.gripper.T_grasp_tcp
        fingers = np.array([self.d.xpos[f] for f in self._fingers])
        return grip.grip_frame(T_world_tcp, fingers), self._pose(self._object)

    def _pose(self, body: int) -> np.ndarray:
        T = np.eye(4)
        T[:3, :3] = self.d.xmat[body].reshape(3, 3)
        T[:3, 3] = self.d.xpos[body]
        return T

    def close(self) -> None:
        shutil.rmtree(self._folder, ignore_errors=True)

    def __enter__(self) -> MujocoHand:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def mujoco_hand_trial(
    obj: PartedObject | str,
    T_object_grasp: np.ndarray,
    robot: RobotLike | None = None,
    **params: float,
) -> TrialOutcome:
    """One MuJoCo floating-hand stability label for an object kind (or model) and a grasp."""
    with MujocoHand(obj, robot, **params) as lab:
        return lab.trial(T_object_grasp)
