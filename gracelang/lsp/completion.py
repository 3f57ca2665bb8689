"""Completion from the text before the cursor, so that it works while the file does not parse.

The statement under the cursor (from the last keyword at a line start) is read with small
regexes, strings and comments blanked first: backend names after `criterion NAME =`, parameter
names (those not given yet) inside the argument list of a known backend or method, units after a
number given to a length or angle, values of booleans and of strings with choices, criterion
names after `priority K:`, after `and` and after `require`, methods after `optimize`, files after
`use "`, keywords at a line start, `and` and `when` after a criterion of a priority, `when` after
a declaration or a requirement; in a condition (after `when`): `task`, `kind` and `part`, the
known tasks, kinds or parts after `task = ` (and the others), `and` and `or` after a test.
Criterion names come from the text and from the last good parse (so the criteria of used files
are offered too).
"""

from __future__ import annotations

import re
from collections.abc import Iterable

from lsprotocol import types

from gracelang.lsp.context import KEYWORDS as CONTEXT_DOCS
from gracelang.lsp.context import SUBJECTS, subject_markdown, value_markdown, values_of
from gracelang.lsp.documents import Documents, Snapshot, uri_to_path
from gracelang.lsp.schemas import (
    backends,
    default_text,
    kind_text,
    methods,
    owner_title,
    param_markdown,
    schema_markdown,
    schema_of,
)
from gracelang.schema.params import Param
from gracelang.schema.units import units_of

KEYWORDS = ("hierarchy", "use", "criterion", "priority", "require", "optimize")
TRIGGERS = [".", "=", "(", ",", ":", " ", '"']

_STATEMENT = re.compile(r"^[ \t]*(?:hierarchy|use|criterion|priority|require|optimize)\b", re.M)
_STRING_OR_COMMENT = re.compile(r'"(?:[^"\\\n]|\\.)*("?)|#[^\n]*')
_NUMBER = r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?"
_BACKEND = re.compile(r"^\s*criterion\s+\w+\s*=\s*(?P<word>[\w.]*)$")
_METHOD = re.compile(r"^\s*optimize\s+(?P<word>\w*)$")
_CALL = re.compile(
    r"^\s*(?:criterion\s+\w+\s*=\s*(?P<backend>[\w.]+)|optimize\s+(?P<method>\w+))"
    r"\s*\((?P<args>[^()]*)$"
)
_PARAM_NAME = re.compile(r"^\s*(?P<word>\w*)$")
_UNIT = re.compile(rf"^\s*(?P<name>\w+)\s*=\s*{_NUMBER}\s*(?P<word>[A-Za-z_]*)$")
_VALUE = re.compile(r"^\s*(?P<name>\w+)\s*=\s*(?P<word>\w*)$")
_GIVEN = re.compile(r"(\w+)\s*=")
_MEMBER = rf"\w+(?:\s*>=\s*{_NUMBER})?"
_PRIORITY_NAME = re.compile(
    rf"^\s*(?:priority\s+\d+\s*:\s*(?:{_MEMBER}\s+and\s+)*|require\s+)(?P<word>\w*)$"
)
_PRIORITY_AND = re.compile(
    rf"^\s*priority\s+\d+\s*:\s*{_MEMBER}(?:\s+and\s+{_MEMBER})*\s+(?P<word>\w*)$"
)
_WHEN_ONLY = re.compile(
    rf"^\s*(?:require\s+{_MEMBER}|criterion\s+\w+\s*=\s*[\w.]+\s*\([^()]*\)(?:\s*>=\s*{_NUMBER})?)"
    r"\s+(?P<word>\w*)$"
)
_CONDITION = re.compile(r"\bwhen\b(?P<condition>[^#]*)$")
_SUBJECT = re.compile(r"(?:^|\band|\bor|\()\s*(?P<word>\w*)$")
_CONDITION_VALUE = re.compile(r"\b(?P<subject>\w+)\s*=\s*$")
_JOIN = re.compile(r'""\s*\)*\s+(?P<word>\w*)$')
_USE = re.compile(r'^\s*use\s+"(?P<word>[^"\n]*)$')
_LINE_START = re.compile(r"^[ \t]*(?P<word>\w*)$")
_DECLARED = re.compile(r"^[ \t]*criterion\s+(\w+)", re.M)
_PRIORITY_LINE = re.compile(
    r"^[ \t]*(?:priority\s+\d+\s*:|require\b)((?:(?!\bwhen\b)[^\n#])*)", re.M
)

