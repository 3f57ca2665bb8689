"""`require_module`: a missing library names the backend and the install command."""

from __future__ import annotations

import math

import pytest

from gracelang.errors import BackendUnavailableError, require_module


def test_an_installed_module_is_returned() -> None:
    assert require_module("math", "test.backend", "math") is math


def test_a_missing_module_names_the_backend_and_the_fix() -> None:
    with pytest.raises(BackendUnavailableError, match=r"test\.backend.*pip install no-such-pkg"):
        require_module("no_such_module_here", "test.backend", "no-such-pkg")
