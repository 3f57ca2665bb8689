"""Parser: spans on every node, values as written, and parse → print → parse round trips."""

from __future__ import annotations

from dataclasses import fields, is_dataclass
from pathlib import Path

from hypothesis import given, settings
from hypothesis import strategies as st

from gracelang.lang import ast
from gracelang.lang.parser import parse, parse_with_comments
from gracelang.lang.printer import format_module

RULES = sorted((Path(__file__).parents[2] / "rules").glob("*.grace"))


def strip_spans(node: object) -> object:
    """The node with every span removed, for comparing meaning."""
    if isinstance(node, tuple):
        return tuple(strip_spans(n) for n in node)
    if is_dataclass(node) and not isinstance(node, ast.Span):
        kept = [f.name for f in fields(node) if f.name not in ("span", "level_span", "path")]
        return (type(node).__name__, *(strip_spans(getattr(node, name)) for name in kept))
    return node


def test_spans_point_at_the_source() -> None:
    text = "criterion clear = collision.boxes(clearance = 2.5 mm)\npriority 1: clear\n"
    module, diagnostics = parse(text, "x.grace")
    assert diagnostics == [] and module is not None
    decl, priority = module.items
    assert isinstance(decl, ast.CriterionDecl) and isinstance(priority, ast.PriorityDecl)
    assert (decl.name.span.line, decl.name.span.column) == (1, 11)
    assert (decl.backend.text, decl.backend.span.column, decl.backend.span.end_column) == (
        "collision.boxes",
        19,
        34,
    )
    value = decl.arguments[0].value
    assert isinstance(value, ast.Number) and value.unit is not None
    assert (value.value, value.unit.text, value.span.column) == (2.5, "mm", 47)
    assert priority.level == 1 and priority.names[0].span.line == 2


def test_comments_trailing_commas_and_multiline_arguments() -> None:
    text = (
        "# heading\ncriterion r = execution.reach(  # why\n  pregrasp = 5 cm,\n"
        '  solver = "dls",\n)\npriority 1: r # end\n'
    )
    module, diagnostics = parse(text)
    assert diagnostics == [] and module is not None
    decl = module.items[0]
    assert isinstance(decl, ast.CriterionDecl)
    assert [a.name.text for a in decl.arguments] == ["pregrasp", "solver"]


def test_string_escapes_and_booleans() -> None:
    module, _ = parse('optimize grace(adaptive = false)\nuse "a \\"b\\".grace"\n')
    assert module is not None
    opt, use = module.items
    assert isinstance(opt, ast.OptimizeDecl) and isinstance(use, ast.UseDecl)
    assert opt.arguments[0].value == ast.Boolean(False, opt.arguments[0].value.span)
    assert use.path.value == 'a "b".grace'


def test_shipped_rules_round_trip() -> None:
    for path in RULES:
        module, diagnostics = parse(path.read_text(), str(path))
        assert diagnostics == [] and module is not None, path
        again, _ = parse(format_module(module), str(path))
        assert strip_spans(again) == strip_spans(module), path


KEYWORDS = {"and", "or", "use", "true", "false", "hierarchy", "criterion", "priority", "optimize"}
KEYWORDS |= {"require", "when"}
names = st.from_regex(r"[a-z_][a-z0-9_]{0,8}", fullmatch=True).filter(lambda s: s not in KEYWORDS)
numbers = st.one_of(
    st.integers(-(10**6), 10**6).map(str),
    st.floats(-1e6, 1e6, allow_nan=False).map(lambda f: repr(float(f))),
)
values = st.one_of(
    st.tuples(numbers, st.sampled_from(["", " m", " cm", " mm", " rad", " deg"])).map(
        lambda t: t[0] + t[1]
    ),
    st.text(st.characters(blacklist_categories=("Cs", "Cc")), max_size=8).map(
        lambda s: '"' + s.replace("\\", "\\\\").replace('"', '\\"') + '"'
    ),
    st.sampled_from(["true", "false"]),
)
arguments = st.lists(st.tuples(names, values), max_size=4).map(
    lambda args: ", ".join(f"{k} = {v}" for k, v in args)
)
strings = st.text(st.characters(blacklist_categories=("Cs", "Cc")), max_size=8).map(
    lambda s: '"' + s.replace("\\", "\\\\").replace('"', '\\"') + '"'
)
tests = st.tuples(st.sampled_from(["task", "kind", "part", "colour"]), strings).map(
    lambda t: f"{t[0]} = {t[1]}"
)
conditions = st.recursive(
    tests,
    lambda inner: st.one_of(
        st.lists(inner, min_size=2, max_size=3).map(lambda c: " and ".join(c)),
        st.lists(inner, min_size=2, max_size=3).map(lambda c: " or ".join(c)),
        inner.map(lambda c: f"({c})"),
    ),
    max_leaves=6,
)
when = st.one_of(st.just(""), conditions.map(lambda c: f" when {c}"))
thresholds = st.one_of(st.just(""), numbers.map(lambda n: f" >= {n}"))
members = st.tuples(names, thresholds).map("".join)
criteria = st.tuples(
    names, st.lists(names, min_size=1, max_size=3), arguments, thresholds, when
).map(lambda t: f"criterion {t[0]} = {'.'.join(t[1])}({t[2]}){t[3]}{t[4]}")
priorities = st.tuples(st.integers(0, 99), st.lists(members, min_size=1, max_size=4), when).map(
    lambda t: f"priority {t[0]}: {' and '.join(t[1])}{t[2]}"
)
requires = st.tuples(members, when).map(lambda t: f"require {t[0]}{t[1]}")
statements = st.one_of(
    criteria,
    priorities,
    requires,
    names.map(lambda n: f"hierarchy {n}"),
    st.tuples(names, arguments).map(lambda t: f"optimize {t[0]}({t[1]})"),
)


