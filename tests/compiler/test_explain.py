"""`gracec explain`'s three forms show thresholds, conditions and requirements."""

from __future__ import annotations

import json
from pathlib import Path

from gracelang.compiler import analyze_file, analyze_source
from gracelang.compiler.explain import canonical_json, explain, ir_text

RULES = Path(__file__).parents[2] / "rules"


def test_tasks_grace_lists_the_hierarchy_of_each_situation() -> None:
    spec = analyze_file(RULES / "tasks.grace").raise_for_errors()
    handover = analyze_file(RULES / "handover.grace").raise_for_errors()
    text = explain(spec)
    assert '3  handover when task = "handover"' in text
    ranked = "stable > reachable and clear and arm_clear > handover"
    assert f'task "handover": {ranked}  (spec {handover.spec_hash[:12]})' in text
    assert "otherwise: stable > reachable and clear and arm_clear  (spec" in text
    ir = ir_text(spec)
    assert 'priority 3 when task = "use"' in ir and "by_handle := intention.region(" in ir
    data = json.loads(canonical_json(spec))
    assert [p["priority"] for p in data["priorities"]] == [1, 2, 3, 3]
    assert data["priorities"][2]["when"] == {"task": "handover"}
    first = data["situations"][0]
    assert first["spec_hash"] == handover.spec_hash and first["situations"][0]["task"] == "handover"
    assert data["situations"][-1]["otherwise"] is True


def test_thresholds_and_requirements_are_shown() -> None:
    text = (
        "criterion s = stability.net()\ncriterion c = collision.boxes() >= 0.9\n"
        'criterion h = intention.region(task = "handover")\n'
        'priority 1: s\npriority 2: c\nrequire h >= 0.98 when kind = "knife"\n'
    )
    spec = analyze_source(text).raise_for_errors()
    shown = explain(spec)
    assert "c  θ = 0.9  (met where its logit > 2.197)" in shown
    assert 'require h >= 0.98 when kind = "knife"' in shown
    assert 'kind "knife": s > c; requires h' in shown
    assert "(− 4 more for a grasp that fails a requirement)" in shown
    assert "require h := intention.region(" in ir_text(spec)
    assert ir_text(spec).splitlines()[-2].endswith('>= 0.98 when kind = "knife"')
    data = json.loads(canonical_json(spec))
    assert data["requirements"][0]["threshold"] == 0.98
    assert data["priorities"][1]["criteria"][0]["threshold"] == 0.9


def test_an_unconditional_file_without_thresholds_explains_as_before() -> None:
    spec = analyze_file(RULES / "handover.grace").raise_for_errors()
    text = explain(spec)
    assert "thresholds" not in text and "requirements" not in text and "situation" not in text
    assert "levels=3" in ir_text(spec) and "situations" not in json.loads(canonical_json(spec))
