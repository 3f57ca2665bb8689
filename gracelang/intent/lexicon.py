"""The intent reader's lexicon (`lexicon.toml`) and its word-pattern matcher.

Patterns are word sequences with three kinds of element: a literal word (matching its regular
and irregular forms), a gap `*` of 0..4 words that does not cross a clause break, and a word
class `<person>`, `<place>` or `<object>` (an optional determiner before it is skipped).
"""

from __future__ import annotations

import tomllib
from dataclasses import dataclass
from functools import cache
from importlib import resources

from gracelang.criteria.intention.table import builtin_table

GAP = "*"
MAX_GAP = 4
DETERMINERS = frozenset(
    {
        "the",
        "a",
        "an",
        "my",
        "your",
        "our",
        "his",
        "her",
        "their",
        "this",
        "that",
        "these",
        "those",
        "some",
    }
)


@dataclass(frozen=True)
class Cue:
    """One pattern that points at a task (or at a bare grasp, task None) with a weight."""

    task: str | None
    text: str
    elements: tuple[str, ...]
    weight: float

    @property
    def specificity(self) -> int:
        """How many non-gap elements it has: more specific patterns win at the same word."""
        return sum(e != GAP for e in self.elements)


@dataclass(frozen=True)
class CueMatch:
    """A cue found in a sentence: `used` are the token indices its words and classes took,
    `literal` those its literal words took."""

    cue: Cue
    start: int
    used: tuple[int, ...]
    literal: tuple[int, ...]


@dataclass(frozen=True)
class Lexicon:
    """Everything the reader knows about words; see `lexicon.toml` for the meaning of each."""

    cues: tuple[Cue, ...]
    supported: tuple[str, ...]  # the tasks the grasp criteria score: the task table's
    objects: dict[str, tuple[tuple[str, ...], ...]]  # kind -> phrases (as token tuples)
    words: dict[str, frozenset[str]]  # person, place, negations, clause_breaks, ...
    phrases: dict[str, tuple[tuple[str, ...], ...]]  # subordinate markers (token tuples)
    contractions: dict[str, str]
    forms: dict[str, frozenset[str]]  # base word -> its forms

    def is_break(self, token: str) -> bool:
        return token in self.words["clause_breaks"]

    def word_matches(self, word: str, token: str) -> bool:
        return token == word or token in self.forms.get(word, ())

    def object_at(self, tokens: list[str], i: int) -> tuple[str, int] | None:
        """(kind, end) of the longest object phrase starting at token i, if any."""
        best: tuple[str, int] | None = None
        for kind, phrases in self.objects.items():
            for phrase in phrases:
                end = i + len(phrase)
                if tuple(tokens[i:end]) == phrase and (best is None or end > best[1]):
                    best = (kind, end)
        return best

    def match(self, cue: Cue, tokens: list[str], start: int) -> CueMatch | None:
        """The match of `cue` starting at token `start`, or None."""
        used = _match(self, cue.elements, tokens, start, ())
        if used is None:
            return None
        return CueMatch(cue, start, tuple(i for i, _ in used), tuple(i for i, lit in used if lit))


def _match(
    lex: Lexicon,
    elements: tuple[str, ...],
    tokens: list[str],
    i: int,
    used: tuple[tuple[int, bool], ...],
) -> tuple[tuple[int, bool], ...] | None:
    """(token index, is literal) used by `elements` matched from token i (shortest gaps first)."""
    if not elements:
        return used
    head, rest = elements[0], elements[1:]
    if head == GAP:
        for k in range(MAX_GAP + 1):
            if i + k > len(tokens) or any(lex.is_break(t) for t in tokens[i : i + k]):
                break
            found = _match(lex, rest, tokens, i + k, used)
            if found is not None:
                return found
        return None
    if head.startswith("<"):
        starts = [i, i + 1] if i < len(tokens) and tokens[i] in DETERMINERS else [i]
        for j in starts:  # the class word itself first ("her"), then after a determiner
            end = _class_end(lex, head[1:-1], tokens, j)
            found = (
                None
                if end is None
                else _match(lex, rest, tokens, end, (*used, *((k, False) for k in range(j, end))))
            )
            if found is not None:
                return found
        return None
    if i < len(tokens) and lex.word_matches(head, tokens[i]):
        return _match(lex, rest, tokens, i + 1, (*used, (i, True)))
    return None


def _class_end(lex: Lexicon, name: str, tokens: list[str], i: int) -> int | None:
    if i >= len(tokens):
        return None
    if name == "object":
        found = lex.object_at(tokens, i)
        return None if found is None else found[1]
    return i + 1 if tokens[i] in lex.words[name] else None


def _regular_forms(word: str) -> set[str]:
    forms = {word + "s", word + "es", word + "ed", word + "d", word + "ing"}
    if word.endswith("e"):
        forms.add(word[:-1] + "ing")
    return forms


def _cues(data: dict) -> tuple[Cue, ...]:
    cues = [
        Cue(task, text, tuple(text.split()), float(weight))
        for task, body in data["tasks"].items()
        for text, weight in body["cues"].items()
    ]
    cues += [Cue(None, text, tuple(text.split()), 0.0) for text in data["neutral"]["cues"]]
    return tuple(cues)


def _forms(data: dict, cues: tuple[Cue, ...]) -> dict[str, frozenset[str]]:
    words = {e for c in cues for e in c.elements if e != GAP and not e.startswith("<")}
    forms = {w: _regular_forms(w) for w in words if len(w) > 2}
    for base, extra in data["irregular"].items():
        forms.setdefault(base, set()).update(extra)
    return {w: frozenset(f) for w, f in forms.items()}


@cache
def lexicon() -> Lexicon:
    """The lexicon shipped in the package, parsed once; its supported tasks are those of the
    task table (`criteria/intention/tasks.toml`), the one list of what the criteria score."""
    text = resources.files(__package__).joinpath("lexicon.toml").read_text(encoding="utf-8")
    data = tomllib.loads(text)
    cues = _cues(data)
    words = data["words"]
    return Lexicon(
        cues=cues,
        supported=builtin_table().tasks,
        objects={k: tuple(tuple(p.split()) for p in v) for k, v in data["objects"].items()},
        words={k: frozenset(v) for k, v in words.items() if k != "subordinate"},
        phrases={"subordinate": tuple(tuple(p.split()) for p in words["subordinate"])},
        contractions=dict(data["contractions"]),
        forms=_forms(data, cues),
    )
