"""Formatting through the client (once `gracelang.lang.formatter` exists), `gracec lsp` over real
stdio, and the server's imports: no numerical stack."""

from __future__ import annotations

import importlib.machinery
import importlib.util
import json
import re
import subprocess
import sys
import types
from pathlib import Path

import pytest
from lsp_harness import Session

from gracelang.errors import GraceSyntaxError
from gracelang.lang.parser import parse

ROOT = Path(__file__).parents[2]
HEAVY = ("torch", "pinocchio", "pybullet", "numba", "coal", "scipy")


def test_formatting_edits_the_document_into_the_formatters_layout(
    session: Session, workspace: Path
) -> None:
    formatter = pytest.importorskip("gracelang.lang.formatter")
    text = "criterion   a=stability.net( )\npriority 1:a\n"
    uri = (workspace / "loose.grace").as_uri()
    session.open(uri, text)
    edits = session.formatting(uri)
    expected = formatter.format_source(text, str(workspace / "loose.grace"))
    assert expected != text
    assert edits is not None and len(edits) == 1 and edits[0].new_text == expected
    assert edits[0].range.start.line == 0 and edits[0].range.start.character == 0
    session.change(uri, expected, 2)
    assert session.formatting(uri) == []  # already formatted


def test_formatting_a_file_that_does_not_parse_gives_no_edits(
    session: Session, workspace: Path
) -> None:
    pytest.importorskip("gracelang.lang.formatter")
    uri = (workspace / "broken.grace").as_uri()
    session.open(uri, "criterion a = stability.net(\n")
    assert session.formatting(uri) == []


def test_the_handler_calls_format_source_and_keeps_unparsable_text(
    workspace: Path, monkeypatch: pytest.MonkeyPatch, request: pytest.FixtureRequest
) -> None:
    """Until the formatter lands, a stand-in with its signature (the server runs in this
    process): it strips trailing spaces, and raises `GraceSyntaxError` on what does not parse."""
    module = types.ModuleType("gracelang.lang.formatter")
    module.__spec__ = importlib.machinery.ModuleSpec(module.__name__, None)
    calls: list[tuple[str, str]] = []

    def format_source(text: str, path: str = "<string>") -> str:
        calls.append((text, path))
        parsed, problems = parse(text, path)
        if parsed is None:
            raise GraceSyntaxError(problems, {path: text})
        return "".join(line.rstrip() + "\n" for line in text.splitlines())

    module.format_source = format_source  # type: ignore[attr-defined]
    monkeypatch.setitem(sys.modules, "gracelang.lang.formatter", module)
    session = Session(workspace)  # started after the formatter is there: it offers formatting
    request.addfinalizer(session.close)
    path = workspace / "spaces.grace"
    text = "criterion a = stability.net()   \npriority 1: a"
    session.open(path.as_uri(), text)
    (edit,) = session.formatting(path.as_uri()) or []
    assert edit.new_text == "criterion a = stability.net()\npriority 1: a\n"
    assert (edit.range.start.line, edit.range.start.character) == (0, 0)
    assert (edit.range.end.line, edit.range.end.character) == (1, len("priority 1: a"))
    assert calls == [(text, str(path))]
    session.change(path.as_uri(), "criterion a = (", 2)
    assert session.formatting(path.as_uri()) == []


SCRIPT = """
import sys
from lsprotocol import types
from gracelang.lsp import build_server
from gracelang.lsp.completion import completion
from gracelang.lsp.hover import hover
from gracelang.lsp.definition import definition
server = build_server()
docs = server.documents
for path in sorted(__import__("pathlib").Path(sys.argv[1]).glob("*.grace")):
    uri = path.as_uri()
    snapshot = docs.update(uri, path.read_text(encoding="utf-8"))
    for line in range(len(snapshot.text.splitlines())):
        for character in (0, 12, 20, 40):
            at = types.Position(line, character)
            hover(docs, uri, at), completion(docs, uri, at), definition(docs, uri, at)
print(" ".join(sorted(m for m in sys.modules if m.split(".")[0] in sys.argv[2:])))
"""


@pytest.fixture(scope="module")
def loaded() -> set[str]:
    """The heavy modules loaded after checking, hovering and completing every shipped file."""
    done = subprocess.run(
        [sys.executable, "-c", SCRIPT, str(ROOT / "rules"), *HEAVY, "numpy"],
        capture_output=True,
        text=True,
        timeout=60,
        cwd=ROOT,
        check=True,
    )
    return set(done.stdout.split())


def test_the_server_loads_no_numerical_stack(loaded: set[str]) -> None:
    assert not loaded & set(HEAVY), loaded


def test_the_server_loads_no_numpy(loaded: set[str]) -> None:
    assert "numpy" not in loaded


def frame(message: dict) -> bytes:
    body = json.dumps(message).encode()
    return b"Content-Length: %d\r\n\r\n" % len(body) + body


def unframe(data: bytes) -> list[dict]:
    """The JSON bodies of a stream of `Content-Length` framed messages."""
    messages = []
    while data:
        header, _, rest = data.partition(b"\r\n\r\n")
        length = int(re.search(rb"Content-Length: (\d+)", header)[1])  # type: ignore[index]
        messages.append(json.loads(rest[:length]))
        data = rest[length:]
    return messages


def test_gracec_lsp_answers_over_stdio() -> None:
    """The real command: initialize, then shutdown and exit; it answers and exits 0."""
    messages = [
        {"jsonrpc": "2.0", "id": 1, "method": "initialize", "params": {"capabilities": {}}},
        {"jsonrpc": "2.0", "method": "initialized", "params": {}},
        {"jsonrpc": "2.0", "id": 2, "method": "shutdown"},
        {"jsonrpc": "2.0", "method": "exit"},
    ]
    done = subprocess.run(
        [sys.executable, "-m", "gracelang.cli", "lsp", "--stdio"],
        input=b"".join(frame(m) for m in messages),
        capture_output=True,
        timeout=60,
        cwd=ROOT,
    )
    assert done.returncode == 0, done.stderr.decode()
    answers = {m["id"]: m for m in unframe(done.stdout) if "id" in m}
    assert answers[1]["result"]["serverInfo"]["name"] == "gracec-lsp"
    assert "hoverProvider" in answers[1]["result"]["capabilities"]
    assert "error" not in answers[2]


def test_without_a_formatter_formatting_is_not_offered(session: Session) -> None:
    if importlib.util.find_spec("gracelang.lang.formatter") is not None:
        pytest.skip("the formatter is installed")
    assert not session.initialize_result.capabilities.document_formatting_provider
