"""The service's caps, deadlines and batches, on the in-process service."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from gracelang.criteria.execution import free_arm, warm_start
from gracelang.service import GraspService, LimitError, Limits
from gracelang.service.grasps import LEARNED
from gracelang.service.replies import respond
from gracelang.service.requests import RequestError, SceneSpec, parse_request
from tests.service.test_service import RULES, cloud


@pytest.fixture(scope="module")
def service(tmp_path_factory: pytest.TempPathFactory) -> GraspService:
    rules = tmp_path_factory.mktemp("limits")
    (rules / "small.grace").write_text(RULES)
    return GraspService(rules, Limits(samples=20, steps=5, deadline=60.0, batch=3))


def ask(service: GraspService, **body: object) -> dict:
    return service.answer({"rules": "small.grace", "context": {"cloud": cloud()}} | body)


@pytest.mark.parametrize(
    ("overrides", "cap"),
    [({"samples": 21}, "samples = 21 is over the service's cap of 20"), ({"steps": 6}, "steps")],
)
def test_a_request_above_a_cap_is_refused_naming_it(
    service: GraspService, overrides: dict, cap: str
) -> None:
    with pytest.raises(LimitError, match=cap) as e:
        ask(service, overrides=overrides)
    assert "--limits" in str(e.value)


def test_the_caps_apply_to_the_rules_files_own_block(service: GraspService) -> None:
    text = RULES.replace("samples = 8", "samples = 500")
    with pytest.raises(LimitError, match="samples = 500"):
        service.answer({"rules": {"text": text}, "context": {"cloud": cloud()}})


def test_over_a_cap_is_422_over_limit(service: GraspService) -> None:
    body = b'{"rules": "small.grace", "context": {"scene": "shelf"}, "deadline": 61}'
    status, answer = respond(service, body, 0.0)
    assert status == 422 and answer["error"]["kind"] == "over-limit"
    assert "deadline = 61 is over the service's cap of 60" in answer["error"]["message"]


def test_limits_parse_names_and_values() -> None:
    assert Limits.parse("samples=10, deadline=0.5") == Limits(samples=10, deadline=0.5)
    assert Limits.parse("") == Limits()
    for bad in ("sample=3", "steps", "steps=x", "pool=0"):
        with pytest.raises(ValueError, match=bad.split("=")[0]):
            Limits.parse(bad)


def test_an_ample_deadline_changes_no_grasp(service: GraspService) -> None:
    plain, timed = ask(service, seed=2), ask(service, seed=2, deadline=30)
    assert plain["grasps"] == timed["grasps"]
    assert timed["iterations"] == plain["iterations"] == 1 and not timed["deadline_cut"]


def test_a_deadline_too_short_for_the_first_scoring_is_422(service: GraspService) -> None:
    data = b'{"rules": "small.grace", "context": {"cloud": %s}, "deadline": 1e-6}'
    status, answer = respond(service, data % json.dumps(cloud()).encode(), 0.0)
    assert status == 422 and answer["error"]["kind"] == "deadline"
    assert "deadline of 0.000 s is too short" in answer["error"]["message"]


def test_a_batch_gets_one_result_per_cloud_in_order(service: GraspService) -> None:
    clouds = [cloud(1), cloud(2)]
    batch = service.answer({"rules": "small.grace", "context": {"clouds": clouds}, "seed": 0})
    singles = [ask(service, seed=0, context={"cloud": c}) for c in clouds]
    assert [r["grasps"] for r in batch["results"]] == [s["grasps"] for s in singles]
    assert batch["results"][0]["grasps"] != batch["results"][1]["grasps"]


def test_a_batch_above_its_cap_is_refused(service: GraspService) -> None:
    with pytest.raises(LimitError, match="batch = 3"):
        ask(service, context={"clouds": [cloud()] * 4})


def test_scene_targets_become_one_context_each(tmp_path: Path) -> None:
    request = parse_request(
        {"rules": {"text": ""}, "context": {"scene": "shelf", "targets": ["mug", "bowl"]}},
        tmp_path,
    )
    assert request.batch and request.contexts == (
        SceneSpec("shelf", "mug"),
        SceneSpec("shelf", "bowl"),
    )
    for context in ({"scene": "shelf", "targets": []}, {"cloud": {}, "targets": ["x"]}):
        with pytest.raises(RequestError, match="context"):
            parse_request({"rules": {"text": ""}, "context": context}, tmp_path)


def test_learned_cache_keys_are_the_criterias() -> None:
    """What the service clears between requests names the criteria's stores of solutions."""
    assert set(LEARNED) == {warm_start.CACHE_KEY, free_arm.STORE_KEY}
