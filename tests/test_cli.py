"""`gracec` through `main(argv)`: exit codes, what is printed, and the help that teaches."""

from __future__ import annotations

import io
import json
import os
import threading
import urllib.request
from pathlib import Path

import pytest

from gracelang.cli import main

ROOT = Path(__file__).parents[1]
RULES = sorted(str(p) for p in (ROOT / "rules").glob("*.grace"))
FIXTURES = ROOT / "tests" / "lang" / "fixtures"


def run(*argv: str) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    code = main(list(argv), stdout=out, stderr=err)
    return code, out.getvalue(), err.getvalue()


def test_check_shipped_rules_exit_zero() -> None:
    code, out, err = run("check", *RULES)
    assert code == 0, err
    assert out.count(": ok (") == len(RULES)


def test_check_reports_every_file_and_exits_one() -> None:
    bad = str(FIXTURES / "unknown_parameter__invalid.grace")
    code, out, err = run("check", RULES[0], bad)
    assert code == 1
    assert "ok (" in out
    assert "unknown parameter 'clearence'" in err and "2 errors" in err


def test_check_strict_turns_warnings_into_failure() -> None:
    warning = str(FIXTURES / "unused__warning.grace")
    assert run("check", warning)[0] == 0
    assert run("check", "--strict", warning)[0] == 1


def test_check_missing_file_is_a_diagnostic() -> None:
    code, _, err = run("check", "no/such.grace")
    assert code == 1 and "cannot find 'no/such.grace'" in err


def test_check_json_is_one_document_with_every_diagnostic() -> None:
    bad = str(FIXTURES / "unknown_parameter__invalid.grace")
    warning = str(FIXTURES / "unused__warning.grace")
    code, out, err = run("check", "--format", "json", RULES[0], bad, warning)
    assert code == 1 and err == ""
    doc = json.loads(out)
    assert [f["path"] for f in doc["files"]] == [RULES[0], bad, warning]
    assert [f["ok"] for f in doc["files"]] == [True, False, True]
    assert (doc["errors"], doc["warnings"]) == (2, 2)
    first = doc["files"][1]["diagnostics"][0]
    assert first == {
        "path": bad,
        "line": 1,
        "column": 35,
        "end_line": 1,
        "end_column": 44,
        "severity": "error",
        "code": "unknown-parameter",
        "message": "unknown parameter 'clearence' for 'collision.boxes'",
        "hint": first["hint"],
    }
    assert first["hint"].startswith("did you mean 'clearance'?")


def test_check_json_exit_codes_follow_text() -> None:
    warning = str(FIXTURES / "unused__warning.grace")
    code, out, _ = run("check", "--format", "json", *RULES)
    assert code == 0 and json.loads(out)["errors"] == 0
    code, out, _ = run("check", "--format", "json", "--strict", warning)
    assert code == 1 and json.loads(out)["files"][0]["ok"] is False
    code, out, _ = run("check", "--format", "json", "no/such.grace")
    assert code == 1 and json.loads(out)["files"][0]["diagnostics"][0]["code"] == "missing-file"


def test_check_json_names_the_used_file_a_diagnostic_is_in() -> None:
    code, out, _ = run("check", "--format", "json", str(FIXTURES / "cycle_a__invalid.grace"))
    (diagnostic,) = json.loads(out)["files"][0]["diagnostics"]
    assert code == 1 and diagnostic["path"] == str(FIXTURES / "cycle_b.grace")
    assert "→" in diagnostic["message"] and out.isascii()  # escaped: any stdout can print it


def test_check_rejects_an_unknown_format() -> None:
    assert run("check", "--format", "xml", RULES[0])[0] == 2


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="needs POSIX special files")
@pytest.mark.timeout(30)  # a read that blocks on the pipe fails here instead of hanging
def test_check_special_files_are_diagnostics_and_never_block(tmp_path: Path) -> None:
    fifo = tmp_path / "pipe.grace"
    os.mkfifo(fifo)
    big = tmp_path / "big.grace"
    big.write_bytes(b"#" * (1 << 20) + b"\n")
    for path, code in [
        ("/dev/zero", "not-a-file"),
        (str(tmp_path), "not-a-file"),
        (str(fifo), "not-a-file"),
        (str(big), "file-too-large"),
    ]:
        status, out, _ = run("check", "--format", "json", path)
        (diagnostic,) = json.loads(out)["files"][0]["diagnostics"]
        assert status == 1 and diagnostic["code"] == code, path


