"""The paper's experiments as data: which methods, on which scenes and objects, with which seeds.

An `Experiment` is a list of `Method`s (optimizer, rules file, parameters, criteria removed);
`trials()` crosses them with scenes, their target objects and seeds into `TrialSpec`s, the
independent tasks that the executors run. Nothing here touches torch or the simulator, so a
grid can be listed (and its trial keys computed) in a fraction of a second.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from typing import Any

from gracelang.compiler import optimizer_defaults
from gracelang.errors import GraceRuntimeError
from gracelang.robots import DEFAULT_ROBOT

SCENES = ("shelf", "diner")  # the paper's Shelf and Diner
TOP = 10  # grasps executed per run (the paper's "successes out of 10")
SEC = "sec.grace"  # S; E and C — the paper's hierarchy without intention


@dataclass(frozen=True)
class Method:
    """One column of a paper figure: an optimizer with its parameters on a hierarchy.

    `rules` is a file name in the rules folder (or a path); `drop` names criteria removed from
    it (the criteria ablation builds S + E from S; E and C this way, so every variant shares the
    same criterion parameters). `points` place the method on curves of the plots, as
    (series, x) pairs.
    """

    label: str
    optimizer: str  # grace | filter | es | gradient
    rules: str = SEC
    params: Mapping[str, Any] = field(default_factory=dict)  # samples, steps, inner_steps, ...
    drop: tuple[str, ...] = ()
    points: tuple[tuple[str, float], ...] = ()  # e.g. (("GRaCE", 50),)

    def canonical(self) -> dict[str, Any]:
        return {
            "optimizer": self.optimizer,
            "rules": self.rules,
            "params": dict(sorted(self.params.items())),
            "drop": sorted(self.drop),
        }


@dataclass(frozen=True)
class Curve:
    """A line of a Fig. 12-style plot: the methods of `series`, along `x` (named `axis`)."""

    series: str
    axis: str  # x-axis label, e.g. "outer steps T"


@dataclass(frozen=True)
class Experiment:
    name: str
    title: str
    methods: tuple[Method, ...]
    table: str = "success"  # success | priorities | generalize | targets
    scenes: tuple[str, ...] = SCENES
    seeds: int = 3
    top: int = TOP
    curves: tuple[Curve, ...] = ()
    log_x: bool = False
    # the paper's figures beside ours: (method label, criterion, mean top-10 probability)
    paper: tuple[tuple[str, str, float], ...] = ()
    # (criterion, method that raises it, method that lowers it): the gains the table reports
    contrasts: tuple[tuple[str, str, str], ...] = ()
    # (method, baseline) compared side by side, per scene family and per scene/target
    versus: tuple[str, ...] = ()
    # judge every executed grasp again by the floating hand of each physics engine, on the
    # target alone (gracelang.runner.engines_judge)
    engines: bool = False

    def with_methods(self, labels: Sequence[str]) -> Experiment:
        """The experiment restricted to the named methods (unknown names are an error)."""
        known = {m.label: m for m in self.methods}
        unknown = [name for name in labels if name not in known]
        if unknown:
            raise GraceRuntimeError(
                f"experiment '{self.name}' has no method {unknown}; methods: {', '.join(known)}"
            )
        return replace(self, methods=tuple(known[name] for name in labels))


@dataclass(frozen=True)
class TrialSpec:
    """One task: run `method` on `target` in `scene` with `seed`, execute the best `top`.

    `rules_path` is resolved, `drop` includes the user's global removals, and `spec_hash` is the
    hash of the derived hierarchy, so that the key changes whenever what is optimized changes.
    """

    experiment: str
    method: Method
    rules_path: str
    drop: tuple[str, ...]
    spec_hash: str
    scene: str
    target: str
    seed: int
    top: int
    robot: str = DEFAULT_ROBOT  # a shipped name or a description file's path
    engines: bool = False  # also judge the executed grasps in each engine's floating hand

    @property
    def key(self) -> str:
        """Stable identity of the trial in a results file (resume skips keys already there).

        It holds the defaults of the method's optimizer too: the spec has the rules file's own
        method's, not those of the `filter` or `es` a method runs instead, and a resumed
        sweep must not keep rows made under defaults that have since changed."""
        config = {
            **self.method.canonical(),
            "drop": sorted(self.drop),
            "spec": self.spec_hash,
            "top": self.top,
            "defaults": optimizer_defaults(self.method.optimizer),
        }
        if self.robot != DEFAULT_ROBOT:  # the default robot is left out: Panda rows keep their keys
            config["robot"] = self.robot
        if self.engines:
            config["engines"] = True
        digest = hashlib.sha1(json.dumps(config, sort_keys=True).encode()).hexdigest()[:10]
        return f"{self.method.label}|{self.scene}|{self.target}|{self.seed}|{digest}"


def _samples() -> Experiment:
    grace = tuple(
        Method(f"GRaCE-{n}", "grace", SEC, {"samples": n}, points=(("GRaCE", n),))
        for n in (10, 50, 100)
    )
    filters = tuple(
        Method(f"filter-{n}", "filter", SEC, {"samples": n}, points=(("filter", n),))
        for n in (10, 50, 100, 1000, 5000)
    )
    return Experiment(
        "samples",
        "GRaCE (S; E and C) vs sample-and-filter by number of samples (paper Fig. 4)",
        grace + filters,
        curves=(Curve("GRaCE", "samples"), Curve("filter", "samples")),
        log_x=True,
    )


def _ablation() -> Experiment:
    # C is the hand's and the arm's clearance together; "hand only" is the paper's C alone
    variants = (
        ("S", ("reachable", "clear", "arm_clear")),
        ("S+E", ("clear", "arm_clear")),
        ("S+C", ("reachable",)),
        ("S+E+C (hand only)", ("arm_clear",)),
        ("S+E+C", ()),
    )
    methods = tuple(Method(label, "grace", SEC, {}, drop) for label, drop in variants)
    return Experiment("ablation", "GRaCE with criteria removed (paper criteria ablation)", methods)


def _optimizer() -> Experiment:
    methods = (
        Method("GRaCE-OPT", "grace", SEC, {"samples": 50}),
        Method("gradient", "gradient", SEC, {"samples": 50}),
        Method("ES", "es", SEC, {"samples": 1000}),
    )
    return Experiment("optimizer", "GRaCE-OPT vs gradient-only vs ES-only (paper Fig. 11)", methods)


def _priorities() -> Experiment:
    sce, sec = "S > C > E", "S > E > C"
    methods = (
        Method("S > C = E", "grace", "sec.grace"),
        Method(sce, "grace", "sce.grace"),
        Method(sec, "grace", "sec_ordered.grace"),
    )
    return Experiment(
        "priorities",
        "Reordered priorities: mean criterion probabilities, initial vs optimized (paper Table V)",
        methods,
        table="priorities",
        # conflict_reach first: the scene where E and C conflict (docs/experiments.md)
        scenes=("conflict_reach", *SCENES),
        paper=(
            (sec, "reachable", 0.76),
            (sec, "clear", 0.63),
            (sce, "reachable", 0.56),
            (sce, "clear", 0.89),
        ),
        contrasts=(("reachable", sec, sce), ("clear", sce, sec)),
    )


def _steps() -> Experiment:
    T, K = "T (K = 2)", "K (T = 10)"
    settings = [(t, 2) for t in (1, 5, 10, 20)] + [(10, k) for k in (1, 5)]
    methods = []
    for t, k in sorted(settings):
        points: tuple[tuple[str, int], ...] = ((T, t),) if k == 2 else ()
        points += ((K, k),) if t == 10 else ()  # T=10, K=2 runs once, on both curves
        params = {"steps": t, "inner_steps": k}
        methods.append(Method(f"T={t}, K={k}", "grace", SEC, params, points=points))
    return Experiment(
        "steps",
        "Outer steps T and inner steps K: success against time (paper Fig. 12)",
        tuple(methods),
        curves=(Curve(T, "outer steps T"), Curve(K, "inner steps K")),
    )


# The held-out generated scenes (40): never run while tuning; seeds 0-9 are the tuning seeds.
HELD_OUT = ("gen-shelf:100-113", "gen-table:100-112", "gen-box:100-112")


def _grace_versus_filter(name: str, doc: str, filtered: int, **where: Any) -> Experiment:
    """GRaCE-50 against filter-`filtered` under S; E and C, tabled side by side."""
    grace, filter_ = "GRaCE-50", f"filter-{filtered}"
    methods = (
        Method(grace, "grace", SEC, {"samples": 50}),
        Method(filter_, "filter", SEC, {"samples": filtered}),
    )
    return Experiment(name, doc, methods, table=name, versus=(grace, filter_), **where)


def _generalize() -> Experiment:
    return _grace_versus_filter(
        "generalize",
        "Generalisation: GRaCE-50 vs filter-5000 (S; E and C) on generated scenes",
        5000,
        scenes=HELD_OUT,
        seeds=1,
    )


def _targets() -> Experiment:
    return _grace_versus_filter(
        "targets",
        "Every target of every built-in scene: GRaCE-50 vs filter-1000 (S; E and C)",
        1000,
        scenes=("builtin",),
    )


def _engines() -> Experiment:
    return Experiment(
        "engines",
        "GRaCE-50's executed grasps judged by the floating hand in PyBullet and in MuJoCo, "
        "on the target alone (S; E and C)",
        (Method("GRaCE-50", "grace", SEC, {"samples": 50}),),
        table="engines",
        scenes=("builtin",),
        seeds=1,
        engines=True,
    )


EXPERIMENTS: dict[str, Experiment] = {
    e.name: e
    for e in (
        _samples(),
        _ablation(),
        _optimizer(),
        _priorities(),
        _steps(),
        _generalize(),
        _targets(),
        _engines(),
    )
}


def curve_points(experiment: Experiment, curve: Curve) -> list[tuple[Method, float]]:
    """The methods drawn on `curve` with their x, sorted along x."""
    found = [(m, x) for m in experiment.methods for s, x in m.points if s == curve.series]
    return sorted(found, key=lambda mx: mx[1])


def get_experiment(name: str) -> Experiment:
    if name not in EXPERIMENTS:
        raise GraceRuntimeError(
            f"unknown experiment {name!r}; experiments: {', '.join(EXPERIMENTS)}"
        )
    return EXPERIMENTS[name]
