"""GRaCE's best grasps lie on the part the task asks for, unless a higher rule forbids it.

On `diner`, `use` puts the spatula and the pan in the hand by the handle, and `handover` holds
the pan by its body and both forks by the head (held off the table by the handle, so the
sampler's pinch can close across it). On `diner_free` (`diner_blocked` without its cans and
cartons) the fork is held by the head and the scissors by the blades. On `diner_blocked` the
fork's head and the scissors' blades are hemmed in by cans and cartons: intention is the lowest
priority, so the best grasps give up the head or blades and hold the handle, still reachable
and clear (the paper's Fig. 8).

Two variants of the rules: `holds` (rules/*_holds.grace, no stability criterion; `holds`
requires the fingers to close on the object) and `stable` (rules/use.grace, handover.grace with
`stability.net`), skipped if the stability backend is unavailable. One case runs by default;
the rest are `slow`.
"""

from __future__ import annotations

from pathlib import Path

import pytest
import torch

import gracelang
from gracelang.criteria.intention import grasped_part
from gracelang.errors import BackendUnavailableError

RULES = Path(__file__).resolve().parents[3] / "rules"
VARIANTS = {"holds": "{task}_holds.grace", "stable": "{task}.grace"}
TOP = 5
SMALL = {"samples": 30, "steps": 4, "perturbations": 4, "inner_steps": 1}


@pytest.fixture(autouse=True)
def one_torch_thread():
    """Batched IK is many times faster on one thread when the machine is shared."""
    threads = torch.get_num_threads()
    torch.set_num_threads(1)
    yield
    torch.set_num_threads(threads)


def optimized(scene: str, target: str, task: str, variant: str, settings: dict):
    """(context, result) of GRaCE-OPT with seed 0; skips without the stability backend."""
    from gracelang import sim

    hierarchy = gracelang.compile_file(RULES / VARIANTS[variant].format(task=task))
    with sim.build_world(scene, seed=0) as world:
        context = sim.perceive(world, seed=0, target=target).context(target, task=task)
        try:
            return context, gracelang.optimize(hierarchy, context, seed=0, **settings)
        except BackendUnavailableError as e:
            pytest.skip(f"{variant}: {e}")


def best_grasps(scene: str, target: str, task: str, variant: str, settings: dict, top: int = TOP):
    """(parts, levels, probabilities) of the `top` best grasps, seed 0."""
    context, result = optimized(scene, target, task, variant, settings)
    probabilities = {k: v[:top] for k, v in result.probabilities.items()}
    parts = grasped_part(result.grasps[:top], context.object)
    return parts, result.level_satisfied[:top], probabilities


def assert_feasible(levels, probabilities) -> None:
    """Every rule above intention holds: `holds` (or `stable`), then reachable and clear."""
    assert (levels >= 2).all(), levels
    assert (probabilities["reachable"] > 0.5).all()
    assert (probabilities["clear"] > 0.5).all()


@pytest.mark.parametrize("variant", list(VARIANTS))
def test_blocked_fork_handover_falls_back_to_the_handle(variant: str) -> None:
    """The fast default case: the head is hemmed in, so the best grasp holds the handle (Fig. 8).

    The sampler does propose grasps on the head, and they score well on `handover`, but every
    one of them collides or cannot be reached, so it ranks below the feasible handle grasp; no
    grasp the optimizer returns on the head keeps the higher rules either.
    """
    context, result = optimized("diner_blocked", "fork", "handover", variant, SMALL)
    p, levels = result.probabilities, result.level_satisfied
    assert grasped_part(result.grasps[:1], context.object)[0] == "handle"
    assert_feasible(levels[:1], {k: v[:1] for k, v in p.items()})
    assert p["handover"][0] < 0.5  # the function is given up, not the feasibility
    samples = result.initial_grasps  # what GRaCE-OPT started from: its pool
    assert samples is not None
    on_head = torch.tensor([part == "head" for part in grasped_part(samples, context.object)])
    initial = result.initial
    assert on_head.any()  # the head was tried...
    assert (initial.level_satisfied[on_head] < 2).all()  # ...and each such grasp breaks a rule
    assert (initial.probabilities["handover"][on_head] > 0.5).all()
    final_on_head = torch.tensor(
        [part == "head" for part in grasped_part(result.grasps, context.object)]
    )
    assert (torch.as_tensor(levels)[final_on_head] < 2).all()


@pytest.mark.slow
@pytest.mark.parametrize("variant", list(VARIANTS))
@pytest.mark.parametrize(
    ("scene", "target", "task", "expect"),
    [
        ("diner", "spatula", "use", "handle"),
        ("diner", "pan", "use", "handle"),
        ("diner", "pan", "handover", "body"),
    ],
)
def test_best_grasps_lie_on_the_part(
    scene: str, target: str, task: str, expect: str, variant: str
) -> None:
    """The best grasp satisfies every rule on the part; so does each top grasp that does."""
    parts, levels, p = best_grasps(scene, target, task, variant, SMALL)
    assert parts[0] == expect and levels[0] == 3
    assert all(part == expect for part, level in zip(parts, levels, strict=True) if level == 3)
    assert_feasible(levels, p)


@pytest.mark.slow
@pytest.mark.parametrize(
    ("scene", "target", "expect"),
    [
        ("diner", "fork_1", "head"),
        ("diner", "fork_2", "head"),
        ("diner_free", "fork", "head"),
        ("diner_free", "scissors", "blade"),
    ],
)
def test_free_handover_holds_the_head_or_blades(scene: str, target: str, expect: str) -> None:
    """Free of obstacles, the head or blades are reachable and clear: all top grasps hold them."""
    parts, levels, p = best_grasps(scene, target, "handover", "holds", SMALL)
    assert parts == [expect] * TOP
    assert (levels == 3).all(), levels
    assert_feasible(levels, p)


@pytest.mark.slow
def test_blocked_scissors_handover_falls_back_to_the_handle() -> None:
    parts, levels, p = best_grasps("diner_blocked", "scissors", "handover", "holds", SMALL)
    assert parts == ["handle"] * TOP
    assert_feasible(levels, p)
    assert (p["handover"] < 0.5).all()  # the function is given up, not the feasibility