def test_explain_shows_levels_formula_and_si_parameters() -> None:
    code, out, _ = run("explain", str(ROOT / "rules/handover.grace"))
    assert code == 0
    assert "U(g) = 4·p(stable) + 2·p(reachable)·p(clear)·p(arm_clear) + 1·p(handover) − 8" in out
    assert "clearance = 0.0025 m" in out and "pregrasp = 0.05 m" in out


@pytest.mark.parametrize(
    "emit, needle",
    [("ir", "level 2 weight=2"), ("json", '"spec_hash"'), ("ast", "CriterionDecl @")],
)
def test_explain_emits_each_stage(emit: str, needle: str) -> None:
    code, out, _ = run("explain", str(ROOT / "rules/handover.grace"), "--emit", emit)
    assert code == 0 and needle in out


def test_backends_lists_and_details() -> None:
    code, out, _ = run("backends")
    assert code == 0 and "collision.boxes" in out and "execution.reach" in out
    code, out, _ = run("backends", "collision.boxes")
    assert code == 0 and "clearance" in out and "[m]" in out
    code, _, err = run("backends", "collision.boxs")
    assert code == 2 and "did you mean 'collision.boxes'" in err


def test_run_form_with_bad_rules_exits_one() -> None:
    code, _, err = run(str(FIXTURES / "syntax__invalid.grace"), "--scene", "shelf")
    assert code == 1 and "error:" in err


def test_usage_errors_exit_two() -> None:
    assert run()[0] == 2
    assert run("check")[0] == 2
    code, _, err = run(str(ROOT / "rules/handover.grace"))  # --scene is required
    assert code == 2 and "--scene" in err
    assert run("explain", "x.grace", "--emit", "bytecode")[0] == 2


def test_help_and_version(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["--help"]) == 0
    text = capsys.readouterr().out
    assert "gracec check rules/*.grace" in text and "exit codes" in text
    assert run("--version")[1].startswith("gracec ")


def test_intent_prints_json_with_evidence_and_refuses_to_guess() -> None:
    import json

    code, out, _ = run("intent", "hand over the scissors")
    reading = json.loads(out)
    assert code == 0 and reading["task"] == "handover" and reading["object"] == "scissors"
    assert reading["evidence"]
    code, out, _ = run("intent", "throw the ball")
    reading = json.loads(out)
    assert code == 0 and reading["task"] is None and reading["reason"]


def test_scene_describes_checks_and_renders(tmp_path: Path) -> None:
    png = tmp_path / "bowl.png"
    code, out, err = run("scene", "bowl", "--check", "--png", str(png))
    assert code == 0, err
    assert "scene bowl" in out and "simulation check with panda: ok" in out
    assert png.stat().st_size > 10_000


def test_scene_checks_with_the_robot_asked_for() -> None:
    code, out, err = run("scene", "bowl", "--check", "--robot", "ur5e_2f85")
    assert code == 0, err
    assert "simulation check with ur5e_2f85: ok" in out
    code, _, err = run("scene", "bowl", "--robot", "kuka")
    assert code == 2 and "kuka" in err


def test_scene_errors_name_the_file_and_key(tmp_path: Path) -> None:
    code, _, err = run("scene", "kitchen")
    assert code == 3 and "shelf" in err
    bad = tmp_path / "bad.toml"
    bad.write_text("[robot]\nbase = 3\n")
    code, _, err = run("scene", str(bad))
    assert code == 3 and str(bad) in err and "'scene'" in err


def test_bench_refuses_unknown_experiments_and_scenes(tmp_path: Path) -> None:
    assert run("bench", "speed")[0] == 2
    code, _, err = run("bench", "samples", "--scenes", "kitchen", "--out", str(tmp_path / "b"))
    assert code == 3 and "kitchen" in err