Kind = types.CompletionItemKind


def completion(
    documents: Documents, uri: str, position: types.Position
) -> types.CompletionList | None:
    current = documents.get(uri)
    if current is None:
        return None
    offset = current.index.offset(position)
    text = current.text
    begin = max((m.start() for m in _STATEMENT.finditer(text, 0, offset)), default=0)
    statement = text[begin:offset]
    line = text[text.rfind("\n", 0, offset) + 1 : offset]
    if (use := _USE.match(statement)) is not None:
        return _done(current, offset, use["word"], _files(uri, use["word"]))
    clean = _blank(statement)
    if clean is None:  # inside a string or a comment
        return None
    following = _STATEMENT.search(text, offset)
    word, items = _items(
        documents, current, clean, line, text[offset : following and following.start()]
    )
    return _done(current, offset, word, items)


def _done(
    current: Snapshot, offset: int, word: str, items: Iterable[types.CompletionItem]
) -> types.CompletionList:
    """Items whose text replaces `word`, the text just before the cursor."""
    where = current.index.offset_range(offset - len(word), offset)
    listed = []
    for item in items:
        item.text_edit = types.TextEdit(where, item.insert_text or item.label)
        item.filter_text = item.filter_text or item.label
        listed.append(item)
    return types.CompletionList(is_incomplete=False, items=listed)


def _blank(statement: str) -> str | None:
    """The statement with strings as `""` and comments gone; None if it ends inside one."""
    found = list(_STRING_OR_COMMENT.finditer(statement))
    last = found[-1] if found else None
    if last is not None and last.end() == len(statement) and not last.group(1):
        return None  # an open string or a comment (whose group 1 is None)
    return _STRING_OR_COMMENT.sub(lambda m: '""' if m.group().startswith('"') else "", statement)


def _items(
    documents: Documents, current: Snapshot, clean: str, line: str, after: str
) -> tuple[str, list[types.CompletionItem]]:
    """The word being completed and the candidates, for the statement text before the cursor."""
    if (condition := _CONDITION.search(clean)) is not None:
        return _in_condition(condition["condition"])
    call = _CALL.match(clean)
    if call is not None:
        owner, in_optimize = call["method"] or call["backend"], call["method"] is not None
        return _in_call(owner, in_optimize, call["args"], after)
    if (m := _BACKEND.match(clean)) is not None:
        return m["word"], _backends()
    if (m := _METHOD.match(clean)) is not None:
        return m["word"], _methods()
    if (m := _PRIORITY_NAME.match(clean)) is not None:
        return m["word"], _criteria(documents, current, clean, m["word"])
    if (m := _LINE_START.match(line)) is not None:
        extra = ["and", "when"] if _PRIORITY_AND.match(clean) else []
        extra += ["when"] if _WHEN_ONLY.match(clean) else []
        return m["word"], [_keyword(k) for k in (*KEYWORDS, *extra)]
    if (m := _PRIORITY_AND.match(clean)) is not None:
        return m["word"], [_keyword("and"), _keyword("when")]
    if (m := _WHEN_ONLY.match(clean)) is not None:
        return m["word"], [_keyword("when")]
    return "", []


def _in_condition(condition: str) -> tuple[str, list[types.CompletionItem]]:
    """Candidates after `when`: subjects, the values of a subject, or `and` / `or`."""
    if (m := _CONDITION_VALUE.search(condition)) is not None:
        subject = m["subject"]
        return "", [
            types.CompletionItem(
                label=f'"{v}"',
                kind=Kind.EnumMember,
                detail=f"{subject}",
                documentation=_markdown(value_markdown(subject, v) or ""),
            )
            for v in values_of(subject)
        ]
    if (m := _JOIN.search(condition)) is not None:
        return m["word"], [_keyword("and"), _keyword("or", CONTEXT_DOCS["or"])]
    if (m := _SUBJECT.search(condition)) is not None:
        return m["word"], [
            types.CompletionItem(
                label=subject,
                kind=Kind.Field,
                detail="condition",
                documentation=_markdown(subject_markdown(subject) or ""),
                insert_text=f"{subject} = ",
                filter_text=subject,
            )
            for subject in SUBJECTS
        ]
    return "", []


