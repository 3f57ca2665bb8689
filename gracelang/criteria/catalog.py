"""The built-in criterion backends as data: name, summary, parameters, where the code is.

The checker, `gracec backends` and the language server read these without importing a
backend's libraries (torch, pinocchio, coal, numba): `Registry` serves a built-in schema from
here and imports `module` only when a criterion is created. Each criterion class takes its
`params` from here, so the schema is written once.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from gracelang.schema.params import BackendSchema, Param

AUTO_TASK = "auto"  # intention.region: take the task from the context's intent
# execution.plan's logistic in the path clearance, fitted to the planner (benchmarks/bench_plan.py)
PLAN_CLEARANCE = 0.002  # [m]
PLAN_SHARPNESS = 200.0  # [1/m]
WIDEST_OPENING = 0.2  # [m] any gripper's; the criterion checks the context robot's own
ROBOT_OPENING = "the robot's max opening (0.08 m on the Panda)"
ROBOT_PADDING = "the robot's collision padding (2 mm on the Panda)"
ROBOT_PREGRASP = "the robot's pre-grasp distance (5 cm on the Panda)"


@dataclass(frozen=True)
class Builtin:
    """A built-in backend: its schema, the module that registers it, what it imports."""

    schema: BackendSchema
    module: str
    requires: tuple[str, ...]  # top-level modules that must be importable


def _builtin(
    name: str, doc: str, module: str, requires: tuple[str, ...], *params: Param
) -> Builtin:
    return Builtin(BackendSchema(name, params, doc), module, requires)


BUILTINS: dict[str, Builtin] = {
    b.schema.name: b
    for b in (
        _builtin(
            "stability.net",
            (
                "Learned stability: a PointNet-style network over the object points near the "
                "closing region, and-ed with a contact gate; the robot's gripper's weights "
                "(shipped for the Panda and the 2F-85; gracec train stability for others; "
                "docs/stability.md)."
            ),
            "gracelang.criteria.stability.net",
            ("torch",),
            Param("points", "integer", 512, "object points sampled per grasp", 16, 8192),
            Param("temperature", "number", 1.0, "divides the logit", 0.0, None, low_open=True),
            Param("seed", "integer", 0, "seed of the deterministic point sampling", 0, None),
            Param(
                "shift",
                "length",
                0.0,
                "robustness: p is the mean over the grasp moved this far both ways along each "
                "axis (and turned by `turn`); 0: the grasp alone",
                0.0,
                0.05,
            ),
            Param(
                "turn",
                "angle",
                0.0,
                "robustness: the grasp also turned this far both ways about its approach",
                0.0,
                math.pi / 2,
            ),
        ),
        _builtin(
            "stability.antipodal",
            (
                "Analytic stability: object between the fingers, opposing normals inside the "
                "friction cone; no training."
            ),
            "gracelang.criteria.stability.antipodal",
            ("torch",),
            Param(
                "friction",
                "number",
                0.5,
                "friction coefficient of the friction-cone test",
                0.0,
                2.0,
            ),
            Param("sharpness", "number", 100.0, "slope of the logit", 0.0, None, low_open=True),
            Param("points", "integer", 512, "object points sampled per grasp", 16, 8192),
            Param("threshold", "number", 0.03, "score at which p = 1/2", 0.0, 1.0),
            Param(
                "opening",
                "length",
                None,
                "finger opening before closing",
                0.01,
                WIDEST_OPENING,
                unset=ROBOT_OPENING,
            ),
            Param(
                "softness", "length", 0.002, "width of the soft box edges", 0.0, 0.02, low_open=True
            ),
            Param(
                "approach",
                "length",
                None,
                "hand swept back this far for collision",
                0.0,
                0.2,
                unset=ROBOT_PREGRASP,
            ),
            Param("seed", "integer", 0, "seed of the deterministic point pool", 0, None),
        ),
        _builtin(
            "execution.reach",
            (
                "Reachability: IK for the grasp and its pre-grasp on the Panda (Pinocchio); p = "
                "σ(-C d) if IK fails, else σ(C (ω - ω_min))."
            ),
            "gracelang.criteria.execution.reach",
            ("torch", "pinocchio", "numba"),
            Param("omega_min", "number", 0.001, "manipulability threshold ω_th", 0.0, None),
            Param(
                "ik_tolerance",
                "length",
                0.01,
                "SE(3) distance under which IK succeeded",
                0.0,
                None,
                low_open=True,
            ),
            Param(
                "pregrasp",
                "length",
                None,
                "pre-grasp offset back along the approach axis",
                0.0,
                0.5,
                unset=ROBOT_PREGRASP,
            ),
            Param(
                "sharpness",
                "number",
                1000.0,
                "slope C_m = C_w of the logits",
                0.0,
                None,
                low_open=True,
            ),
            Param("solver", "string", "dls", "IK solver", choices=("dls", "ipopt")),
            Param(
                "rotation_weight",
                "number",
                0.1,
                "metres of SE(3) distance per radian [m/rad]",
                0.0,
                None,
            ),
        ),
        _builtin(
            "execution.plan",
            (
                "A path from the ready pose to the pre-grasp: the arm's clearance (spheres) "
                "along a straight joint path and two with a raised or lowered via, at "
                "execution.reach's IK solution; p = σ(C (d_path - clearance)), calibrated "
                "against the executor's planner (docs/plan.md)."
            ),
            "gracelang.criteria.execution.plan",
            ("torch", "pinocchio", "numba"),
            Param(
                "clearance",
                "length",
                PLAN_CLEARANCE,
                "path clearance at which p = 0.5 (calibrated)",
                -0.05,
                0.1,
            ),
            Param(
                "sharpness",
                "number",
                PLAN_SHARPNESS,
                "slope C of the logit (calibrated)",
                0.0,
                None,
                low_open=True,
            ),
            Param(
                "smoothing",
                "length",
                0.001,
                "temperature τ of the smooth minimum along a path and maximum over paths",
                0.0,
                0.01,
                low_open=True,
            ),
            Param(
                "pregrasp",
                "length",
                None,
                "pre-grasp offset; equal to execution.reach's, the IK solutions are shared",
                0.0,
                0.5,
                unset=ROBOT_PREGRASP,
            ),
            Param("solver", "string", "dls", "IK solver", choices=("dls", "ipopt")),
            Param("states", "integer", 3, "arm states checked per path segment", 1, 32),
            Param(
                "lift",
                "length",
                0.2,
                "how far the via configurations move the hand up and down; 0: straight only",
                0.0,
                0.5,
            ),
        ),
        _builtin(
            "collision.boxes",
            (
                "Clearance: p = σ(C_c (d_min - clearance)), d_min from the obstacle points to "
                "the gripper boxes (the paper's formulation)."
            ),
            "gracelang.criteria.collision.boxes",
            ("torch",),
            Param("clearance", "length", 0.0025, "required distance d_th", 0.0, 0.1),
            Param(
                "sharpness", "number", 1000.0, "slope C_c of the logit", 0.0, None, low_open=True
            ),
            Param(
                "smoothing",
                "length",
                0.0002,
                "temperature τ of the smooth minimum",
                0.0,
                0.01,
                low_open=True,
            ),
            Param(
                "opening",
                "length",
                None,
                "finger opening (pad to pad)",
                0.0,
                WIDEST_OPENING,
                unset=ROBOT_OPENING,
            ),
            Param(
                "padding",
                "length",
                None,
                "margin added to every box",
                0.0,
                0.05,
                unset=ROBOT_PADDING,
            ),
            Param("object", "boolean", True, "the hand must not hit the target object either"),
            Param(
                "approach",
                "length",
                None,
                "the straight path in from the pre-grasp this far back must be clear too",
                0.0,
                0.3,
                unset=ROBOT_PREGRASP,
            ),
        ),
        _builtin(
            "collision.coal",
            (
                "Exact clearance with coal (or python-fcl) between the gripper's convex pieces "
                "and the scene geometry."
            ),
            "gracelang.criteria.collision.exact",
            ("torch", "coal"),
            Param("clearance", "length", 0.0025, "required distance", 0.0, 0.1),
            Param("sharpness", "number", 1000.0, "slope of the logit", 0.0, None, low_open=True),
            Param("engine", "string", "coal", "distance engine", choices=("coal", "fcl")),
            Param("resolution", "length", 0.01, "octree voxel size for a cloud scene", 0.001, 0.1),
            Param(
                "opening",
                "length",
                None,
                "finger opening (pad to pad)",
                0.0,
                WIDEST_OPENING,
                unset=ROBOT_OPENING,
            ),
            Param(
                "padding",
                "length",
                None,
                "margin added to every box",
                0.0,
                0.05,
                unset=ROBOT_PADDING,
            ),
        ),
        _builtin(
            "collision.robot",
            (
                "Arm clearance: the Panda's links (spheres enclosing its collision meshes) at "
                "the IK solutions of the grasp and the pre-grasp, against the environment cloud "
                "and the scene geometry where the context has it; p = σ(C (d_min - clearance))."
            ),
            "gracelang.criteria.collision.robot",
            ("torch", "pinocchio", "numba"),
            Param("clearance", "length", 0.005, "required distance of every link", 0.0, 0.1),
            Param("sharpness", "number", 1000.0, "slope C of the logit", 0.0, None, low_open=True),
            Param(
                "smoothing",
                "length",
                0.001,
                "temperature τ of the smooth minimum",
                0.0,
                0.01,
                low_open=True,
            ),
            Param(
                "pregrasp",
                "length",
                None,
                "pre-grasp offset; equal to execution.reach's, the IK solutions are shared",
                0.0,
                0.5,
                unset=ROBOT_PREGRASP,
            ),
            Param("solver", "string", "dls", "IK solver", choices=("dls", "ipopt")),
            Param(
                "free_arm",
                "boolean",
                True,
                "where the arm collides, search its self-motion and restarts for a free one",
            ),
        ),
        _builtin(
            "intention.region",
            (
                "Task regions: the contact region on the parts the task prefers, off the "
                "avoided ones, near the object (tasks.toml)."
            ),
            "gracelang.criteria.intention.region",
            ("torch",),
            Param(
                "task",
                "string",
                AUTO_TASK,
                'task name ("use", "handover", ...); "auto" takes the intent from the context',
            ),
            Param(
                "radius",
                "length",
                0.03,
                "beyond this distance from the cloud p = 0",
                0.0,
                0.5,
                low_open=True,
            ),
            Param(
                "sharpness",
                "number",
                200.0,
                "slope of the logit per metre",
                0.0,
                None,
                low_open=True,
            ),
            Param(
                "gate_sharpness",
                "number",
                1000.0,
                "slope per metre of the gate that zeroes p beyond `radius`",
                0.0,
                None,
                low_open=True,
            ),
            Param(
                "smoothing",
                "length",
                0.002,
                "temperature τ of the soft minimum over the part points",
                0.0,
                0.05,
                low_open=True,
            ),
            Param(
                "table",
                "string",
                "",
                "path of a TOML task table merged over the built-in one (empty: built-in only)",
            ),
        ),
    )
}


def builtin_params(name: str) -> tuple[Param, ...]:
    """The parameters of built-in `name`: what its class declares as `params`."""
    return BUILTINS[name].schema.params
