"""Diagnostics through a real client: ranges, severities, codes and hints as `gracec check`."""

from __future__ import annotations

from pathlib import Path

from lsp_harness import Session, position_of
from lsprotocol import types

from gracelang.compiler.frontend import analyze_source

BROKEN = """\
criterion clear = collision.boxes(clearence = 2.5 mm)
criterion calm  = stability.net()
priority 1: clear and stabel
"""


def range_of(text: str, needle: str) -> types.Range:
    line, character = position_of(text, needle)
    return types.Range(
        types.Position(line, character), types.Position(line, character + len(needle))
    )


def test_initialize_advertises_the_features(session: Session) -> None:
    caps = session.initialize_result.capabilities
    assert caps.hover_provider and caps.definition_provider
    assert caps.completion_provider is not None
    assert {".", "=", ":"} <= set(caps.completion_provider.trigger_characters or ())
    sync = caps.text_document_sync
    assert getattr(sync, "change", sync) == types.TextDocumentSyncKind.Full


def test_errors_arrive_with_their_ranges_codes_and_hints(session: Session, workspace: Path) -> None:
    uri = (workspace / "broken.grace").as_uri()
    published = session.open(uri, BROKEN)
    by_code = {d.code: d for d in published.diagnostics}
    assert set(by_code) == {"unknown-parameter", "undeclared-criterion", "unused-criterion"}
    unknown = by_code["unknown-parameter"]
    assert unknown.range == range_of(BROKEN, "clearence")
    assert unknown.severity == types.DiagnosticSeverity.Error
    assert "clearance" in unknown.message  # the hint: did you mean 'clearance'?
    assert by_code["undeclared-criterion"].range == range_of(BROKEN, "stabel")
    assert by_code["unused-criterion"].severity == types.DiagnosticSeverity.Warning
    assert all(d.source == "gracec" for d in published.diagnostics)


def test_the_server_reports_what_the_front_end_reports(session: Session, workspace: Path) -> None:
    """Same checks as the CLI: one LSP diagnostic per front-end diagnostic, same codes."""
    path = workspace / "broken.grace"
    expected = analyze_source(BROKEN, str(path), workspace).diagnostics
    published = session.open(path.as_uri(), BROKEN)
    assert [d.code for d in published.diagnostics] == [d.code for d in expected]
    assert [d.message.split("\n")[0] for d in published.diagnostics] == [
        d.message for d in expected
    ]


def test_a_syntax_error_is_published_and_fixing_it_clears_it(
    session: Session, workspace: Path
) -> None:
    uri = (workspace / "typing.grace").as_uri()
    text = "criterion s = stability.net(\npriority 1: s\n"
    published = session.open(uri, text)
    assert [d.code for d in published.diagnostics] == ["syntax"]
    (span,) = [d.span for d in analyze_source(text, "typing.grace").diagnostics]
    start = published.diagnostics[0].range.start
    assert (start.line, start.character) == (span.line - 1, span.column - 1)
    fixed = session.change(uri, "criterion s = stability.net()\npriority 1: s\n", 2)
    assert list(fixed.diagnostics) == []


def test_use_resolves_next_to_the_document(session: Session, workspace: Path) -> None:
    """rules/use.grace says `use "common.grace"`: found only from the document's folder."""
    path = workspace / "use.grace"
    assert list(session.open(path.as_uri(), path.read_text(encoding="utf-8")).diagnostics) == []


def test_a_problem_in_a_used_file_shows_at_the_use(session: Session, workspace: Path) -> None:
    (workspace / "lib.grace").write_text("criterion s = stability.nett()\n", encoding="utf-8")
    text = 'use "lib.grace"\npriority 1: s\n'
    published = session.open((workspace / "main.grace").as_uri(), text)
    (diagnostic,) = published.diagnostics
    assert diagnostic.code == "unknown-backend"
    assert diagnostic.range == range_of(text, '"lib.grace"')
    (related,) = diagnostic.related_information or []
    assert related.location.uri == (workspace / "lib.grace").as_uri()
    assert related.location.range == range_of("criterion s = stability.nett()\n", "stability.nett")


def test_closing_clears_the_diagnostics(session: Session, workspace: Path) -> None:
    uri = (workspace / "broken.grace").as_uri()
    session.open(uri, BROKEN)
    identifier = types.TextDocumentIdentifier(uri)
    session.client.text_document_did_close(types.DidCloseTextDocumentParams(identifier))
    cleared = session.wait_diagnostics(uri, None)
    assert list(cleared.diagnostics) == []


def test_saving_a_used_file_checks_the_files_that_use_it_again(
    session: Session, workspace: Path
) -> None:
    lib = workspace / "lib.grace"
    lib.write_text("criterion s = stability.net()\n", encoding="utf-8")
    main = (workspace / "main.grace").as_uri()
    assert list(session.open(main, 'use "lib.grace"\npriority 1: s\n', version=1).diagnostics) == []
    broken = "criterion s = stability.nett()\n"
    session.open(lib.as_uri(), broken, version=1)
    lib.write_text(broken, encoding="utf-8")
    saved = types.TextDocumentIdentifier(lib.as_uri())
    session.client.text_document_did_save(types.DidSaveTextDocumentParams(saved))
    rechecked = session.wait_published(main, 2)  # opened, then checked again
    assert [d.code for d in rechecked.diagnostics] == ["unknown-backend"]


def test_a_lone_surrogate_in_a_use_path_is_reported_not_crashed_on(
    session: Session, workspace: Path
) -> None:
    """JSON may carry a lone surrogate ("\\udecb") that no file name can hold (a case
    benchmarks/fuzz_lsp.py finds): it is a bad path like any other."""
    uri = (workspace / "surrogate.grace").as_uri()
    text = 'use "x\udecb.grace"\ncriterion a = stability.net()\npriority 1: a\n'
    published = session.open(uri, text)
    assert [d.code for d in published.diagnostics] == ["bad-path"]
