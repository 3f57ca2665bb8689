"""`gracec compare` through `main(argv)`: one world and one set of samples, two hierarchies."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from cli_testkit import CLEAR_FIRST, REACH_FIRST, run, small_rules

CLEAR_FIRST_RULES = small_rules(8, CLEAR_FIRST)
REACH_FIRST_RULES = small_rules(8, REACH_FIRST)


@pytest.fixture
def rules(tmp_path: Path) -> tuple[str, str]:
    a, b = tmp_path / "clear_first.grace", tmp_path / "reach_first.grace"
    a.write_text(CLEAR_FIRST_RULES)
    b.write_text(REACH_FIRST_RULES)
    return str(a), str(b)


def test_side_by_side_text_and_folders(rules: tuple[str, str], tmp_path: Path) -> None:
    out_dir = tmp_path / "cmp"
    code, out, err = run(
        "compare", *rules, "--scene", "bowl", "--top", "3", "--no-render", "--out", str(out_dir)
    )
    assert code == 0, err
    assert "optimizing A (clear_first.grace" in err and "optimizing B (reach_first.grace" in err
    lines = out.splitlines()
    assert lines[0].startswith("compare on bowl / wooden_spoon: grace, seed 0, both from the same")
    assert "A: " in lines[1] and "(clear > reach)" in lines[1]
    assert "(reach > clear)" in lines[2]
    header = lines[3].split()
    assert header[:3] == ["rank", "A", "U"] and "p(clear)" in header and header[-1] == "moved"
    assert [line.split()[0] for line in lines[4:7]] == ["1", "2", "3"]
    assert any(line.startswith("mean p over the top 3 of A: clear") for line in lines)
    assert any(line.startswith("moved: i-th grasps median") for line in lines)
    assert sum(line.startswith("trade-off ") for line in lines) >= 2
    assert any(line.startswith("parts held by B: ") for line in lines)
    for side in ("a", "b"):
        report = json.loads((out_dir / side / "report.json").read_text())
        assert report["scene"] == "bowl" and (out_dir / side / "grasps.npz").is_file()
        assert report["executed"] == []  # compare does not execute unless asked
        assert "optimization" in report["timings"] and "perception" in report["timings"]
    data = json.loads((out_dir / "compare.json").read_text())
    assert [s["levels"] for s in data["sides"]] == ["clear > reach", "reach > clear"]


def test_json_and_the_same_file_twice_gives_the_same_grasps(
    rules: tuple[str, str], tmp_path: Path
) -> None:
    code, out, err = run(
        "compare",
        rules[0],
        rules[0],
        "--scene",
        "bowl",
        "--top",
        "4",
        "--no-render",
        "--emit",
        "json",
        "--out",
        str(tmp_path / "same"),
    )
    assert code == 0, err
    data = json.loads(out)
    a, b = data["sides"]
    assert len(a["grasps"]) == len(b["grasps"]) == 4
    assert [g["T_world_grasp"] for g in a["grasps"]] == [g["T_world_grasp"] for g in b["grasps"]]
    assert (
        max(data["moves"]["translation"]) == 0.0 and max(data["moves"]["nearest_rotation"]) < 1e-6
    )
    assert set(a["mean_top_probabilities"]) == {"clear", "reach"}
    assert all(g["part"] in ("handle", "head", None) for g in a["grasps"])


def test_usage_and_diagnostics_exit_codes(rules: tuple[str, str], tmp_path: Path) -> None:
    assert run("compare", rules[0], "--scene", "bowl")[0] == 2  # B.grace missing
    bad = tmp_path / "bad.grace"
    bad.write_text("priority 1: nothing\n")
    code, _, err = run("compare", rules[0], str(bad), "--scene", "bowl")
    assert code == 1 and "bad.grace" in err
    code, _, err = run("compare", *rules, "--scene", "bowl", "--samples", "-5")
    assert code == 2 and "samples" in err


@pytest.mark.slow
def test_execute_on_the_conflict_scene(tmp_path: Path) -> None:
    root = Path(__file__).resolve().parents[2]
    code, out, err = run(
        "compare",
        str(root / "rules/sce.grace"),
        str(root / "rules/sec_ordered.grace"),
        "--scene",
        "conflict_reach",
        "--samples",
        "16",
        "--steps",
        "2",
        "--top",
        "3",
        "--execute",
        "--out",
        str(tmp_path / "c"),
    )
    assert code == 0, err
    assert "executed A: " in out and "executed B: " in out
    assert (tmp_path / "c" / "compare.png").stat().st_size > 10_000
    data = json.loads((tmp_path / "c" / "compare.json").read_text())
    for side in data["sides"]:
        executed = [g for g in side["grasps"] if g["outcome"] is not None]
        assert executed and side["executed"] == len(executed)
        assert all(
            g["outcome"] in ("success", "robot_error", "grasp_failure", "sim_error")
            for g in executed
        )
    assert "execution A" in data["timings"] and "execution B" in data["timings"]
