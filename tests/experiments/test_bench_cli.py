"""`gracec bench` input: scene sets and seed ranges, `--targets all`, and the errors for bad input
(exit code 2, a message naming what was wrong), all before any trial runs."""

from __future__ import annotations

import io
from pathlib import Path

import pytest

from gracelang.cli import main
from gracelang.errors import ParameterError
from gracelang.experiments import get_experiment, plan
from gracelang.experiments.scenesets import expand_scenes
from gracelang.scenes import builtin_scenes, load_scene


def gracec(*argv: str) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    code = main(list(argv), out, err)
    return code, out.getvalue(), err.getvalue()


def test_seed_ranges_and_builtin_expand_in_order_without_duplicates() -> None:
    assert expand_scenes(["gen-shelf:3-5", "shelf", "gen-box:7"]) == [
        "gen-shelf:3",
        "gen-shelf:4",
        "gen-shelf:5",
        "shelf",
        "gen-box:7",
    ]
    assert expand_scenes(["gen-table:2-2", "gen-table:2"]) == ["gen-table:2"]
    assert expand_scenes(["builtin", "shelf"]) == list(builtin_scenes())
    assert expand_scenes(["scenes/my-kitchen.toml"]) == ["scenes/my-kitchen.toml"]


@pytest.mark.parametrize(
    ("name", "why"),
    [
        ("gen-shelf:9-3", "FIRST (9) is after LAST (3)"),
        ("gen-shelf:a-3", "must be seeds"),
        ("gen-shelf:1-", "must be seeds"),
        ("gen-shelf:-1-3", "must be seeds"),
        ("gen-kitchen:0-3", "'gen-kitchen' is not one of gen-table, gen-shelf, gen-box"),
    ],
)
def test_bad_ranges_are_parameter_errors(name: str, why: str) -> None:
    with pytest.raises(ParameterError, match="FAMILY:FIRST-LAST") as caught:
        expand_scenes([name])
    assert f"'{name}'" in str(caught.value) and why in str(caught.value)


def test_plan_takes_ranges_and_every_target() -> None:
    exp = get_experiment("generalize")
    specs, _ = plan(exp, scenes=["gen-shelf:0-1", "gen-table:0"], targets=["all"])
    assert [s.scene for s in specs] == ["gen-shelf:0", "gen-shelf:1", "gen-table:0"] * 2
    assert [s.method.label for s in specs] == ["GRaCE-50"] * 3 + ["filter-5000"] * 3
    assert all(s.seed == 0 and s.top == 10 for s in specs)
    everything, _ = plan(get_experiment("targets"), seeds=1, targets=["all"])
    assert {s.scene for s in everything} == set(builtin_scenes())
    assert len(everything) == 2 * sum(len(load_scene(n).targets) for n in builtin_scenes())


def test_bench_cli_refuses_bad_ranges_and_unknown_targets(tmp_path: Path) -> None:
    out = str(tmp_path / "b")
    code, _, err = gracec("bench", "generalize", "--scenes", "gen-box:5-2", "--out", out)
    assert code == 2 and "'gen-box:5-2'" in err and "Traceback" not in err
    code, _, err = gracec("bench", "samples", "--targets", "mugg", "--out", out)
    assert code == 2 and "'mugg'" in err and "mug, can" in err
    assert not Path(out, "results.jsonl").exists()  # nothing ran
