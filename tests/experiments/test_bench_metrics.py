"""The agreement metric, executed success per family and the comparison tables, on hand-built
rows (no simulation)."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

from bench_tasks import EYE, spec

from gracelang.experiments.comparison import failure_table, family_table, versus_table
from gracelang.experiments.grid import Experiment, Method, get_experiment
from gracelang.experiments.metrics import agreement, arm_failure, family, success
from gracelang.experiments.plots import plot_all
from gracelang.experiments.tables import markdown
from gracelang.experiments.trial import FAILED, NOT_EXECUTED, GraspRecord, TrialRow

EXP = Experiment(
    "fake",
    "Fake",
    (Method("A", "grace"), Method("B", "filter")),
    table="generalize",
    top=4,
    versus=("A", "B"),
)
SURE = {"stable": 0.9, "clear": 0.8}
UNSURE = {"stable": 0.9, "clear": 0.4}


def grasp(
    rank: int, outcome: str, detail: str = "", p: dict | None = None, firm: bool = False
) -> GraspRecord:
    executed = outcome != NOT_EXECUTED
    success = outcome == "success"
    return GraspRecord(
        rank, -1.0, dict(p or SURE), 1, executed, success, outcome, detail, 0.1, EYE, firm
    )


def row(method: str, scene: str, target: str, grasps: list[GraspRecord], seed: int = 0):
    s = replace(spec(target, seed, method), scene=scene)
    return TrialRow(s.key, "fake", method, "grace", scene, target, seed, 4, grasps=tuple(grasps))


def rows() -> list[TrialRow]:
    a_shelf = [
        grasp(1, "success"),
        grasp(2, "robot_error", "no IK solution for the pre-grasp"),
        grasp(3, "grasp_failure", "collision at the pre-grasp with shelf"),
        grasp(4, "grasp_failure", "the object rose only 0.2 cm during a 15 cm lift"),
    ]
    a_box = [
        grasp(1, "success", firm=True),
        grasp(2, "success"),
        grasp(3, "robot_error", "no collision-free motion to the pre-grasp", UNSURE),
        grasp(4, NOT_EXECUTED, "its first priority does not hold"),
    ]
    b_shelf = [grasp(i, "success") for i in range(1, 5)]
    b_box = [
        grasp(1, "grasp_failure", "collision on the approach with box"),
        grasp(2, "grasp_failure", "the object rose only 1.3 cm during a 15 cm lift"),
        grasp(3, "success"),
        grasp(4, "robot_error", "no IK solution along the approach"),
    ]
    crashed = replace(row("A", "gen-box:1", "mug", [], seed=1), status=FAILED, error="x")
    return [
        row("A", "gen-shelf:3", "can", a_shelf),
        row("A", "gen-box:1", "mug", a_box),
        row("B", "gen-shelf:3", "can", b_shelf),
        row("B", "gen-box:1", "mug", b_box),
        crashed,
    ]


def test_family_of_generated_and_builtin_scenes() -> None:
    assert family("gen-shelf:103") == "gen-shelf" and family("shelf") == "shelf"
    assert family("scenes/my:scene.toml") == "scenes/my:scene.toml"


def test_arm_failures_are_no_ik_pre_grasp_collisions_and_no_motion() -> None:
    kinds = [arm_failure(g) for g in rows()[0].grasps]
    assert kinds == [None, "no IK", "pre-grasp collision", None]
    other = grasp(1, "robot_error", "no collision-free arm configuration found")
    assert arm_failure(other) == "other robot error"  # a new executor message still counts
    assert arm_failure(grasp(1, "grasp_failure", "collision on the approach with box")) is None


def test_agreement_counts_confident_executed_grasps_only() -> None:
    a = agreement(r for r in rows() if r.method == "A")
    # A: 4 confident executed on the shelf, 2 in the box (the unsure and the unexecuted left out)
    assert (a.confident, a.arm_failed, a.failed) == (6, 2, 3)
    assert a.kinds == {"no IK": 1, "pre-grasp collision": 1} and round(a.rate, 4) == 0.3333
    b = agreement(r for r in rows() if r.method == "B")
    assert (b.confident, b.arm_failed, b.approach, b.failed) == (8, 1, 1, 3)
    assert agreement([]).rate is None


def test_success_is_over_executed_grasps_and_skips_failed_trials() -> None:
    s = success(r for r in rows() if r.method == "A")
    assert (s.successes, s.executed, s.slots) == (3, 7, 8) and str(s) == "3 / 7 (43 %)"


def test_family_table_puts_methods_side_by_side_per_family() -> None:
    lines = family_table(EXP, rows()).splitlines()
    assert lines[0] == (
        "| scenes | runs per method | A: success / executed | B: success / executed "
        "| A: firm / executed | B: firm / executed | A − B |"
    )
    assert lines[2] == (
        "| all | 2 | 3 / 7 (43 %) | 5 / 8 (62 %) | 1 / 7 (14 %) | 0 / 8 (0 %) | -20 points |"
    )
    shelf = "| gen-shelf | 1 | 1 / 4 (25 %) | 4 / 4 (100 %) | 0 / 4 (0 %) | 0 / 4 (0 %) |"
    assert f"{shelf} -75 points |" in lines
    box = "| gen-box | 1 | 2 / 3 (67 %) | 1 / 4 (25 %) | 1 / 3 (33 %) | 0 / 4 (0 %) |"
    assert f"{box} +42 points |" in lines


def test_versus_table_flags_targets_where_the_method_is_below() -> None:
    text = versus_table(EXP, rows())
    assert text.startswith("A ≥ B on 1 of 2 scene/target pairs; below on gen-shelf:3/can.")
    shelf = next(line for line in text.splitlines() if line.startswith("| gen-shelf:3 |"))
    assert "| 1 / 4 | 4 / 4 |" in shelf and shelf.endswith("| -3 | **below** |")
    box = next(line for line in text.splitlines() if line.startswith("| gen-box:1 |"))
    assert box.endswith("| +1 |  |")
    assert versus_table(EXP, [r for r in rows() if r.method == "A"]) == ""  # no baseline
    extra = row("A", "gen-box:1", "mug", [grasp(1, "success")], seed=2)
    text = versus_table(EXP, [*rows(), extra])
    assert text.startswith("A ≥ B on 0 of 1 scene/target pairs; below on gen-shelf:3/can.")
    assert "Not compared (unequal trials): gen-box:1/mug." in text.splitlines()[0]


def test_failure_table_counts_reasons_with_numbers_blanked() -> None:
    text = failure_table(EXP, rows())
    lift = next(line for line in text.splitlines() if "rose only" in line)
    assert lift == "| grasp_failure | the object rose only x cm during a 15 cm lift | 1 | 1 | 2 |"
    assert "its first priority does not hold | 1 | 0 | 1 |" in text
    assert failure_table(EXP, [row("A", "shelf", "mug", [grasp(1, "success")])]).startswith("No ")


def test_generalize_markdown_has_every_section() -> None:
    text = markdown(EXP, rows())
    for heading in ("per method", "per scene family", "A vs B per scene", "Agreement", "Why"):
        assert heading in text
    method_a = next(line for line in text.splitlines() if line.startswith("| A |"))
    assert "| 3 (1) | 3 / 7 (43 %) | 1 / 7 (14 %) | 7 / 8 |" in method_a
    agree_a = next(line for line in text.splitlines() if line.startswith("| A | all | 6 |"))
    assert "| 2 | 33.3 % | 1 | 1 | 0 | 0 |" in agree_a


def test_samples_table_carries_the_agreement_figure() -> None:
    exp = replace(EXP, table="success", versus=())
    text = markdown(exp, rows())
    assert "## Agreement" in text and "| B | all | 8 | 1 | 12.5 % |" in text
    assert "per scene family" not in text


def test_shipped_generalize_and_targets_experiments() -> None:
    gen = get_experiment("generalize")
    assert gen.scenes == ("gen-shelf:100-113", "gen-table:100-112", "gen-box:100-112")
    assert [m.label for m in gen.methods] == ["GRaCE-50", "filter-5000"] and gen.seeds == 1
    assert gen.top == 10 and {m.rules for m in gen.methods} == {"sec.grace"}
    targets = get_experiment("targets")
    assert targets.versus == ("GRaCE-50", "filter-1000") and targets.seeds == 3


def test_generalize_and_targets_plots(tmp_path: Path) -> None:
    for table in ("generalize", "targets"):
        (path,) = plot_all(replace(EXP, table=table), rows(), tmp_path / table)
        assert path.name == "successes.png" and path.stat().st_size > 5_000


def test_an_arm_link_hit_on_the_approach_counts_and_a_hand_hit_does_not():
    from gracelang.experiments.metrics import ARM_ON_APPROACH, arm_failure

    def grasp(detail: str) -> GraspRecord:
        return GraspRecord(1, -1.0, {"a": 0.9}, 2, True, False, "grasp_failure", detail, 0.1, [])

    assert arm_failure(grasp("collision on the approach with shelf (panda_link6)")) == (
        ARM_ON_APPROACH
    )
    assert arm_failure(grasp("collision on the approach with shelf (panda_hand)")) is None
    assert arm_failure(grasp("collision on the approach with bowl (panda_leftfinger)")) is None


def test_an_arm_hit_is_read_with_the_trial_robot_s_links():
    """The UR5e's forearm is its arm, its 2F-85's knuckle its hand; Panda link names are not
    the UR5e's."""
    from gracelang.experiments.metrics import ARM_ON_APPROACH, arm_failure

    def grasp(detail: str) -> GraspRecord:
        return GraspRecord(1, -1.0, {"a": 0.9}, 2, True, False, "grasp_failure", detail, 0.1, [])

    forearm = grasp("collision on the approach with shelf (forearm_link, left_outer_knuckle)")
    assert arm_failure(forearm, "ur5e_2f85") == ARM_ON_APPROACH
    assert arm_failure(forearm) is None  # not the Panda's
    knuckle = grasp("collision on the approach with shelf (left_outer_knuckle)")
    assert arm_failure(knuckle, "ur5e_2f85") is None
    assert (
        arm_failure(grasp("collision on the approach with shelf (panda_link6)"), "ur5e_2f85")
        is None
    )
