"""Shared worlds: building one takes ~0.5 s, so tests reuse them (each trial resets it exactly)."""

from __future__ import annotations

import pytest

from gracelang.sim import build_world


@pytest.fixture(scope="session")
def worlds():
    cache = {}

    def get(name: str):
        if name not in cache:
            cache[name] = build_world(name, seed=0)
        return cache[name]

    yield get
    for world in cache.values():
        world.close()
