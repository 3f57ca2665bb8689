"""The laws of the utility (docs/language.md, "Meaning"), as property tests over random hierarchies.

- rank preservation: with the levels above i equal, a grasp whose level i holds (P_i = 1) beats
  one whose level i fails (P_i = 0), whatever happens below;
- monotonicity: U never decreases when any one probability increases;
- range: U in [-2^N, -1], and exactly -1 / -2^N at all-ones / all-zeros;
- bound: L <= log(U + 2^N) for both weightings;
- thresholds: they decide which levels hold, never U or L; raising a threshold acts on its own
  level only and reorders no two grasps; a grasp better on every criterion is never ranked
  below another;
- requirements: U kept where they are met, 2^N below every meeting grasp where not.
"""

from __future__ import annotations

import math

import torch
from hypothesis import given, settings
from hypothesis import strategies as st

from gracelang.compiler import utility as maths
from gracelang.compiler.evaluation import Evaluation
from gracelang.lang.checks import MAX_LEVELS

settings.register_profile("utility", max_examples=150, deadline=None)
settings.load_profile("utility")


@st.composite
def hierarchy(draw: st.DrawFn, max_levels: int = 16) -> tuple[torch.Tensor, int]:
    """A level assignment (C,) covering 1..N levels with 1-3 criteria each."""
    n = draw(st.integers(1, max_levels))
    sizes = draw(st.lists(st.integers(1, 3), min_size=n, max_size=n))
    level_of = torch.tensor([lv for lv, size in enumerate(sizes) for _ in range(size)])
    return level_of, n


probability = st.one_of(st.sampled_from([0.0, 1.0]), st.floats(0.0, 1.0))


def logit(p: torch.Tensor) -> torch.Tensor:
    return torch.logit(p.to(torch.float64))  # exact 0 and 1 become -inf and +inf


def utility_of(probs: list[float], level_of: torch.Tensor, n: int) -> float:
    return maths.utility(logit(torch.tensor([probs])), level_of, n).item()


@given(hierarchy(), st.data())
def test_rank_preservation(h: tuple[torch.Tensor, int], data: st.DataObject) -> None:
    level_of, n = h
    c = len(level_of)
    level = data.draw(st.integers(0, n - 1))
    above = data.draw(st.lists(probability, min_size=c, max_size=c))
    winner = data.draw(st.lists(probability, min_size=c, max_size=c))
    loser = data.draw(st.lists(probability, min_size=c, max_size=c))
    for k in range(c):
        if level_of[k] < level:
            winner[k] = loser[k] = above[k]
        elif level_of[k] == level:
            winner[k] = 1.0
    first = next(k for k in range(c) if level_of[k] == level)
    loser[first] = 0.0
    assert utility_of(winner, level_of, n) > utility_of(loser, level_of, n)


@given(hierarchy(), st.data())
def test_monotone_in_every_probability(h: tuple[torch.Tensor, int], data: st.DataObject) -> None:
    level_of, n = h
    c = len(level_of)
    probs = data.draw(st.lists(probability, min_size=c, max_size=c))
    k = data.draw(st.integers(0, c - 1))
    higher = list(probs)
    higher[k] = data.draw(st.floats(probs[k], 1.0))
    assert utility_of(higher, level_of, n) >= utility_of(probs, level_of, n)


@given(hierarchy(), st.data())
def test_range_and_finiteness(h: tuple[torch.Tensor, int], data: st.DataObject) -> None:
    level_of, n = h
    c = len(level_of)
    probs = torch.tensor(
        data.draw(st.lists(st.lists(probability, min_size=c, max_size=c), min_size=1, max_size=5))
    )
    u = maths.utility(logit(probs), level_of, n)
    assert torch.isfinite(u).all()
    assert ((u >= -(2.0**n)) & (u <= -1.0)).all()
    extremes = torch.stack([torch.ones(c), torch.zeros(c)])
    assert maths.utility(logit(extremes), level_of, n).tolist() == [-1.0, -(2.0**n)]


