"""The optimizer methods a `.grace` file may name in `optimize METHOD(...)`, as schemas.

Plain data (no torch), so that the language can check an `optimize` block without loading the
optimizers; `gracelang.optim.methods` binds each name to its implementation (a test checks that
the two name the same methods). Defaults follow the paper: R = 50, T = 10, K = 2, steps
1e-4 / 1e-5.
The paper leaves Θ open; 2 children per parent reached nearly the U of 10 (mean U of the kept
grasps -1.018 vs -1.011 on the shelf mug, S; E+C) in a quarter of the time.
The paper leaves Σ open too. Ours starts at 1 cm / 0.1 rad and, by default, shrinks to a fifth of
that by the last iteration (`anneal = 0.2`). A constant 1 cm is coarse next to the criteria's
slopes (sharpness 1000/m: one logit per mm): on a 14 mm-high fork handle its children rarely beat
their parents, and the kept grasps sat a millimetre or two too shallow (top-10 mean U -1.15
against filter-5000's -1.11). A constant 3 mm reached the U but collapsed the population onto
one lineage (top-10 spread 4 mm; at 2 mm all ten grasps of one run failed together). Annealing
did both: over shelf and diner, seeds 0-5, the sweep's own trials held 296 of 300 executed
grasps against 290 for the constant Σ, fork_1 60 of 60 against 54 (benchmarks/bench_sigma.py),
for 7 % more optimization time on the shelf mug (the finer children stay near the shelf, where
collision checks cost more; docs/experiments.md, "Why Σ is annealed").
`grace` and `es` start from a feasible pool (`gracelang.optim.pool`): `pool` grasps
drawn and scored once, the R lineages from the best of them. Fifty draws on the mug packed in
the `box` held no grasp that meets every level at seed 0 (0 of 10 executed; filter-1000 10):
a pool of 100 found them (10 of 10). Where even 100 hold fewer than `top` feasible grasps, the
pool doubles up to `pool_max` = 1,600 (gracelang/optim/pool.py; a fixed pool of 300 gained 3 of
240 executed grasps on tuning scenes, the growth 12). `spacing` and
`top_spacing` (greedy minimum SE(3) distance, of the lineages and of the returned order) are
off: at 2 cm, executed over ten targets and two seeds, they held 192 and 186 of 200 grasps
against 189 without, within noise (docs/experiments.md, "The feasible pool").
"""

from __future__ import annotations

from collections.abc import Sequence

from gracelang.schema.params import BackendSchema, Param

SAMPLES = Param("samples", "integer", 50, "grasps drawn from the sampler q0 (R)", 1, 100_000)
POOL = Param(
    "pool",
    "integer",
    100,
    "grasps drawn from q0 and scored once; the R lineages start from their best "
    "(0: off, start from R draws, the paper)",
    0,
    1_000_000,
)
POOL_MAX = Param(
    "pool_max",
    "integer",
    1600,
    "the pool grows, doubling, up to this many grasps while fewer than `top` of it are "
    "feasible: p > 0.5 on every criterion but the intention.* ones (at most `pool`: no growth)",
    0,
    1_000_000,
)
SPACING = Param(
    "spacing",
    "length",
    0.0,
    "least SE(3) distance between the lineages picked from the pool (0: the best R by U)",
    0.0,
    None,
)
TOP_SPACING = Param(
    "top_spacing",
    "length",
    0.0,
    "least SE(3) distance between the returned grasps, greedily in order of U; the rest follow "
    "(0: sorted by U)",
    0.0,
    None,
)
STEPS = Param("steps", "integer", 10, "outer iterations (T)", 0, 10_000)
INNER = Param("inner_steps", "integer", 2, "gradient steps on L per child (K)", 0, 1_000)
CHILDREN = Param("perturbations", "integer", 2, "children drawn per parent (Θ)", 1, 10_000)
STEP_T = Param("step_translation", "number", 1e-4, "gradient step on translation", 0.0, None)
STEP_R = Param("step_rotation", "number", 1e-5, "gradient step on rotation", 0.0, None)
SIGMA_T = Param("sigma_translation", "length", 0.01, "perturbation std of translation", 0.0, None)
SIGMA_R = Param("sigma_rotation", "angle", 0.1, "perturbation std of rotation", 0.0, None)
CLIP = Param("grad_clip", "number", 0.0, "clip the tangent gradient norm (0 = off)", 0.0, None)
ANNEAL = Param(
    "anneal",
    "number",
    0.2,
    "Σ at the last outer iteration as a fraction of the first (1: constant, the paper)",
    0.0,
    1.0,
    low_open=True,
)
ADAPTIVE = Param("adaptive", "boolean", False, "adapt Σ to the spread of the kept grasps")
BOUND = Param(
    "lower_bound", "string", "uniform", "weights of the levels in L", choices=("uniform", "rank")
)
SEED = Param("seed", "integer", 0, "random seed", 0, None)
DEADLINE = Param(
    "deadline",
    "number",
    0.0,
    "time budget [s] from the call: return the best grasps found by then, the iterations "
    "that fit (0: none, run every iteration)",
    0.0,
    None,
)
TOP = Param("top", "integer", 10, "best grasps kept for execution", 1, 100_000)

METHODS: dict[str, BackendSchema] = {
    s.name: s
    for s in (
        BackendSchema(
            "grace",
            (
                SAMPLES,
                POOL,
                POOL_MAX,
                SPACING,
                STEPS,
                INNER,
                CHILDREN,
                STEP_T,
                STEP_R,
                SIGMA_T,
                SIGMA_R,
                ANNEAL,
                CLIP,
                ADAPTIVE,
                BOUND,
                SEED,
                TOP,
                TOP_SPACING,
                DEADLINE,
            ),
            "GRaCE-OPT: evolution strategy outside, gradient ascent on L inside",
        ),
        BackendSchema(
            "filter",
            (Param("samples", "integer", 1000, SAMPLES.doc, 1, 1_000_000), SEED, TOP, DEADLINE),
            "sample-and-filter: draw n grasps, keep the best by U",
        ),
        BackendSchema(
            "es",
            (
                SAMPLES,
                POOL,
                POOL_MAX,
                SPACING,
                STEPS,
                CHILDREN,
                SIGMA_T,
                SIGMA_R,
                ANNEAL,
                ADAPTIVE,
                SEED,
                TOP,
                TOP_SPACING,
                DEADLINE,
            ),
            "evolution strategy only, no gradient steps",
        ),
        BackendSchema(
            "gradient",
            (SAMPLES, STEPS, STEP_T, STEP_R, CLIP, BOUND, SEED, TOP, DEADLINE),
            "gradient ascent on L only, no selection",
        ),
    )
}
DEFAULT_METHOD = "grace"


def method_owner(name: str) -> str:
    """How messages name a method, wherever its parameters come from: `optimizer 'grace'`."""
    return f"optimizer '{name}'"


class MethodLookup:
    """`SchemaLookup` over the optimizer methods: what the checker is given for `optimize`."""

    def schema(self, name: str) -> BackendSchema | None:
        return METHODS.get(name)

    def names(self) -> Sequence[str]:
        return list(METHODS)

    def unavailable_reason(self, name: str) -> str | None:
        return None


METHOD_LOOKUP = MethodLookup()
