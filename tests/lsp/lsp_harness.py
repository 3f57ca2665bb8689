"""A real LSP session in-process: the server in a thread, pygls's client in another, two pipes.

The test thread sends requests and notifications through the client and waits on their futures;
every `publishDiagnostics` and every error the server reports (`window/showMessage` of type
Error, sent by pygls when a notification handler raises) is recorded.
"""

from __future__ import annotations

import asyncio
import os
import threading
from collections import defaultdict
from pathlib import Path

from lsprotocol import types
from pygls.io_ import StdinAsyncReader, StdoutWriter, run_async
from pygls.lsp.client import LanguageClient

from gracelang.lsp import build_server

TIMEOUT = 20.0  # [s] for one answer


class Session:
    """One server and one client talking over pipes."""

    def __init__(self, root: Path, encodings: list[str] | None = None) -> None:
        self.server = build_server()
        self.client = LanguageClient("grace-tests", "0")
        self.diagnostics: dict[str, list[types.PublishDiagnosticsParams]] = defaultdict(list)
        self.errors: list[str] = []
        self._published = threading.Condition()
        c2s_read, c2s_write = os.pipe()
        s2c_read, s2c_write = os.pipe()
        self._files = [
            os.fdopen(fd, mode)
            for fd, mode in (
                (c2s_read, "rb"),
                (c2s_write, "wb"),
                (s2c_read, "rb"),
                (s2c_write, "wb"),
            )
        ]
        self._register()
        self._server_thread = threading.Thread(
            target=self.server.start_io, args=(self._files[0], self._files[3]), daemon=True
        )
        self._stop = threading.Event()
        self._client_thread = threading.Thread(target=self._client_loop, daemon=True)
        self.client.protocol.set_writer(StdoutWriter(self._files[1]))
        self._server_thread.start()
        self._client_thread.start()
        general = types.GeneralClientCapabilities(position_encodings=encodings)
        self.initialize_result = self.client.initialize(
            types.InitializeParams(
                capabilities=types.ClientCapabilities(general=general),
                root_uri=root.as_uri(),
            )
        ).result(TIMEOUT)
        self.client.initialized(types.InitializedParams())

    def _register(self) -> None:
        @self.client.feature(types.TEXT_DOCUMENT_PUBLISH_DIAGNOSTICS)
        def published(params: types.PublishDiagnosticsParams) -> None:
            with self._published:
                self.diagnostics[params.uri].append(params)
                self._published.notify_all()

        @self.client.feature(types.WINDOW_SHOW_MESSAGE)
        def shown(params: types.ShowMessageParams) -> None:
            if params.type == types.MessageType.Error:
                self.errors.append(params.message)

        @self.client.feature(types.WINDOW_LOG_MESSAGE)
        def logged(params: types.LogMessageParams) -> None:
            pass

    def _client_loop(self) -> None:
        reader = StdinAsyncReader(self._files[2])
        asyncio.run(run_async(self._stop, reader, self.client.protocol))

    # -- documents --------------------------------------------------------------------------
    def open(self, uri: str, text: str, version: int = 1) -> types.PublishDiagnosticsParams:
        item = types.TextDocumentItem(uri=uri, language_id="grace", version=version, text=text)
        self.client.text_document_did_open(types.DidOpenTextDocumentParams(item))
        return self.wait_diagnostics(uri, version)

    def change(self, uri: str, text: str, version: int) -> types.PublishDiagnosticsParams:
        whole = types.TextDocumentContentChangeWholeDocument(text)
        document = types.VersionedTextDocumentIdentifier(version=version, uri=uri)
        self.client.text_document_did_change(
            types.DidChangeTextDocumentParams(text_document=document, content_changes=[whole])
        )
        return self.wait_diagnostics(uri, version)

    def wait_diagnostics(self, uri: str, version: int | None) -> types.PublishDiagnosticsParams:
        def arrived() -> bool:
            return any(p.version == version for p in self.diagnostics[uri]) or bool(self.errors)

        with self._published:
            if not self._published.wait_for(arrived, TIMEOUT):
                raise TimeoutError(f"no diagnostics for {uri} version {version}")
        if self.errors:
            raise AssertionError(f"server error: {self.errors}")
        return next(p for p in reversed(self.diagnostics[uri]) if p.version == version)

    def wait_published(self, uri: str, count: int) -> types.PublishDiagnosticsParams:
        """The latest diagnostics of `uri` once it has had `count` publications."""
        with self._published:
            if not self._published.wait_for(lambda: len(self.diagnostics[uri]) >= count, TIMEOUT):
                raise TimeoutError(f"{uri} was published {len(self.diagnostics[uri])} times")
        return self.diagnostics[uri][-1]

    # -- requests ---------------------------------------------------------------------------
    def hover(self, uri: str, line: int, character: int) -> types.Hover | None:
        params = types.HoverParams(
            types.TextDocumentIdentifier(uri), types.Position(line, character)
        )
        return self.client.text_document_hover(params).result(TIMEOUT)

    def completion(self, uri: str, line: int, character: int) -> list[types.CompletionItem]:
        params = types.CompletionParams(
            types.TextDocumentIdentifier(uri), types.Position(line, character)
        )
        answer = self.client.text_document_completion(params).result(TIMEOUT)
        if answer is None:
            return []
        return list(answer.items if isinstance(answer, types.CompletionList) else answer)

    def definition(self, uri: str, line: int, character: int) -> object:
        params = types.DefinitionParams(
            types.TextDocumentIdentifier(uri), types.Position(line, character)
        )
        return self.client.text_document_definition(params).result(TIMEOUT)

    def formatting(self, uri: str) -> list[types.TextEdit] | None:
        options = types.FormattingOptions(tab_size=4, insert_spaces=True)
        params = types.DocumentFormattingParams(types.TextDocumentIdentifier(uri), options)
        answer = self.client.text_document_formatting(params).result(TIMEOUT)
        return None if answer is None else list(answer)

    def close(self) -> None:
        self.client.shutdown(None).result(TIMEOUT)
        self.client.exit(None)
        self._server_thread.join(TIMEOUT)
        self._stop.set()
        self._files[3].close()  # ends the client's reader
        self._client_thread.join(TIMEOUT)
        for f in self._files:
            if not f.closed:
                f.close()


def position_of(text: str, needle: str, after: int = 0) -> tuple[int, int]:
    """The (line, character) of the first `needle` (plus `after` characters), ASCII text."""
    offset = text.index(needle) + after
    line = text.count("\n", 0, offset)
    return line, offset - (text.rfind("\n", 0, offset) + 1)
