"""The service's fixtures: the rules folder every front serves, and the Ray Serve deployment
of it (2 replicas on a local Ray instance), started for each test module that uses it and
stopped after it: its replicas hold every CPU of that instance, so the Ray tasks of a later
test (`gracec bench --ray local` reuses a running instance) would wait for them forever."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import pytest

RAY_REPLICAS = 2
RAY_CPUS = 2  # one per replica; Serve's controller and proxy take none


@pytest.fixture(scope="session")
def folders(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    """The rules folder (small.grace, shared.grace, link.grace pointing outside) and the
    folder outside it whose secret no answer may quote."""
    from tests.service.test_service import RULES, SECRET

    base = tmp_path_factory.mktemp("service")
    rules, outside = base / "rules", base / "outside"
    rules.mkdir()
    outside.mkdir()
    (rules / "small.grace").write_text(RULES)
    (rules / "shared.grace").write_text("criterion clear = collision.boxes()\n")
    (outside / "secret.grace").write_text(SECRET + "\n")
    (rules / "link.grace").symlink_to(outside / "secret.grace")
    return rules, outside


@pytest.fixture(scope="module")
def ray_url(folders: tuple[Path, Path]) -> Iterator[str]:
    """`gracec serve --ray local --workers 2`'s deployment of the rules folder."""
    pytest.importorskip("ray.serve", reason="Ray Serve: pip install 'gracelang[serve]'")
    from gracelang.service import Limits
    from gracelang.service.ray_serve import start

    deployed = start("local", folders[0], Limits(), RAY_REPLICAS, "127.0.0.1", 0, RAY_CPUS)
    yield deployed.url
    deployed.close()
