"""The language server: pygls wiring of the features, one module each.

Full document sync (every change carries the whole text, as the files are small), so the text the
server checks is always the client's, whatever its line breaks. Positions are converted in the
encoding negotiated at `initialize`.
"""

from __future__ import annotations

from lsprotocol import types
from pygls.lsp.server import LanguageServer

from gracelang import __version__
from gracelang.lsp.completion import TRIGGERS, completion
from gracelang.lsp.definition import definition
from gracelang.lsp.diagnostics import lsp_diagnostics
from gracelang.lsp.documents import Documents
from gracelang.lsp.formatting import formatter_available, formatting
from gracelang.lsp.hover import hover


class GraceServer(LanguageServer):
    def __init__(self) -> None:
        super().__init__(
            "gracec-lsp", __version__, text_document_sync_kind=types.TextDocumentSyncKind.Full
        )
        self.documents = Documents()

    def check(self, uri: str, text: str, version: int | None) -> None:
        """Check the text and publish its diagnostics."""
        snapshot = self.documents.update(uri, text, version)
        self.text_document_publish_diagnostics(
            types.PublishDiagnosticsParams(uri, lsp_diagnostics(snapshot), version)
        )


def build_server() -> GraceServer:
    """A server with every feature registered (a new one per call, so tests get their own)."""
    server = GraceServer()

    @server.feature(types.INITIALIZED)
    def initialized(ls: GraceServer, params: types.InitializedParams) -> None:
        encoding = ls.server_capabilities.position_encoding
        ls.documents.encoding = encoding or types.PositionEncodingKind.Utf16

    @server.feature(types.TEXT_DOCUMENT_DID_OPEN)
    def did_open(ls: GraceServer, params: types.DidOpenTextDocumentParams) -> None:
        doc = params.text_document
        ls.check(doc.uri, doc.text, doc.version)

    @server.feature(types.TEXT_DOCUMENT_DID_CHANGE)
    def did_change(ls: GraceServer, params: types.DidChangeTextDocumentParams) -> None:
        doc = ls.workspace.get_text_document(params.text_document.uri)
        ls.check(doc.uri, doc.source, params.text_document.version)

    @server.feature(types.TEXT_DOCUMENT_DID_SAVE)
    def did_save(ls: GraceServer, params: types.DidSaveTextDocumentParams) -> None:
        """Check the saved file, and the other open ones again: they may `use` it."""
        saved = params.text_document.uri
        for uri in [saved, *(u for u in ls.documents.open if u != saved)]:
            doc = ls.workspace.get_text_document(uri)
            ls.check(uri, doc.source, doc.version)

    @server.feature(types.TEXT_DOCUMENT_DID_CLOSE)
    def did_close(ls: GraceServer, params: types.DidCloseTextDocumentParams) -> None:
        ls.documents.close(params.text_document.uri)
        ls.text_document_publish_diagnostics(
            types.PublishDiagnosticsParams(params.text_document.uri, [])
        )

    @server.feature(types.TEXT_DOCUMENT_HOVER)
    def on_hover(ls: GraceServer, params: types.HoverParams) -> types.Hover | None:
        return hover(ls.documents, params.text_document.uri, params.position)

    @server.feature(types.TEXT_DOCUMENT_COMPLETION, types.CompletionOptions(TRIGGERS))
    def on_completion(
        ls: GraceServer, params: types.CompletionParams
    ) -> types.CompletionList | None:
        return completion(ls.documents, params.text_document.uri, params.position)

    @server.feature(types.TEXT_DOCUMENT_DEFINITION)
    def on_definition(ls: GraceServer, params: types.DefinitionParams) -> types.Location | None:
        return definition(ls.documents, params.text_document.uri, params.position)

    if formatter_available():

        @server.feature(types.TEXT_DOCUMENT_FORMATTING)
        def on_formatting(
            ls: GraceServer, params: types.DocumentFormattingParams
        ) -> list[types.TextEdit] | None:
            return formatting(ls.documents, params.text_document.uri)

    return server
