"""`gracec robots` lists the shipped robots and checks a description file."""

from __future__ import annotations

import io
from pathlib import Path

from gracelang.cli import EXIT_OK, EXIT_USAGE, main
from gracelang.robots import shipped_names
from gracelang.robots.shipped import path_of


def _run(*argv: str) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    code = main(list(argv), stdout=out, stderr=err)
    return code, out.getvalue(), err.getvalue()


def test_the_listing_names_every_shipped_robot_with_reach_and_opening() -> None:
    code, out, _ = _run("robots")
    assert code == EXIT_OK
    lines = [line.split() for line in out.splitlines() if line.startswith("  ")]
    assert [line[0] for line in lines] == shipped_names()
    panda = next(line for line in lines if line[0] == "panda")
    assert panda[1:3] == ["7", "joints"] and "80" in panda


def test_a_description_file_is_checked_and_shown(tmp_path: Path) -> None:
    code, out, _ = _run("robots", str(path_of("panda")))
    assert code == EXIT_OK and "panda_link0 → panda_link8" in out
    bad = tmp_path / "bad.toml"
    bad.write_text(path_of("panda").read_text().replace("max_opening = 0.08", "max_opening = 0"))
    code, out, err = _run("robots", str(bad))
    assert code == EXIT_USAGE
    assert f"{bad}: gripper.max_opening: must be > 0" in err and "Traceback" not in err
