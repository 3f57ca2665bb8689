"""What the server says about thresholds, conditions and requirements, as Markdown: the words
`when`, `require`, `and`, `or`, a condition's subject and value, a threshold's meaning. The
tasks, kinds and parts come from the compiler's vocabulary (the task table, as data)."""

from __future__ import annotations

import math

from gracelang.compiler.vocabulary import default_vocabulary
from gracelang.lang.conditions import Vocabulary

SUBJECTS = {
    "task": 'the task the grasp is for: `--say "hand me the knife"` or `Context.task`',
    "kind": "the target object's kind (`Context.object.kind`)",
    "part": "a part the target object has (`Context.object.part_names`)",
}
KEYWORDS = {
    "when": (
        "**when** CONDITION: the priority, criterion or requirement applies only where the "
        "condition holds. Before evaluating, the hierarchy is specialized to the situation: "
        "what does not apply is left out and the priorities are numbered 1..N again."
    ),
    "require": (
        "**require** NAME [>= θ] [when ...]: a criterion every returned grasp must meet, outside "
        "the ranking. A grasp that fails it ranks below every grasp that meets all requirements."
    ),
    "or": "**or**: the condition holds when either side does (`and` binds tighter).",
}


def vocabulary() -> Vocabulary:
    return default_vocabulary()


def values_of(subject: str) -> tuple[str, ...]:
    """The known tasks, kinds or parts."""
    return vocabulary().of(subject) if subject in SUBJECTS else ()


def subject_markdown(subject: str) -> str | None:
    if subject not in SUBJECTS:
        return None
    known = ", ".join(f"`{v}`" for v in values_of(subject))
    return f"**{subject}** (condition): {SUBJECTS[subject]}.\n\nknown: {known}"


def value_markdown(subject: str, value: str) -> str | None:
    if subject not in SUBJECTS:
        return None
    test = f'`{subject} = "{value}"`'
    if value not in values_of(subject):
        return f"{test}: not a known {subject}"
    holds = {
        "task": f"the task is {value}",
        "kind": f"the target is a {value}",
        "part": f"the target has a part named {value}",
    }[subject]
    return f"{test}: holds when {holds}"


def threshold_markdown(owner: str, text: str) -> str | None:
    try:
        theta = float(text)
    except ValueError:
        return None
    if not (0.0 < theta < 1.0):
        return f"**{owner} >= {text}**: a threshold lies strictly between 0 and 1"
    logit = math.log(theta) - math.log1p(-theta)
    return (
        f"**{owner} >= {text}**: `{owner}` counts as met when its probability p > {text} (its "
        f"logit z > logit({text}) = {logit:.4g}). It decides the levels a grasp satisfies; U and "
        "L use p as it is, so a threshold never reorders grasps."
    )