def _in_call(
    owner: str, in_optimize: bool, args: str, after: str
) -> tuple[str, list[types.CompletionItem]]:
    schema = schema_of(owner, in_optimize)
    if schema is None:
        return "", []
    *given, segment = args.split(",")
    title = owner_title(owner, in_optimize)
    if (m := _PARAM_NAME.match(segment)) is not None:
        named = set(_GIVEN.findall(",".join(given))) | set(_GIVEN.findall(after.split(")")[0]))
        free = [p for p in schema.params if p.name not in named]
        return m["word"], [
            types.CompletionItem(
                label=p.name,
                kind=Kind.Property,
                detail=f"{kind_text(p)}, default {default_text(p)}",
                documentation=_markdown(param_markdown(p, title)),
                insert_text=f"{p.name} = ",
                filter_text=p.name,
                sort_text=f"{0 if p.required else 1}{i:03d}",
            )
            for i, p in enumerate(free)
        ]
    for pattern, values in ((_UNIT, _units), (_VALUE, _values)):
        if (m := pattern.match(segment)) is not None and (param := schema.param(m["name"])):
            return m["word"], values(param)
    return "", []


def _units(param: Param) -> list[types.CompletionItem]:
    """The units of a length or angle parameter (none for a dimensionless one)."""
    if param.dimension is None:
        return []
    units = units_of(param.dimension)
    return [types.CompletionItem(label=u, kind=Kind.Unit, detail=param.kind) for u in units]


def _values(param: Param) -> list[types.CompletionItem]:
    if param.kind == "boolean":
        return [_keyword("true"), _keyword("false")]
    return [types.CompletionItem(label=f'"{c}"', kind=Kind.EnumMember) for c in param.choices]


def _backends() -> list[types.CompletionItem]:
    lookup = backends()
    items = []
    for name in lookup.names():
        schema = lookup.schema(name)
        doc = schema.doc if schema else ""
        item = types.CompletionItem(label=name, kind=Kind.Class, detail=doc.split(". ")[0][:80])
        if schema is not None:
            item.documentation = _markdown(schema_markdown(schema, owner_title(name, False)))
        items.append(item)
    return items


def _methods() -> list[types.CompletionItem]:
    lookup = methods()
    items = []
    for name in lookup.names():
        schema = lookup.schema(name)
        doc = _markdown(schema_markdown(schema, owner_title(name, True))) if schema else None
        detail = schema.doc if schema else ""
        items.append(
            types.CompletionItem(label=name, kind=Kind.Function, detail=detail, documentation=doc)
        )
    return items


def _criteria(
    documents: Documents, current: Snapshot, clean: str, word: str
) -> list[types.CompletionItem]:
    """Declared criteria (in the text and in used files), those no priority uses first."""
    origin = {name: "this file" for name in _DECLARED.findall(current.text)}
    good = documents.parsed(current.uri)
    known = [*current.imported, *(good.imported if good is not None else [])]
    for imported in known:
        origin.setdefault(imported.decl.name.text, imported.path)
    here = set(re.findall(r"\w+", clean.split(":", 1)[-1])) - {word}  # named in this priority
    used = {w for names in _PRIORITY_LINE.findall(current.text) for w in re.findall(r"\w+", names)}
    return [
        types.CompletionItem(
            label=name,
            kind=Kind.Variable,
            detail=f"criterion, declared in {where}",
            sort_text=f"{int(name in used)}{name}",
        )
        for name, where in origin.items()
        if name not in here
    ]


def _files(uri: str, typed: str) -> list[types.CompletionItem]:
    """The `.grace` files in the folder `typed` points into (relative to the document)."""
    path, base_dir = uri_to_path(uri)
    folder = base_dir / typed.rsplit("/", 1)[0] if "/" in typed else base_dir
    try:
        found = sorted(p for p in folder.glob("*.grace") if p.is_file() and str(p) != path)
    except (OSError, ValueError):  # no such folder, or a name no file can have (a NUL)
        return []
    prefix = typed.rsplit("/", 1)[0] + "/" if "/" in typed else ""
    return [types.CompletionItem(label=prefix + p.name, kind=Kind.File) for p in found[:200]]


def _keyword(word: str, doc: str | None = None) -> types.CompletionItem:
    doc = doc or CONTEXT_DOCS.get(word)
    item = types.CompletionItem(label=word, kind=Kind.Keyword)
    if doc:
        item.documentation = _markdown(doc)
    return item


def _markdown(text: str) -> types.MarkupContent:
    return types.MarkupContent(kind=types.MarkupKind.Markdown, value=text)
