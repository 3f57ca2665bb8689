"""The fixed schemas that the golden fixtures are rendered against.

A frozen copy of the built-in backends, optimizer methods and context vocabulary (tasks, object
kinds, part names) the fixtures name, so that adding a backend, a task or a kind rewrites no
language fixture: the fixtures specify the language, `gracec backends`, the task table and the
criteria tests specify the rest. Plus `vision.depth`, a backend whose library is missing, for the
`unavailable-backend` fixture.
Only `schema`, `names` and `unavailable_reason` are used: these backends are checked, never run.
"""

from __future__ import annotations

from collections.abc import Sequence

from gracelang.criteria.catalog import Builtin
from gracelang.criteria.registry import Registry
from gracelang.lang.conditions import Vocabulary
from gracelang.schema.params import BackendSchema, Param

MISSING_MODULE = "grace_fixture_library_that_is_not_installed"


def _open(name: str, kind: str, default: float, doc: str, low: float, high: float | None) -> Param:
    return Param(name, kind, default, doc, low, high, low_open=True)


BACKENDS = (
    BackendSchema(
        "stability.net",
        (
            Param("points", "integer", 512, "object points sampled per grasp", 16, 8192),
            _open("temperature", "number", 1.0, "divides the logit", 0.0, None),
            Param("seed", "integer", 0, "seed of the deterministic point sampling", 0, None),
        ),
        "Learned stability.",
    ),
    BackendSchema(
        "execution.reach",
        (
            Param("omega_min", "number", 0.001, "manipulability threshold ω_th", 0.0, None),
            _open(
                "ik_tolerance", "length", 0.01, "SE(3) distance under which IK succeeded", 0, None
            ),
            Param(
                "pregrasp",
                "length",
                0.05,
                "pre-grasp offset back along the approach axis",
                0.0,
                0.5,
            ),
            _open("sharpness", "number", 1000.0, "slope C_m = C_w of the logits", 0.0, None),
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
        "Reachability.",
    ),
    BackendSchema(
        "collision.boxes",
        (
            Param("clearance", "length", 0.0025, "required distance d_th", 0.0, 0.1),
            _open("sharpness", "number", 1000.0, "slope C_c of the logit", 0.0, None),
            _open("smoothing", "length", 0.0002, "temperature τ of the smooth minimum", 0.0, 0.01),
            Param("opening", "length", 0.08, "finger opening (pad to pad)", 0.0, 0.08),
            Param("padding", "length", 0.002, "margin added to every box", 0.0, 0.05),
            Param("object", "boolean", True, "the hand must not hit the target object either"),
            Param(
                "approach", "length", 0.05, "the path in from the pre-grasp must be clear", 0.0, 0.3
            ),
        ),
        "Clearance.",
    ),
    BackendSchema(
        "collision.coal",
        (
            Param("clearance", "length", 0.0025, "required distance", 0.0, 0.1),
            _open("sharpness", "number", 1000.0, "slope of the logit", 0.0, None),
            Param("engine", "string", "coal", "distance engine", choices=("coal", "fcl")),
        ),
        "Exact clearance.",
    ),
    BackendSchema(
        "intention.region",
        (
            Param("task", "string", "auto", 'task name ("use", "handover", ...)'),
            _open("radius", "length", 0.03, "beyond this distance from the cloud p = 0", 0.0, 0.5),
        ),
        "Task regions.",
    ),
)
REQUIRED = BackendSchema(
    "intention.part",
    (Param("label", "string", None, "the part to grasp, as the object file names it"),),
    "Grasp a named part (a parameter without a default, for the `missing-argument` fixture).",
)
UNAVAILABLE = BackendSchema("vision.depth", (), "Needs a library that is not installed.")

_GRACE = (
    Param("samples", "integer", 50, "grasps drawn from the sampler q0 (R)", 1, 100_000),
    Param("steps", "integer", 10, "outer iterations (T)", 0, 10_000),
    Param("inner_steps", "integer", 2, "gradient steps on L per child (K)", 0, 1_000),
    Param("sigma_translation", "length", 0.01, "perturbation std of translation", 0.0, None),
    Param("sigma_rotation", "angle", 0.1, "perturbation std of rotation", 0.0, None),
    Param("adaptive", "boolean", False, "adapt Σ to the spread of the kept grasps"),
    Param("seed", "integer", 0, "random seed", 0, None),
)
METHODS = {
    s.name: s
    for s in (
        BackendSchema("grace", _GRACE, "GRaCE-OPT."),
        BackendSchema("filter", (_GRACE[0], _GRACE[-1]), "sample-and-filter."),
    )
}


VOCABULARY = Vocabulary(
    tasks=("handover", "hold", "use"),
    kinds=("bottle", "bowl", "box", "can", "fork", "knife", "mug", "pan", "scissors"),
    parts=("blade", "body", "handle", "head", "neck", "rim", "shaft"),
)


class FixtureMethods:
    """`SchemaLookup` over the frozen methods."""

    def schema(self, name: str) -> BackendSchema | None:
        return METHODS.get(name)

    def names(self) -> Sequence[str]:
        return list(METHODS)

    def unavailable_reason(self, name: str) -> str | None:
        return None


def fixture_registry() -> Registry:
    """The frozen backends as built-ins (always available) and `vision.depth` (never)."""
    builtins = {s.name: Builtin(s, "gracelang.criteria.unused", ()) for s in (*BACKENDS, REQUIRED)}
    builtins[UNAVAILABLE.name] = Builtin(
        UNAVAILABLE, "gracelang.criteria.unused", (MISSING_MODULE,)
    )
    registry = Registry(builtins=builtins)
    registry._loaded = True  # no entry points: installed plugins must not change the fixtures
    return registry
