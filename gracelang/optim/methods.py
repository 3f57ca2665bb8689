"""The optimizer methods a `.grace` file may name in `optimize METHOD(...)`, as schemas.

Plain data (no torch), so that the language can check an `optimize` block without loading the
optimizers. Defaults follow the paper (DESIGN.md §1): R = 50, T = 10, K = 2, steps 1e-4 / 1e-5.
The paper leaves Θ open; 2 children per parent reached nearly the U of 10 (mean U of the kept
grasps -1.018 vs -1.011 on the shelf mug, S; E+C) in a quarter of the time.
"""

from __future__ import annotations

from collections.abc import Sequence

from gracelang.lang.schema import BackendSchema, Param

SAMPLES = Param("samples", "integer", 50, "grasps drawn from the sampler q0 (R)", 1, 100_000)
STEPS = Param("steps", "integer", 10, "outer iterations (T)", 0, 10_000)
INNER = Param("inner_steps", "integer", 2, "gradient steps on L per child (K)", 0, 1_000)
CHILDREN = Param("perturbations", "integer", 2, "children drawn per parent (Θ)", 1, 10_000)
STEP_T = Param("step_translation", "number", 1e-4, "gradient step on translation", 0.0, None)
STEP_R = Param("step_rotation", "number", 1e-5, "gradient step on rotation", 0.0, None)
SIGMA_T = Param("sigma_translation", "length", 0.01, "perturbation std of translation", 0.0, None)
SIGMA_R = Param("sigma_rotation", "angle", 0.1, "perturbation std of rotation", 0.0, None)
CLIP = Param("grad_clip", "number", 0.0, "clip the tangent gradient norm (0 = off)", 0.0, None)
ADAPTIVE = Param("adaptive", "boolean", False, "adapt Σ to the spread of the kept grasps")
BOUND = Param(
    "lower_bound", "string", "uniform", "weights of the levels in L", choices=("uniform", "rank")
)
SEED = Param("seed", "integer", 0, "random seed", 0, None)
TOP = Param("top", "integer", 10, "best grasps kept for execution", 1, 100_000)

METHODS: dict[str, BackendSchema] = {
    s.name: s
    for s in (
        BackendSchema(
            "grace",
            (
                SAMPLES,
                STEPS,
                INNER,
                CHILDREN,
                STEP_T,
                STEP_R,
                SIGMA_T,
                SIGMA_R,
                CLIP,
                ADAPTIVE,
                BOUND,
                SEED,
                TOP,
            ),
            "GRaCE-OPT: evolution strategy outside, gradient ascent on L inside",
        ),
        BackendSchema(
            "filter",
            (Param("samples", "integer", 1000, SAMPLES.doc, 1, 1_000_000), SEED, TOP),
            "sample-and-filter: draw n grasps, keep the best by U",
        ),
        BackendSchema(
            "es",
            (SAMPLES, STEPS, CHILDREN, SIGMA_T, SIGMA_R, ADAPTIVE, SEED, TOP),
            "evolution strategy only, no gradient steps",
        ),
        BackendSchema(
            "gradient",
            (SAMPLES, STEPS, STEP_T, STEP_R, CLIP, BOUND, SEED, TOP),
            "gradient ascent on L only, no selection",
        ),
    )
}
DEFAULT_METHOD = "grace"


class MethodLookup:
    """`SchemaLookup` over the optimizer methods."""

    def schema(self, name: str) -> BackendSchema | None:
        return METHODS.get(name)

    def names(self) -> Sequence[str]:
        return list(METHODS)

    def unavailable_reason(self, name: str) -> str | None:
        return None
