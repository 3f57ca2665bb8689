"""Random `.grace` programs for the formatter's property tests and `benchmarks/fuzz_language.py`.

`program(rng)` writes a mostly valid file over the built-in backends and methods (data only, no
torch), with random names, parameters, units, thresholds, conditions, requirements, comments,
whitespace and line breaks between any two tokens; `mutate(rng, text)` breaks a text in small
random ways. Both take a `random.Random`, so
hypothesis (`st.randoms()`) and a plain seeded loop can drive them alike.
"""

from __future__ import annotations

import random
import re
from itertools import pairwise
from pathlib import Path

from gracelang.compiler import analyze_source
from gracelang.criteria.catalog import BUILTINS
from gracelang.criteria.registry import Registry
from gracelang.lang.parser import parse_with_comments
from gracelang.schema.methods import METHODS
from gracelang.schema.params import Param

ROOT = Path(__file__).parents[2]
RULES = ROOT / "rules"
KEYWORDS = {"hierarchy", "use", "criterion", "priority", "optimize", "and", "true", "false"}
KEYWORDS |= {"require", "when", "or"}
_PUNCTUATION = set("()=,:.")
_TASKS = ["handover", "use", "hold"]
_KINDS = ["knife", "scissors", "mug", "fork"]
_PARTS = ["handle", "blade", "body"]
_COMMENT_CHARS = "abc xyz#\"'()=,:.\\\t\r\x00\x0cé µ→\u2028"
_UNITS = ["", "m", "cm", "mm", "rad", "deg"]


def fixed_registry() -> Registry:
    """The built-in backends as data, without entry points: the same on every machine."""
    registry = Registry()
    registry._loaded = True
    return registry


def meaning(text: str, registry: Registry) -> tuple:
    """What a text compiles to, independent of layout: the spec, or the diagnostics' codes."""
    analysis = analyze_source(text, "fuzz.grace", base_dir=RULES, registry=registry)
    codes = sorted((d.severity, d.code) for d in analysis.diagnostics)
    if analysis.spec is None:
        return ("failed", codes)
    return ("ok", analysis.spec.name, analysis.spec.canonical(), codes)


def comment_texts(text: str) -> list[str]:
    """The comments of a text that parses, as the formatter keeps them (trailing space cut)."""
    module, comments, _ = parse_with_comments(text)
    assert module is not None
    return sorted(c.text for c in comments)


def name(rng: random.Random) -> str:
    first = rng.choice("abcdefghijklmnopqrstuvwxyz_ABCXYZ")
    rest = "".join(rng.choice("abcdefghijxyz_0123456789") for _ in range(rng.randint(0, 12)))
    word = first + rest
    return word + "_" if word in KEYWORDS else word


def comment(rng: random.Random) -> str:
    body = "".join(rng.choice(_COMMENT_CHARS) for _ in range(rng.randint(0, 30)))
    return "#" + body


def number(rng: random.Random) -> str:
    kind = rng.randrange(5)
    if kind == 0:
        return str(rng.randint(-5, 2000))
    if kind == 1:
        return f"{rng.uniform(-1, 10):.{rng.randint(0, 4)}f}"
    if kind == 2:
        return f"{rng.uniform(0, 9):.2f}e{rng.randint(-5, 3)}"
    if kind == 3:
        return "." + str(rng.randint(0, 999))
    return rng.choice(["0", "1e999", "-0.0", "+3", "9" * 40])


def value(rng: random.Random, param: Param | None) -> list[str]:
    """Tokens of a value: a valid one for `param` (from its default), or anything for None."""
    if param is None:
        pick = rng.randrange(4)
        if pick == 0:
            return [number(rng), *([u] if (u := rng.choice(_UNITS)) else [])]
        if pick == 1:
            return ['"' + rng.choice(["", "x", 'a\\"b', "é µ", "\\n", "dls"]) + '"']
        return [rng.choice(["true", "false"])]
    d = param.default
    if param.kind == "length" and isinstance(d, float | int):
        unit, scale = rng.choice([("m", 1), ("cm", 100), ("mm", 1000)])
        return [f"{d * scale:g}", unit]
    if param.kind == "angle" and isinstance(d, float | int):
        return [f"{d * 57.29577951308232:g}", "deg"] if rng.random() < 0.5 else [f"{d:g}", "rad"]
    if isinstance(d, bool):
        return ["true" if d else "false"]
    if isinstance(d, str):
        return ['"' + rng.choice([d, *param.choices]) + '"']
    if isinstance(d, int):
        return [str(d)]
    if isinstance(d, float):
        return [rng.choice([f"{d:g}", repr(d)])]
    return [number(rng)]


