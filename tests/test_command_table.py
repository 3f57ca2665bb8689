"""README's command table is the one rendered from the command registry (no drift)."""

from __future__ import annotations

from pathlib import Path

import pytest

from gracelang.cli.reference import (
    BEGIN,
    END,
    MarkerError,
    render_table,
    replace_table,
    table_block,
)
from gracelang.cli.registry import COMMANDS

README = Path(__file__).parents[1] / "README.md"


def test_readme_table_is_the_generated_one() -> None:
    held = table_block(README.read_text(encoding="utf-8"))
    assert held == render_table(), (
        "README.md's command table differs from the registry; regenerate it with "
        "`python -m gracelang.cli.reference --write README.md`"
    )


def test_table_has_a_row_for_every_registered_command() -> None:
    table = render_table()
    rows = [line for line in table.splitlines() if line.startswith("| `")]
    assert [row.split("`")[1] for row in rows] == list(COMMANDS)
    assert "serve" in COMMANDS


def test_positional_choices_come_from_the_parser() -> None:
    bench = next(line for line in render_table().splitlines() if line.startswith("| `bench`"))
    for experiment in ("samples", "steps", "generalize", "targets"):
        assert experiment in bench
    assert "{samples\\|" in bench  # pipes escaped, so the row stays one table row


def test_required_options_and_default_command_in_the_synopsis() -> None:
    lines = render_table().splitlines()
    rank = next(line for line in lines if line.startswith("| `rank`"))
    assert "--grasps FILE --scene SCENE [options]" in rank
    run = next(line for line in lines if line.startswith("| `run`"))
    assert "`gracec [run] RULES.grace [options]`" in run


def test_replace_rewrites_only_the_block() -> None:
    text = f"intro\n{BEGIN}\nstale\n{END}\noutro\n"
    new = replace_table(text, "| a |\n")
    assert new == f"intro\n{BEGIN}\n| a |\n{END}\noutro\n"
    assert table_block(new) == "| a |\n"


def test_missing_markers_are_an_error() -> None:
    with pytest.raises(MarkerError):
        table_block("no table here\n")
    with pytest.raises(MarkerError):
        replace_table(f"{END}\n{BEGIN}\n", "| a |\n")


def test_write_regenerates_a_file_in_place(tmp_path: Path) -> None:
    from gracelang.cli.reference import main

    readme = tmp_path / "README.md"
    readme.write_text(f"# x\n{BEGIN}\n| old |\n{END}\n", encoding="utf-8")
    assert main(["--write", str(readme)]) == 0
    assert table_block(readme.read_text(encoding="utf-8")) == render_table()
    assert main(["--write", str(tmp_path / "missing.md")]) == 1
