"""The transparent intent parser: patterns of a lexicon found in the sentence.

`read_parsed("hand over the scissors")` finds the cue patterns of `lexicon.toml` in the sentence,
discounts the negated ones and those in a clause about what the person will do, and keeps the
task of the strongest cue if no other task comes close. It reports the words that decided, and
reads nothing (task None, with the reason) rather than guess: no task word, only a bare grasp
verb, conflicting tasks, or a task the grasp criteria do not support (placing, moving, ...).
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from gracelang.intent.intent import Intent
from gracelang.intent.lexicon import CueMatch, Lexicon, lexicon

MIN_CONFIDENCE = 0.5  # below this the reading is reported as unclear
CONFLICT_MARGIN = 0.15  # two tasks whose best cues are closer than this: unclear
SUBORDINATE_FACTOR = 0.5  # weight of a cue about what the person will do
NO_OBJECT_FACTOR = 0.9  # confidence factor when the sentence names no object
NEGATION_REACH = 3  # a negation word affects cues starting up to this many words after it
_TOKEN = re.compile(r"[a-z]+(?:'[a-z]+)?|[,;.!?]")


@dataclass(frozen=True)
class _Scored:
    """A cue match with the weight it keeps after negation and subordination."""

    match: CueMatch
    weight: float
    note: str  # how the weight was changed ("" if not)

    @property
    def task(self) -> str | None:
        return self.match.cue.task

    def describe(self, tokens: list[str]) -> str:
        words = " ".join(tokens[i] for i in self.match.used)
        where = self.task or "grasp only"
        pattern = "" if words == self.match.cue.text else f" [{self.match.cue.text}]"
        note = f", {self.note}" if self.note else ""
        return f"'{words}'{pattern} -> {where} ({self.weight:.2f}{note})"


def tokenize(sentence: str, lex: Lexicon | None = None) -> list[str]:
    """Lower-case words and punctuation, contractions expanded ("don't" -> "do", "not")."""
    lex = lex or lexicon()
    tokens: list[str] = []
    for token in _TOKEN.findall(sentence.lower().replace("’", "'")):
        tokens += lex.contractions.get(token, token.split("'")[0]).split()
    return tokens


def find_cues(tokens: list[str], lex: Lexicon) -> list[CueMatch]:
    """At each word, the most specific (then longest) cue starting there; its words are taken."""
    taken: set[int] = set(_subordinate_words(tokens, lex))
    object_words: set[int] = set()  # "frying pan" is an object, not "fry"; "<object>" may take it
    for i, end, _ in find_objects(tokens, lex):
        object_words.update(range(i, end))
    found: list[CueMatch] = []
    for start in range(len(tokens)):
        if start in taken or start in object_words:
            continue
        matches = [m for c in lex.cues if (m := lex.match(c, tokens, start)) is not None]
        matches = [
            m
            for m in matches
            if not taken.intersection(m.used) and not object_words.intersection(m.literal)
        ]
        if matches:
            best = max(matches, key=lambda m: (m.cue.specificity, len(m.used), m.cue.weight))
            found.append(best)
            taken.update(best.used)
    return found


def read_parsed(sentence: str) -> Intent:
    """Read the task, the object named and a confidence from a sentence (see module doc)."""
    lex = lexicon()
    tokens = tokenize(sentence, lex)
    if not tokens:
        return _unclear(None, (), "the sentence is empty")
    scored = [_score(m, tokens, lex) for m in find_cues(tokens, lex)]
    evidence = tuple(s.describe(tokens) for s in scored)
    tasks = sorted((s for s in scored if s.task and s.weight > 0), key=lambda s: -s.weight)
    if not tasks:
        found = _object(tokens, None, lex)
        return _unclear(found and found[0], evidence, _no_task_reason(scored))
    found = _object(tokens, tasks[0], lex)
    if found is not None:
        evidence += (f"'{found[1]}' -> object {found[0]}",)
    return _decide(tasks, found[0] if found else None, evidence, lex)


def _decide(
    tasks: list[_Scored], obj: str | None, evidence: tuple[str, ...], lex: Lexicon
) -> Intent:
    """The reading from the task cues, strongest first: a task, unsupported, or unclear."""
    top = tasks[0]
    rival = next((s for s in tasks if s.task != top.task), None)
    if rival is not None and top.weight - rival.weight < CONFLICT_MARGIN:
        return _unclear(obj, evidence, f"conflicting tasks: {top.task} and {rival.task}")
    confidence = top.weight * (1 - 0.5 * (rival.weight / top.weight if rival else 0.0))
    confidence *= 1.0 if obj is not None else NO_OBJECT_FACTOR
    if confidence < MIN_CONFIDENCE:
        note = f"; {top.note}" if top.note else ""
        reason = f"too weak a cue for {top.task} ({confidence:.2f} < {MIN_CONFIDENCE}){note}"
        return _unclear(obj, evidence, reason)
    confidence = round(confidence, 3)
    if top.task not in lex.supported:
        reason = (
            f"asks to {top.task}, a task the grasp criteria do not support "
            f"(supported: {', '.join(lex.supported)})"
        )
        return Intent(None, obj, confidence, evidence, reason, "unsupported", top.task)
    return Intent(top.task, obj, confidence, evidence, f"read as {top.task}")


def _unclear(obj: str | None, evidence: tuple[str, ...], reason: str) -> Intent:
    return Intent(None, obj, 0.0, evidence, reason, "unclear")


def _no_task_reason(scored: list[_Scored]) -> str:
    negated = [s for s in scored if s.task and s.note.startswith("negated")]
    if negated:
        return "the only task words are negated"
    if scored:
        return "it says to grasp but not what for (say e.g. 'use' or 'hand over')"
    return "no task words found (say e.g. 'use the spatula' or 'hand over the scissors')"


def _score(match: CueMatch, tokens: list[str], lex: Lexicon) -> _Scored:
    clause = _clause_start(tokens, match.start, lex)
    before = tokens[max(clause, match.start - NEGATION_REACH) : match.start]
    negator = next((t for t in before if t in lex.words["negations"]), None)
    if negator is not None:
        return _Scored(match, 0.0, f"negated by '{negator}'")
    marker = _subordinate_before(tokens, clause, match.start, lex)
    if marker is None and match.start > 0 and tokens[match.start - 1] in ("to", "for"):
        marker = tokens[match.start - 1] if _task_cue_before(tokens, match.start, lex) else None
    if marker is not None and match.cue.task is not None:
        return _Scored(
            match,
            match.cue.weight * SUBORDINATE_FACTOR,
            f"x{SUBORDINATE_FACTOR} after '{marker}': what the person will do",
        )
    return _Scored(match, match.cue.weight, "")


def _clause_start(tokens: list[str], i: int, lex: Lexicon) -> int:
    while i > 0 and not lex.is_break(tokens[i - 1]):
        i -= 1
    return i


def _subordinate_words(tokens: list[str], lex: Lexicon) -> list[int]:
    """Indices of the words of every subordinate marker phrase in the sentence."""
    found: list[int] = []
    for i in range(len(tokens)):
        for phrase in lex.phrases["subordinate"]:
            if tuple(tokens[i : i + len(phrase)]) == phrase:
                found += range(i, i + len(phrase))
    return found


def _subordinate_before(tokens: list[str], clause: int, i: int, lex: Lexicon) -> str | None:
    for j in range(clause, i):
        for phrase in lex.phrases["subordinate"]:
            if tuple(tokens[j : j + len(phrase)]) == phrase:
                return " ".join(phrase)
    return None


def _task_cue_before(tokens: list[str], i: int, lex: Lexicon) -> bool:
    """Whether a cue of some task (not a bare grasp verb) starts before word i."""
    return any(m.cue.task is not None and m.start < i for m in find_cues(tokens[:i], lex))


def find_objects(tokens: list[str], lex: Lexicon) -> list[tuple[int, int, str]]:
    """(start, end, kind) of every object phrase, skipping modal uses ('can you ...')."""
    found: list[tuple[int, int, str]] = []
    i = 0
    while i < len(tokens):
        hit = lex.object_at(tokens, i)
        if hit is None or _is_modal(tokens, i, hit[1], lex):
            i += 1
            continue
        found.append((i, hit[1], hit[0]))
        i = hit[1]
    return found


def _is_modal(tokens: list[str], i: int, end: int, lex: Lexicon) -> bool:
    if end - i != 1 or tokens[i] not in lex.words["modal_objects"]:
        return False
    near = tokens[i - 1 : i] + tokens[end : end + 1]
    return any(t in lex.words["pronouns"] for t in near)


def _object(tokens: list[str], top: _Scored | None, lex: Lexicon) -> tuple[str, str] | None:
    """(kind, words) of the object the decisive cue is about: the tool after 'with'/'using'
    for use, else the first object from the cue to the end of its clause, else the first in
    the sentence."""
    objects = find_objects(tokens, lex)
    if not objects:
        return None
    chosen = objects[0]
    if top is not None:
        start = top.match.start
        end = next((j for j in range(start, len(tokens)) if lex.is_break(tokens[j])), len(tokens))
        in_clause = [o for o in objects if start <= o[0] < end]
        tools = [
            o
            for o in in_clause
            if "with" in tokens[max(0, o[0] - 2) : o[0]]
            or "using" in tokens[max(0, o[0] - 2) : o[0]]
        ]
        if top.task == "use" and tools:
            chosen = tools[0]
        elif in_clause:
            chosen = in_clause[0]
    return chosen[2], " ".join(tokens[chosen[0] : chosen[1]])