@given(hierarchy(), st.data(), st.sampled_from(["uniform", "rank"]))
def test_lower_bound_below_log_utility(
    h: tuple[torch.Tensor, int], data: st.DataObject, weighting: str
) -> None:
    level_of, n = h
    c = len(level_of)
    logits = torch.tensor(
        [data.draw(st.lists(st.floats(-30, 30), min_size=c, max_size=c))], dtype=torch.float64
    )
    bound = maths.lower_bound(logits, level_of, n, weighting)
    # log(U + 2^N) = log sum_i w_i P_i, computed without the cancellation of U + 2^N
    log_levels = maths.level_log_probs(logits, level_of, n)
    log_u = torch.logsumexp(log_levels + torch.log(maths.level_weights(n)), dim=-1)
    assert (bound <= log_u + 1e-9).all()


def test_lower_bound_matches_formula() -> None:
    level_of, n = torch.tensor([0, 1, 1, 2]), 3
    logits = torch.tensor([[0.3, -1.2, 2.0, 5.0]], dtype=torch.float64)
    log_p = torch.nn.functional.logsigmoid(logits).sum().item()
    expected = math.log(3) + (2 + 1 + 0) * math.log(2) / 3 + log_p / 3
    assert math.isclose(maths.lower_bound(logits, level_of, n).item(), expected, rel_tol=1e-12)


def test_deepest_allowed_hierarchy_is_still_exact() -> None:
    """At MAX_LEVELS, failing only the last level is still told apart from failing none."""
    n = MAX_LEVELS
    level_of = torch.arange(n)
    all_hold = torch.full((1, n), math.inf, dtype=torch.float64)
    last_fails = all_hold.clone()
    last_fails[0, -1] = -math.inf
    u = maths.utility(torch.cat([all_hold, last_fails]), level_of, n)
    assert u.tolist() == [-1.0, -2.0]


def test_gradients_are_finite_at_saturated_probabilities() -> None:
    level_of, n = torch.tensor([0, 1]), 2
    logits = torch.tensor(
        [[1000.0, -1000.0], [math.inf, -math.inf]], dtype=torch.float64, requires_grad=True
    )
    (
        maths.utility(logits, level_of, n).sum() + maths.lower_bound(logits, level_of, n).sum()
    ).backward()
    assert torch.isfinite(logits.grad).all()
    assert logits.grad[0, 1] > 0.3  # L still pulls a steep, failing criterion up


def test_steep_logits_keep_lower_bound_gradient() -> None:
    """logsigmoid keeps a gradient where log(sigmoid(x)) would be log(0) = -inf."""
    x = torch.tensor([[-800.0]], dtype=torch.float64, requires_grad=True)
    maths.lower_bound(x, torch.tensor([0]), 1).sum().backward()
    assert x.grad.item() == 1.0


def test_satisfied_levels_and_hard_rank() -> None:
    level_probs = torch.tensor(
        [[0.9, 0.9, 0.9], [0.9, 0.1, 0.9], [0.1, 0.9, 0.9]], dtype=torch.float64
    )
    assert maths.satisfied_levels(level_probs).tolist() == [3, 1, 0]
    assert maths.hard_rank(level_probs).tolist() == [1.0, 3.0, 5.0]


# Thresholds and requirements (docs/language.md, "Thresholds", "Requirements"): a threshold
# decides which levels hold (p' = σ(logit p − logit θ) > 1/2) and acts on its own level only.

thresholds = st.floats(0.01, 0.99)


def evaluation(
    logits: torch.Tensor, level_of: torch.Tensor, n: int, theta: list[float], requirements: int = 0
) -> Evaluation:
    c = len(level_of)
    return Evaluation(
        tuple(f"c{k}" for k in range(c)),
        logits,
        tuple(level_of.tolist()),
        n,
        thresholds=tuple(theta),
        requirements=tuple(f"r{k}" for k in range(requirements)),
    )


@given(hierarchy(), st.data())
def test_rank_preservation_on_thresholded_probabilities(
    h: tuple[torch.Tensor, int], data: st.DataObject
) -> None:
    """Holding a level (p' ~ 1 on each of its criteria) beats failing it (p' ~ 0 on one),
    whatever the thresholds and the levels below."""
    level_of, n = h
    c = len(level_of)
    theta = data.draw(st.lists(thresholds, min_size=c, max_size=c))
    shift = torch.tensor([math.log(t / (1 - t)) for t in theta], dtype=torch.float64)
    level = data.draw(st.integers(0, n - 1))
    margins = st.lists(st.floats(-30, 30), min_size=c, max_size=c)
    above, winner, loser = (data.draw(margins) for _ in range(3))
    for k in range(c):
        if level_of[k] < level:
            winner[k] = loser[k] = above[k]
        elif level_of[k] == level:
            winner[k] = 50.0
    loser[next(k for k in range(c) if level_of[k] == level)] = -50.0
    z = torch.tensor([winner, loser], dtype=torch.float64) + shift
    u = evaluation(z, level_of, n, theta).utility
    assert u[0] > u[1]


