"""The report server: loopback only, the folder's files, no listings, a clear error otherwise."""

from __future__ import annotations

import threading
import urllib.error
import urllib.request
from pathlib import Path

import pytest

from gracelang.report import ReportError
from gracelang.report.serve import ReportServer, find_report


def test_find_report_names_the_folder_without_one(tmp_path: Path) -> None:
    with pytest.raises(ReportError, match=r"no report\.html"):
        find_report(tmp_path)
    (tmp_path / "report.html").write_text("<html></html>")
    assert find_report(tmp_path) == tmp_path / "report.html"


def test_serves_the_page_on_loopback_and_nothing_else(tmp_path: Path) -> None:
    run = tmp_path / "run"
    run.mkdir()
    (run / "report.html").write_text("<html>the report</html>")
    (tmp_path / "secret.txt").write_text("outside")
    server = ReportServer(run / "report.html")
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    try:
        assert server.url.startswith("http://127.0.0.1:")
        with urllib.request.urlopen(server.url, timeout=5) as reply:
            assert reply.status == 200 and b"the report" in reply.read()
        base = server.url.rsplit("/", 1)[0]
        for path in ("/", "/../secret.txt"):
            with pytest.raises(urllib.error.HTTPError) as e:
                urllib.request.urlopen(base + path, timeout=5)
            assert e.value.code == 404
    finally:
        server.shutdown()
        server.server_close()