@pytest.mark.parametrize(
    ("flags", "message"),
    [
        (("--samples", "-5"), "parameter 'samples' of optimizer 'grace' is -5, outside its range"),
        (
            ("--method", "filter", "--steps", "3"),
            "unknown parameter 'steps' for optimizer 'filter'",
        ),
        (("--top", "0"), "parameter 'top' of optimizer 'grace' is 0, outside its range"),
    ],
)
def test_run_flags_are_checked_by_the_method_schema_before_any_work(
    flags: tuple[str, ...], message: str, tmp_path: Path
) -> None:
    """A bad flag is a usage error (exit 2) with the optimize block's message; nothing is run."""
    out_dir = tmp_path / "run"
    code, _, err = run(
        str(ROOT / "rules/sec.grace"), "--scene", "shelf", *flags, "--out", str(out_dir)
    )
    assert code == 2 and message in err, err
    assert not out_dir.exists()


def test_every_registered_command_has_help_that_teaches(capsys: pytest.CaptureFixture[str]) -> None:
    from gracelang.cli.registry import COMMANDS

    assert main(["--help"]) == 0
    listing = capsys.readouterr().out
    for name, command in COMMANDS.items():
        assert f"gracec {name}" in listing
        assert main([name, "--help"]) == 0
        text = " ".join(capsys.readouterr().out.split())
        assert " ".join(command.description.split()[:6]) in text


def test_output_into_a_closed_pipe_ends_quietly(tmp_path: Path) -> None:
    """`gracec check --format json ... | head -1` prints no traceback when head stops reading.

    The file has a few thousand problems, so the JSON is far larger than a pipe's buffer and
    the writer is still writing when the reader leaves."""
    import subprocess
    import sys

    many = tmp_path / "many.grace"
    many.write_text("".join(f"criterion c{i} = nope.x()\n" for i in range(3000)))
    command = [sys.executable, "-m", "gracelang.cli", "check", "--format", "json", str(many)]
    writer = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, cwd=ROOT)
    assert writer.stdout is not None and writer.stderr is not None
    writer.stdout.read(100)
    writer.stdout.close()  # the reader leaves
    err = writer.stderr.read().decode()
    assert writer.wait(timeout=60) == 141 and "Traceback" not in err, err


def test_view_serves_the_report_until_interrupted(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from gracelang.report.serve import ReportServer

    opened: list[str] = []
    monkeypatch.setattr("webbrowser.open", lambda url: opened.append(url) or True)
    monkeypatch.setenv("DISPLAY", ":0")

    def one_request_then_ctrl_c(server: ReportServer) -> None:
        server.timeout = 5
        fetch = threading.Thread(target=urllib.request.urlopen, args=(server.url,))
        fetch.start()
        server.handle_request()  # the page, served once
        fetch.join()
        raise KeyboardInterrupt

    monkeypatch.setattr(ReportServer, "serve_forever", one_request_then_ctrl_c)
    (tmp_path / "report.html").write_text("<html></html>")
    code, out, err = run("view", str(tmp_path), "--no-browser")
    assert code == 0, err
    assert "http://127.0.0.1:" in out and "stopped" in out and opened == []
    code, out, _ = run("view", str(tmp_path))
    assert code == 0 and opened == [out.split(" at ")[1].split()[0]]


def test_view_without_a_report_is_a_usage_error(tmp_path: Path) -> None:
    code, _, err = run("view", str(tmp_path))
    assert code == 2 and "no report.html" in err
    code, _, err = run("view", str(tmp_path), "--port", "70000")
    assert code == 2 and "--port" in err


def test_serve_defaults_to_the_project_s_rules_else_the_shipped_ones(tmp_path, monkeypatch):
    from gracelang import shipped_rules
    from gracelang.cli.serve import rules_dir

    monkeypatch.chdir(tmp_path)
    assert rules_dir(None) == str(shipped_rules.folder())
    (tmp_path / "rules").mkdir()
    assert rules_dir(None) == "rules"
    assert rules_dir("elsewhere") == "elsewhere"
