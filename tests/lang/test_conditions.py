"""Conditions: what `satisfiable` and `disjoint` decide is what trying every situation finds."""

from __future__ import annotations

from itertools import chain, combinations, product

from hypothesis import given, settings
from hypothesis import strategies as st

from gracelang.lang.conditions import (
    Conjunction,
    Disjunction,
    Is,
    Situation,
    conjoin,
    disjoint,
    holds,
    satisfiable,
    situations,
)

TASKS, KINDS, PARTS = ("a", "b", "c"), ("k", "m"), ("p", "q", "r")
is_tests = st.one_of(
    st.sampled_from(TASKS).map(lambda v: Is("task", v)),
    st.sampled_from(KINDS).map(lambda v: Is("kind", v)),
    st.sampled_from(PARTS).map(lambda v: Is("part", v)),
)
conditions = st.recursive(
    is_tests,
    lambda inner: st.one_of(
        st.lists(inner, min_size=2, max_size=3).map(lambda t: Conjunction(tuple(t))),
        st.lists(inner, min_size=2, max_size=3).map(lambda t: Disjunction(tuple(t))),
    ),
    max_leaves=8,
)


def every_situation() -> list[Situation]:
    parts = chain.from_iterable(combinations(PARTS, k) for k in range(len(PARTS) + 1))
    subsets = [frozenset(s) for s in parts]
    return [Situation(t, k, p) for t, k, p in product((*TASKS, None, "z"), (*KINDS, None), subsets)]


EVERY = every_situation()


@settings(max_examples=400, deadline=None)
@given(conditions)
def test_satisfiable_is_some_situation_meeting_it(condition) -> None:
    assert satisfiable(condition) == any(condition.holds(s) for s in EVERY)


@settings(max_examples=400, deadline=None)
@given(conditions, conditions)
def test_disjoint_is_no_situation_meeting_both(a, b) -> None:
    assert disjoint(a, b) == (not any(a.holds(s) and b.holds(s) for s in EVERY))


@settings(max_examples=200, deadline=None)
@given(st.lists(conditions, min_size=1, max_size=3))
def test_situations_tell_apart_every_outcome(found) -> None:
    """Each pattern of which conditions hold, over every situation, appears among `situations`."""
    listed = {tuple(c.holds(s) for c in found) for s in situations(found)}
    every = {tuple(c.holds(s) for c in found) for s in EVERY}
    assert every <= listed


def test_examples() -> None:
    handover, use = Is("task", "handover"), Is("task", "use")
    knife, mug = Is("kind", "knife"), Is("kind", "mug")
    assert not satisfiable(Conjunction((handover, use)))
    assert satisfiable(Conjunction((handover, knife, Is("part", "handle"))))
    assert disjoint(handover, use) and not disjoint(handover, knife)
    assert disjoint(Conjunction((handover, Disjunction((knife, mug)))), use)
    assert not disjoint(None, handover) and satisfiable(None)
    assert holds(None, Situation()) and not holds(handover, Situation())
    assert conjoin(None, handover, None) == handover
    assert conjoin(Conjunction((handover, knife)), mug) == Conjunction((handover, knife, mug))
    assert Conjunction((handover, Disjunction((knife, mug)))).text() == (
        'task = "handover" and (kind = "knife" or kind = "mug")'
    )
    assert Situation("use", "knife", frozenset({"blade", "handle"})).describe() == (
        'task "use", kind "knife", parts blade, handle'
    )
