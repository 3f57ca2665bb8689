"""Tables and plots from rows: means over runs, failed trials counted but not averaged."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

from bench_tasks import ok_row, spec

from gracelang.experiments.grid import Curve, Experiment, Method
from gracelang.experiments.plots import plot_all
from gracelang.experiments.tables import markdown, stat
from gracelang.experiments.trial import FAILED

EXP = Experiment(
    "fake", "Fake", (Method("m", "filter"), Method("n", "grace")), top=2, scenes=("shelf",)
)


def rows():
    return [
        ok_row(spec("mug", 0, "m"), successes=2),
        ok_row(spec("mug", 1, "m"), successes=0),
        replace(ok_row(spec("mug", 2, "m")), status=FAILED, error="x", grasps=()),
        ok_row(spec("mug", 0, "n"), successes=1),
    ]


def test_stat_is_mean_and_sample_std() -> None:
    s = stat([2, 0])
    assert (s.mean, round(s.std, 6), s.n) == (1.0, round(2**0.5, 6), 2)
    assert stat([]).n == 0 and str(stat([])) == "–"


def test_success_table_rows() -> None:
    text = markdown(EXP, rows(), "Command: `x`")
    line_m = next(line for line in text.splitlines() if line.startswith("| m |"))
    assert "1.00 ± 1.41" in line_m and "50 %" in line_m and "3 (1)" in line_m
    line_n = next(line for line in text.splitlines() if line.startswith("| n |"))
    assert "1.00 ± 0.00" in line_n and "100 %" in line_n
    assert "Command: `x`" in text and "grasp_failure" in text


def test_priorities_table_and_plots(tmp_path: Path) -> None:
    exp = replace(EXP, table="priorities")
    text = markdown(exp, rows())
    line_m = next(line for line in text.splitlines() if line.startswith("| m |"))
    assert "| 0.500 | 0.900 |" in line_m  # clear: initial, optimized
    paths = plot_all(exp, rows(), tmp_path)
    assert {p.name for p in paths} == {"successes.png", "priorities.png"}
    assert all(p.stat().st_size > 5_000 for p in paths)


def test_curves_plot_for_experiments_with_curves(tmp_path: Path) -> None:
    methods = (Method("m", "filter", points=(("a", 10),)), Method("n", "grace", points=(("b", 5),)))
    exp = replace(EXP, methods=methods, curves=(Curve("a", "samples"), Curve("b", "samples")))
    paths = plot_all(exp, rows(), tmp_path)
    assert {p.name for p in paths} == {"successes.png", "curves.png"}


def test_contrast_table_gives_the_raised_criterion_gain_beside_the_paper() -> None:
    exp = replace(
        EXP,
        table="priorities",
        paper=(("n", "clear", 0.9), ("m", "clear", 0.6)),
        contrasts=(("clear", "n", "m"),),
    )
    base = rows()
    # every top-k grasp of ok_row has p(clear) 0.9; lower method m's to 0.5: a gain of 0.4
    lowered = [
        replace(
            r,
            grasps=tuple(
                replace(g, probabilities={**g.probabilities, "clear": 0.5}) for g in r.grasps
            ),
        )
        if r.method == "m"
        else r
        for r in base
    ]
    text = markdown(exp, lowered)
    line = next(line for line in text.splitlines() if line.startswith("| clear | n | m |"))
    assert "0.90 vs 0.60 (+0.30)" in line  # the paper's
    assert line.count("(+0.40)") == 2  # the scene and its one target
    assert "| clear: paper |" in text