def arguments(rng: random.Random, params: tuple[Param, ...], sloppy: bool) -> list[str]:
    """An argument list over `params`; when `sloppy`, some values or names are anything."""
    tokens = ["("]
    chosen = rng.sample(params, rng.randint(0, len(params))) if params else []
    for i, p in enumerate(chosen):
        param = None if sloppy and rng.random() < 0.2 else p
        key = name(rng) if param is None and rng.random() < 0.3 else p.name
        tokens += [key, "=", *value(rng, param)]
        if i < len(chosen) - 1 or rng.random() < 0.2:
            tokens.append(",")
    return [*tokens, ")"]


def threshold(rng: random.Random, sloppy: bool) -> list[str]:
    """`>= θ` (sometimes), a probability; when `sloppy`, sometimes any number."""
    if rng.random() < 0.7:
        return []
    theta = number(rng) if sloppy and rng.random() < 0.3 else f"{rng.uniform(0.01, 0.99):.2f}"
    return [">=", theta]


def equals_tokens(rng: random.Random, sloppy: bool) -> list[str]:
    subject = rng.choice(["task", "kind", "part"])
    values = {"task": _TASKS, "kind": _KINDS, "part": _PARTS}[subject]
    if sloppy and rng.random() < 0.1:
        subject = rng.choice([name(rng), "tusk"])
    value = rng.choice(values) if not sloppy or rng.random() < 0.9 else name(rng)
    return [subject, "=", f'"{value}"']


def condition(rng: random.Random, sloppy: bool, depth: int = 0) -> list[str]:
    """A condition's tokens: tests joined by `and` / `or`, groups in parentheses."""
    if depth > 1 or rng.random() < 0.5:
        return equals_tokens(rng, sloppy)
    joiner = rng.choice(["and", "or"])
    out: list[str] = []
    for k in range(rng.randint(2, 3)):
        part = condition(rng, sloppy, depth + 1)
        if rng.random() < 0.3 or (joiner == "and" and "or" in part):
            part = ["(", *part, ")"]
        out += ([joiner] if k else []) + part
    return out


def when(rng: random.Random, sloppy: bool, chance: float = 0.2) -> list[str]:
    return ["when", *condition(rng, sloppy)] if rng.random() < chance else []


def statements(rng: random.Random) -> list[list[str]]:
    """The statements of one program, each as its tokens; about a third has mistakes."""
    sloppy = rng.random() < 0.3
    head: list[list[str]] = []
    if rng.random() < 0.7:
        head.append(["hierarchy", name(rng)])
    if rng.random() < 0.3:
        paths = ['"common.grace"', '"sec.grace"'] + (['"missing.grace"'] if sloppy else [])
        head.append(["use", rng.choice(paths)])
    names = list(dict.fromkeys(name(rng) for _ in range(rng.randint(1, 6))))
    backends = list(BUILTINS)
    criteria = []
    for n in names:
        unknown = sloppy and rng.random() < 0.1
        backend = name(rng) + "." + name(rng) if unknown else rng.choice(backends)
        params = BUILTINS[backend].schema.params if backend in BUILTINS else ()
        tail = threshold(rng, sloppy) + when(rng, sloppy, 0.1 if not sloppy else 0.2)
        call = [*re.split(r"(\.)", backend), *arguments(rng, params, sloppy)]
        criteria.append(["criterion", n, "=", *call, *tail])
    required = [n for n in names[1:] if rng.random() < 0.15]
    used = [n for n in names if n not in required and (not sloppy or rng.random() < 0.9)]
    used = used or names[:1]
    rng.shuffle(used)
    cuts = sorted(rng.sample(range(1, len(used)), rng.randint(0, len(used) - 1)))
    levels = [used[a:b] for a, b in pairwise([0, *cuts, len(used)])]
    priorities = []
    for k, level in enumerate(levels, start=1):
        split = len(level) > 1 and rng.random() < 0.2  # one number, two disjoint tasks
        groups = [level[:1], level[1:]] if split else [level]
        for g, group in enumerate(groups):
            tokens = ["priority", str(k), ":"]
            for j, n in enumerate(group):
                tokens += (["and"] if j else []) + [n] + threshold(rng, sloppy)
            if split:
                tokens += ["when", "task", "=", f'"{_TASKS[g]}"']
            else:
                tokens += when(rng, sloppy, 0.15)
            priorities.append(tokens)
    for n in required:
        priorities.append(["require", n, *threshold(rng, sloppy), *when(rng, sloppy, 0.5)])
    rng.shuffle(priorities)
    tail = []
    if rng.random() < 0.6:
        method = rng.choice(list(METHODS))
        tail.append(["optimize", method, *arguments(rng, METHODS[method].params, sloppy)])
    program = head + criteria + priorities + tail
    if sloppy and rng.random() < 0.3:
        rng.shuffle(program)
    return program


