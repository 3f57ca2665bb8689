"""Experiment grids: the paper's methods, every target of every scene, stable unique keys."""

from __future__ import annotations

import pytest

from gracelang.errors import GraceRuntimeError
from gracelang.experiments import EXPERIMENTS, get_experiment, plan
from gracelang.experiments.grid import curve_points
from gracelang.experiments.hierarchies import derive_spec, load_spec, resolve_rules
from gracelang.scenes import load_scene


def test_samples_crosses_methods_objects_and_seeds() -> None:
    exp = get_experiment("samples")
    specs, skipped = plan(exp, seeds=3)
    targets = sum(len(load_scene(s).targets) for s in exp.scenes)
    assert not skipped and len(specs) == len(exp.methods) * targets * 3
    assert len({s.key for s in specs}) == len(specs)
    assert [s.key for s in plan(exp, seeds=3)[0]] == [s.key for s in specs]  # stable
    labels = {m.label for m in exp.methods}
    assert {"GRaCE-50", "filter-5000"} <= labels and all(s.top == 10 for s in specs)


def test_every_experiment_plans_on_the_shipped_rules() -> None:
    for exp in EXPERIMENTS.values():
        specs, _ = plan(exp, scenes=["shelf"], seeds=1, targets=["mug"])
        assert len(specs) == len(exp.methods)


def test_without_removes_criteria_and_changes_keys() -> None:
    exp = get_experiment("ablation")
    full, _ = plan(exp, scenes=["shelf"], seeds=1, targets=["mug"])
    reduced, skipped = plan(exp, scenes=["shelf"], seeds=1, targets=["mug"], without=["stable"])
    assert skipped == ["S"]  # S alone minus S is nothing
    assert all("stable" in s.drop for s in reduced)
    assert not {s.key for s in full} & {s.key for s in reduced}


def test_another_robot_gets_its_own_keys_and_the_pandas_keep_theirs() -> None:
    """A sweep with the UR5e must not resume from the Panda's rows."""
    exp = get_experiment("samples").with_methods(["GRaCE-50"])
    panda, _ = plan(exp, scenes=["shelf"], seeds=1, targets=["mug"])
    ur5e, _ = plan(exp, scenes=["shelf"], seeds=1, targets=["mug"], robot="ur5e_2f85")
    assert [s.robot for s in panda] == ["panda"] and [s.robot for s in ur5e] == ["ur5e_2f85"]
    assert panda[0].key != ur5e[0].key


def test_a_trial_runs_the_main_job_with_its_robot(monkeypatch) -> None:
    import gracelang.runner
    from gracelang.experiments.trial import run_trial

    asked = []

    def run_job(request, *rest):  # type: ignore[no-untyped-def]
        asked.append(request.robot)
        raise RuntimeError("stop here")

    monkeypatch.setattr(gracelang.runner, "run_job", run_job)
    exp = get_experiment("samples").with_methods(["GRaCE-50"])
    (spec,), _ = plan(exp, scenes=["shelf"], seeds=1, targets=["mug"], robot="ur5e_2f85")
    row = run_trial(spec)
    assert asked == ["ur5e_2f85"] and row.robot == "ur5e_2f85" and "stop here" in str(row.error)


def test_keys_change_with_the_defaults_of_the_optimizer_a_method_runs(monkeypatch) -> None:
    """filter-1000 runs `filter` on a file that names `grace`: the spec has grace's defaults
    only, so a changed `filter` default must change the key (a resumed sweep reruns it)."""
    from dataclasses import replace

    from gracelang.schema.methods import METHODS

    exp = get_experiment("samples").with_methods(["filter-1000", "GRaCE-50"])
    before = [s.key for s in plan(exp, scenes=["shelf"], seeds=1, targets=["mug"])[0]]
    schema = METHODS["filter"]
    changed = tuple(replace(p, default=7) if p.name == "top" else p for p in schema.params)
    monkeypatch.setitem(METHODS, "filter", replace(schema, params=changed))
    after = [s.key for s in plan(exp, scenes=["shelf"], seeds=1, targets=["mug"])[0]]
    assert before[0] != after[0] and before[1] == after[1]  # filter's key moved, grace's not


def test_derived_spec_keeps_order_and_drops_empty_levels() -> None:
    spec = load_spec(str(resolve_rules("sec_ordered.grace")), ())
    derived = derive_spec(spec, ("stable",))
    assert [level.names for level in derived.levels] == [("reachable",), ("clear", "arm_clear")]
    assert [level.index for level in derived.levels] == [1, 2]
    with pytest.raises(GraceRuntimeError, match="no criterion"):
        derive_spec(spec, ("stabel",))
    with pytest.raises(GraceRuntimeError, match="empty"):
        derive_spec(spec, ("stable", "reachable", "clear", "arm_clear"))


def test_unknown_names_are_errors_that_list_the_choices() -> None:
    with pytest.raises(GraceRuntimeError, match="samples, ablation"):
        get_experiment("sample")
    with pytest.raises(GraceRuntimeError, match="GRaCE-OPT"):
        get_experiment("optimizer").with_methods(["GRACE"])
    with pytest.raises(GraceRuntimeError, match="not found"):
        resolve_rules("nope.grace")


def test_steps_curves_share_the_default_point() -> None:
    exp = get_experiment("steps")
    outer, inner = (curve_points(exp, c) for c in exp.curves)
    assert [x for _, x in outer] == [1, 5, 10, 20] and [x for _, x in inner] == [1, 2, 5]
    assert {m.label for m, _ in outer} & {m.label for m, _ in inner} == {"T=10, K=2"}