@settings(max_examples=300, deadline=None)
@given(st.lists(statements, max_size=8))
def test_generated_programs_round_trip(lines: list[str]) -> None:
    module, diagnostics = parse("\n".join(lines))
    assert diagnostics == [] and module is not None
    again, diagnostics = parse(format_module(module))
    assert diagnostics == []
    assert strip_spans(again) == strip_spans(module)


def test_comments_are_collected_once_each_with_their_spans() -> None:
    text = "# a\ncriterion x = b.c(  # c\n k = 1, # d\n)# e\n#f"
    module, comments, diagnostics = parse_with_comments(text)
    assert module is not None and diagnostics == []
    assert [(c.text, c.span.line, c.span.column) for c in comments] == [
        ("# a", 1, 1),
        ("# c", 2, 21),
        ("# d", 3, 9),
        ("# e", 4, 2),
        ("#f", 5, 1),
    ]
    assert parse(text)[0] is not None  # plain parse is unaffected


def test_a_huge_priority_number_is_a_syntax_error_not_a_crash() -> None:
    module, diagnostics = parse("priority " + "9" * 5000 + ": s\n", "p.grace")
    assert module is None
    assert [(d.code, d.span.column, d.message) for d in diagnostics] == [
        ("syntax", 10, "priority number too large (5000 digits)")
    ]
    assert parse("priority 000000000001: s\n")[0] is not None  # leading zeros are not digits


def test_thresholds_conditions_and_requirements_parse_to_their_nodes() -> None:
    text = (
        'criterion c = b.c() >= 0.8 when kind = "knife"\n'
        'priority 2: a >= .9 and c when task = "use" or (kind = "k" and part = "p")\n'
        "require r >= 0.95\n"
    )
    module, diagnostics = parse(text)
    assert diagnostics == [] and module is not None
    decl, priority, require = module.items
    assert isinstance(decl, ast.CriterionDecl) and decl.threshold is not None
    assert decl.threshold.value.text == "0.8" and isinstance(decl.condition, ast.Equals)
    assert isinstance(priority, ast.PriorityDecl)
    assert [(m.name.text, m.threshold and m.threshold.value.value) for m in priority.members] == [
        ("a", 0.9),
        ("c", None),
    ]
    assert priority.names == tuple(m.name for m in priority.members)
    either = priority.condition
    assert isinstance(either, ast.AnyOf) and isinstance(either.terms[1], ast.AllOf)
    assert [t.subject.text for t in either.terms[1].terms] == ["kind", "part"]
    assert isinstance(require, ast.RequireDecl) and require.condition is None
    assert require.member.threshold is not None and require.member.threshold.span.column == 11


def test_nested_groups_of_one_kind_join_their_parent() -> None:
    module, _ = parse('priority 1: a when task = "x" and (kind = "y" and (part = "z"))\n')
    assert module is not None
    condition = module.items[0].condition
    assert isinstance(condition, ast.AllOf) and len(condition.terms) == 3
    assert format_module(module) == 'priority 1: a when task = "x" and kind = "y" and part = "z"\n'


def test_or_inside_and_keeps_its_parentheses() -> None:
    text = 'require r when task = "x" and (kind = "y" or kind = "z")\n'
    module, _ = parse(text)
    assert module is not None and format_module(module) == text