def _separator(rng: random.Random, left: str, right: str) -> str:
    """Whitespace (and comments) between two tokens of one statement."""
    r = rng.random()
    if r < 0.55:
        return " "
    if r < 0.65 and (left in _PUNCTUATION or right in _PUNCTUATION):
        return ""
    if r < 0.75:
        return rng.choice(["\n", "\n    ", "\t", "  ", "\r\n", "\n\n  "])
    if r < 0.88:
        return " " + comment(rng) + "\n" + rng.choice(["", "  ", "\t"])
    return "\n" + rng.choice(["", "  "]) + comment(rng) + "\n" + rng.choice(["", "\n", "    "])


def _between(rng: random.Random) -> str:
    """What separates two statements."""
    return rng.choice(
        [
            "\n",
            "\n",
            "\n",
            "\n\n",
            "\n\n\n",
            " ",
            "  " + comment(rng) + "\n",
            "\n" + comment(rng) + "\n",
            "\n\n" + comment(rng) + "\n" + comment(rng) + "\n\n",
            "\r\n",
        ]
    )


def program(rng: random.Random) -> str:
    """A random program: mostly valid, in a random layout with comments anywhere."""
    out = [rng.choice(["", "", "\n\n", comment(rng) + "\n", comment(rng) + "\n\n", "  "])]
    for s in statements(rng):
        for left, right in pairwise(s):
            out += [left, _separator(rng, left, right)]
        out += [s[-1], _between(rng)]
    out.append(rng.choice(["", "", "\n", comment(rng), "\n" + comment(rng) + "\n\n\n"]))
    return "".join(out)


_PIECES = ["criterion", "priority", "use", "optimize", "hierarchy", "and", "=", "(", ")", ",", ":"]
_PIECES += ["require", "when", "or", ">=", "0.9", 'task = "use"', 'kind = "knife"', "part"]
_PIECES += [".", '"', "#", "\n", "1", "-2.5e3", "mm", "deg", "true", "\\", "é", "\x00", "9" * 30]


def mutate(rng: random.Random, text: str) -> str:
    """`text` with 1..6 random deletions, insertions, replacements or moved lines."""
    for _ in range(rng.randint(1, 6)):
        at = rng.randint(0, len(text))
        kind = rng.randrange(4)
        if kind == 0:
            text = text[:at] + text[at + rng.randint(1, 12) :]
        elif kind in (1, 2):
            piece = rng.choice(_PIECES) if rng.random() < 0.7 else chr(rng.randint(0, 0x2FFF))
            text = text[:at] + piece + text[at + (rng.randint(0, 4) if kind == 2 else 0) :]
        else:
            lines = text.split("\n")
            i, j = rng.randrange(len(lines)), rng.randrange(len(lines))
            lines[i], lines[j] = lines[j], lines[i]
            text = "\n".join(lines)
    return text