@given(hierarchy(), st.data())
def test_raising_a_threshold_acts_on_its_own_level_only(
    h: tuple[torch.Tensor, int], data: st.DataObject
) -> None:
    level_of, n = h
    c = len(level_of)
    z = torch.tensor(
        data.draw(st.lists(st.lists(st.floats(-20, 20), min_size=c, max_size=c), min_size=1)),
        dtype=torch.float64,
    )
    theta = data.draw(st.lists(thresholds, min_size=c, max_size=c))
    k = data.draw(st.integers(0, c - 1))
    raised = list(theta)
    raised[k] = data.draw(st.floats(theta[k], 0.999))
    before = evaluation(z, level_of, n, theta).level_probabilities > 0.5  # (B, N)
    after = evaluation(z, level_of, n, raised).level_probabilities > 0.5
    others = [i for i in range(n) if i != int(level_of[k])]
    assert torch.equal(before[:, others], after[:, others])
    assert not (after[:, int(level_of[k])] & ~before[:, int(level_of[k])]).any()


@given(hierarchy(), st.data())
def test_raising_a_threshold_never_reorders_two_grasps(
    h: tuple[torch.Tensor, int], data: st.DataObject
) -> None:
    """U and L are those of the backends' p whatever the thresholds, so no pair changes order,
    in particular no pair that satisfies the same levels at both thresholds."""
    level_of, n = h
    c = len(level_of)
    rows = data.draw(st.lists(st.lists(st.floats(-20, 20), min_size=c, max_size=c), min_size=2))
    z = torch.tensor(rows, dtype=torch.float64)
    theta = data.draw(st.lists(thresholds, min_size=c, max_size=c))
    k = data.draw(st.integers(0, c - 1))
    raised = list(theta)
    raised[k] = data.draw(st.floats(theta[k], 0.999))
    before, after = evaluation(z, level_of, n, theta), evaluation(z, level_of, n, raised)
    assert torch.equal(before.utility, after.utility)
    assert torch.equal(before.lower_bound, after.lower_bound)
    assert torch.equal(before.utility, maths.utility(z, level_of, n))
    assert (after.level_satisfied <= before.level_satisfied).all()


@given(hierarchy(), st.data())
def test_a_grasp_better_on_every_criterion_is_never_ranked_below(
    h: tuple[torch.Tensor, int], data: st.DataObject
) -> None:
    level_of, n = h
    c = len(level_of)
    worse = data.draw(st.lists(st.floats(-20, 20), min_size=c, max_size=c))
    better = [w + data.draw(st.floats(0, 20)) for w in worse]
    theta = data.draw(st.lists(thresholds, min_size=c, max_size=c))
    u = evaluation(torch.tensor([better, worse], dtype=torch.float64), level_of, n, theta).utility
    assert u[0] >= u[1]


@given(hierarchy(), st.data())
def test_meeting_the_requirements_outranks_failing_them_and_keeps_u(
    h: tuple[torch.Tensor, int], data: st.DataObject
) -> None:
    level_of, n = h
    c = len(level_of)
    r = data.draw(st.integers(1, 3))
    rows = data.draw(
        st.lists(st.lists(st.floats(-30, 30), min_size=c + r, max_size=c + r), min_size=2)
    )
    z = torch.tensor(rows, dtype=torch.float64)
    theta = data.draw(st.lists(thresholds, min_size=c + r, max_size=c + r))
    ev = evaluation(z, level_of, n, theta, requirements=r)
    ranked = evaluation(z[:, :c], level_of, n, theta[:c])
    met = ev.requirements_met
    assert torch.equal(ev.utility[met], ranked.utility[met])
    assert torch.equal(ev.utility[~met], ranked.utility[~met] - 2.0**n)
    if met.any() and (~met).any():
        assert ev.utility[met].min() > ev.utility[~met].max()
    expected = ranked.lower_bound + ev.requirement_log_probabilities.sum(-1)
    assert torch.allclose(ev.lower_bound, expected, rtol=0, atol=1e-12)
    assert torch.equal(ev.rank[~met], ranked.rank[~met] + 2.0**n)
