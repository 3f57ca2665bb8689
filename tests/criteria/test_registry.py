"""The criteria registry: lookup, suggestions, polite degradation, entry points."""

from __future__ import annotations

import pytest

import gracelang.criteria.registry as registry_module
from gracelang.compiler import analyze_source
from gracelang.criteria.base import Criterion
from gracelang.criteria.registry import REGISTRY, Registry
from gracelang.errors import BackendError, BackendUnavailableError, UnknownBackendError


def test_builtin_families_register_the_documented_names() -> None:
    assert {
        "stability.net",
        "stability.antipodal",
        "execution.reach",
        "collision.boxes",
        "collision.coal",
        "intention.region",
    } <= set(REGISTRY.names())


def test_unknown_name_lists_what_exists_and_suggests() -> None:
    with pytest.raises(UnknownBackendError) as info:
        REGISTRY.get("colision.boxes")
    assert info.value.suggestion == "collision.boxes"
    assert "execution.reach" in info.value.available


def test_missing_dependency_is_reported_not_raised(monkeypatch: pytest.MonkeyPatch) -> None:
    real_find_spec = registry_module.importlib.util.find_spec

    def fake_find_spec(name: str) -> object:
        return None if name == "pinocchio" else real_find_spec(name)

    monkeypatch.setattr(registry_module.importlib.util, "find_spec", fake_find_spec)
    registry = Registry()
    reason = registry.unavailable_reason("execution.reach")
    assert reason is not None and "pinocchio" in reason and "pip install pin" in reason
    with pytest.raises(BackendUnavailableError):
        registry.get("execution.reach")
    analysis = analyze_source("criterion r = execution.reach()\npriority 1: r\n", registry=registry)
    assert [d.code for d in analysis.diagnostics] == ["unavailable-backend"]


def test_entry_point_plugins_register_and_broken_ones_are_recorded(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    registry = Registry()

    class Good:
        name, value = "good", "plugin:Good"

        def load(self) -> None:
            @registry.register("plugin.good")
            class PluginCriterion(Criterion):
                """A third-party criterion."""

                def logits(self, T_world_grasp, context):  # type: ignore[no-untyped-def]
                    return T_world_grasp[:, 0, 3]

    class Broken:
        name, value = "broken", "plugin:missing"

        def load(self) -> None:
            raise ModuleNotFoundError("No module named 'plugin'")

    monkeypatch.setattr(registry_module, "entry_points", lambda _group: [Good(), Broken()])
    assert "plugin.good" in registry.names()
    assert "failed to load" in (registry.unavailable_reason("broken") or "")


def test_register_rejects_undotted_and_conflicting_names() -> None:
    registry = Registry()
    with pytest.raises(ValueError, match="dotted"):
        registry.register("flat")(type("C", (Criterion,), {"logits": lambda s, t, c: t}))
    registry.register("a.b")(type("C1", (Criterion,), {"logits": lambda s, t, c: t}))
    with pytest.raises(ValueError, match="already registered"):
        registry.register("a.b")(type("C2", (Criterion,), {"logits": lambda s, t, c: t}))


def test_criterion_checks_its_own_arguments(test_registry: Registry) -> None:
    with pytest.raises(BackendError, match="unknown parameters"):
        test_registry.create("test.upright", tilt=1.0)
    created = test_registry.create("test.height", height=0.2)
    assert created.settings == {"height": 0.2, "sharpness": 10.0}
