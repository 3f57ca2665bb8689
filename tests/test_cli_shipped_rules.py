"""Shipped rules by name: the resolver, `gracec rules`, `gracec init`, and every command's rules
argument, through `main(argv)`."""

from __future__ import annotations

import io
import json
from pathlib import Path

import pytest

from gracelang import shipped_rules
from gracelang.cli import main
from gracelang.cli.registry import COMMANDS
from gracelang.errors import ParameterError

ROOT = Path(__file__).parents[1]
CHECKOUT_RULES = sorted(p.name for p in (ROOT / "rules").glob("*.grace"))


def run(*argv: str) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    code = main(list(argv), stdout=out, stderr=err)
    return code, out.getvalue(), err.getvalue()


@pytest.fixture
def elsewhere(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """A current folder outside the checkout, where `rules/...` names nothing."""
    folder = tmp_path / "elsewhere"
    folder.mkdir()
    monkeypatch.chdir(folder)
    return folder


def test_a_checkout_ships_its_rules_folder() -> None:
    assert shipped_rules.folder() == (ROOT / "rules").resolve()
    assert [n + ".grace" for n in shipped_rules.names()] == CHECKOUT_RULES


@pytest.mark.usefixtures("elsewhere")
def test_a_name_with_or_without_suffix_is_the_shipped_file() -> None:
    handover = shipped_rules.folder() / "handover.grace"
    assert shipped_rules.find("handover") == handover
    assert shipped_rules.find("handover.grace") == handover
    assert shipped_rules.find("rules/handover.grace") is None  # a path, and none here
    assert shipped_rules.find("hanover") is None


def test_an_existing_file_wins_over_a_shipped_name_and_a_folder_does_not(elsewhere: Path) -> None:
    (elsewhere / "handover").write_text("priority 1: x\n")
    assert shipped_rules.find("handover") == Path("handover")
    (elsewhere / "sec").mkdir()  # say, the runs of sec.grace
    assert shipped_rules.find("sec") == shipped_rules.folder() / "sec.grace"


@pytest.mark.usefixtures("elsewhere")
def test_an_unknown_name_says_what_is_shipped() -> None:
    with pytest.raises(ParameterError) as caught:
        shipped_rules.resolve("rules/hanover.grace")
    message = str(caught.value)
    assert "no rules file 'rules/hanover.grace'" in message
    assert "did you mean 'handover'?" in message
    assert "shipped rules: " + ", ".join(shipped_rules.names()) in message


def test_no_shipped_name_is_also_a_command() -> None:
    """`gracec NAME` runs the command NAME; a shipped file of that name could not be run so."""
    main(["--version"], stdout=io.StringIO())  # loads the registry
    assert set(shipped_rules.names()) & set(COMMANDS) == set()


@pytest.mark.usefixtures("elsewhere")
def test_check_and_explain_take_a_shipped_name() -> None:
    code, out, err = run("check", "handover", "sec.grace")
    assert code == 0, err
    assert f"{shipped_rules.folder() / 'handover.grace'}: ok (3 levels, 5 criteria)" in out
    assert f"{shipped_rules.folder() / 'sec.grace'}: ok (2 levels" in out
    code, out, err = run("explain", "handover", "--emit", "ast")
    assert code == 0 and "handover" in out, err
    code, out, _ = run("explain", "handover")
    assert code == 0 and "hierarchy handover" in out


@pytest.mark.usefixtures("elsewhere")
def test_check_of_a_missing_file_is_still_a_diagnostic_naming_the_shipped_rules() -> None:
    code, out, err = run("check", "handover", "hanover")
    assert code == 1 and ": ok (" in out
    assert "cannot find 'hanover'" in err
    assert "did you mean 'handover'?" in err and "shipped rules: common, handover" in err
    code, out, _ = run("check", "--format", "json", "hanover")
    (diagnostic,) = json.loads(out)["files"][0]["diagnostics"]
    assert code == 1 and diagnostic["code"] == "missing-file"
    assert "did you mean 'handover'?" in diagnostic["hint"]
    code, _, err = run("explain", "hanover")
    assert code == 1 and "did you mean 'handover'?" in err


@pytest.mark.parametrize(
    "argv",
    [
        ("hanover", "--scene", "shelf"),
        ("run", "hanover", "--scene", "shelf"),
        ("rank", "hanover", "--grasps", "g.npy", "--scene", "shelf"),
        ("compare", "handover", "hanover", "--scene", "shelf"),
        ("bench", "samples", "--rules", "hanover"),
    ],
    ids=lambda argv: argv[0],
)
def test_a_job_with_an_unknown_rules_name_is_a_usage_error_before_any_work(
    argv: tuple[str, ...], elsewhere: Path
) -> None:
    code, out, err = run(*argv, "--out", str(elsewhere / "out"))
    assert code == 2, err
    assert "no rules file 'hanover'" in err and "did you mean 'handover'?" in err
    assert out == "" and not (elsewhere / "out").exists()


def test_a_mistyped_command_is_not_read_as_a_rules_file() -> None:
    code, _, err = run("chek", "rules/handover.grace")
    assert code == 2 and "did you mean 'check'?" in err
    code, _, err = run("handover")  # a rules name: the run form, which needs --scene
    assert code == 2 and "--scene" in err


def test_rules_lists_each_shipped_file_with_its_levels_and_description() -> None:
    code, out, err = run("rules")
    assert code == 0, err
    lines = out.splitlines()
    assert str(shipped_rules.folder()) in lines[0]
    handover = next(i for i, line in enumerate(lines) if line.split()[:1] == ["handover"])
    assert lines[handover].split(None, 1)[1] == "stable > reachable & clear & arm_clear > handover"
    assert lines[handover + 1].strip() == "hand an object to a person (the paper's ranking)."
    listed = [line.split()[0] for line in lines[1:] if line.startswith("  ") and line[2] != " "]
    assert listed == shipped_rules.names()


def test_init_copies_every_shipped_file_and_never_overwrites_unasked(elsewhere: Path) -> None:
    target = elsewhere / "mine"
    code, out, err = run("init", str(target))
    assert code == 0, err
    copies = sorted(p.name for p in target.iterdir() if p.is_file())
    written = sorted(p.relative_to(target) for p in target.rglob("*") if p.is_file())
    assert copies == CHECKOUT_RULES and f"wrote {len(written)} files into {target}" in out
    assert (target / "tests" / "use.toml").is_file()  # the rules' tests come with them
    for name in copies:
        assert (target / name).read_bytes() == (shipped_rules.folder() / name).read_bytes()
    assert run("check", *(str(target / name) for name in copies))[0] == 0  # `use` finds common

    (target / "sec.grace").write_text("# my own\n")
    code, out, err = run("init", str(target))
    assert code == 2 and out == ""
    assert "already holds common.grace" in err and "--force" in err
    assert (target / "sec.grace").read_text() == "# my own\n"
    code, _, err = run("init", str(target), "--force")
    assert code == 0, err
    shipped = shipped_rules.folder() / "sec.grace"
    assert (target / "sec.grace").read_bytes() == shipped.read_bytes()


def test_init_copies_subfolders_and_refuses_a_file_as_folder(
    elsewhere: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    packaged = elsewhere / "site" / "rules"
    (packaged / "tests").mkdir(parents=True)
    (packaged / "a.grace").write_text("priority 1: a\n")
    (packaged / "tests" / "a.toml").write_text("x = 1\n")
    monkeypatch.setattr(shipped_rules, "_PACKAGED", packaged)  # as a wheel installs them
    assert shipped_rules.names() == ["a"]
    code, out, err = run("init", "copy")
    assert code == 0, err
    assert (elsewhere / "copy" / "tests" / "a.toml").read_text() == "x = 1\n"
    assert "wrote 2 files" in out
    (elsewhere / "plain").write_text("")
    code, _, err = run("init", "plain")
    assert code == 2 and "is a file" in err
