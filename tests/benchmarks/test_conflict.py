"""The cheap conflict measurement: shares of sampled grasps meeting criteria alone and in pairs."""

from __future__ import annotations

import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parents[2] / "benchmarks"))
from conflict import _phi, measure_conflict

RULES = """
criterion clear = collision.boxes(clearance = 2.5 mm)
criterion reach = execution.reach()
priority 1: clear and reach
"""


def test_shares_alone_and_together(tmp_path: Path) -> None:
    rules = tmp_path / "three.grace"
    rules.write_text(RULES)
    m = measure_conflict(rules, "bowl", samples=40, seed=0)
    assert m.target == "wooden_spoon" and 0 < m.samples <= 40
    assert set(m.p) == {"clear", "reach"} and all(0 <= v <= 1 for v in m.p.values())
    (pair,) = m.pairs
    assert (pair.a, pair.b) == ("clear", "reach")
    assert pair.p_both <= min(m.p["clear"], m.p["reach"]) + 1e-12
    assert math.isnan(pair.phi) or -1 <= pair.phi <= 1
    assert "P(clear and reach)" in m.line()


def test_phi_is_the_correlation_of_indicators() -> None:
    import torch

    x = torch.tensor([1.0, 1.0, 0.0, 0.0], dtype=torch.float64)
    assert abs(_phi(x, x) - 1.0) < 1e-12 and abs(_phi(x, 1 - x) + 1.0) < 1e-12
    assert math.isnan(_phi(x, torch.ones(4, dtype=torch.float64)))  # a constant: no correlation
