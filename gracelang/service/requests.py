"""The grasp service's requests: JSON checked into typed parts, paths kept inside the rules folder.

A request may name files (a rules file, a scene file) and its rules text may `use` others; all
of them must lie under the service's rules folder once resolved (symbolic links and `..`
included). `confined_uses` follows every `use` of the text before the compiler sees it,
reading only files it has already found inside the folder, so no diagnostic can ever quote a
line of a file outside it. Format: docs/service.md.
"""

from __future__ import annotations

import hashlib
import os
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

from gracelang.compiler.frontend import use_paths
from gracelang.errors import GraceError
from gracelang.robots import DEFAULT_ROBOT

BUILTIN_SCENES = ("shelf", "diner", "box", "bowl")


class RequestError(GraceError):
    """A request the service cannot take: malformed, or naming what it may not read."""


class LimitError(RequestError):
    """A well-formed request that asks for more than the service's caps allow."""


@dataclass(frozen=True)
class RulesSource:
    """The rules text, the name diagnostics show it under and the folder its `use`s start in."""

    text: str
    shown: str
    base_dir: Path

    @property
    def key(self) -> str:
        """Cache key: the text's hash and where its `use`s resolve."""
        return hashlib.sha256(f"{self.base_dir}\0{self.text}".encode()).hexdigest()


@dataclass(frozen=True)
class CloudSpec:
    """A context from arrays: the cloud (N, 3) [m], which points are the target, the base."""

    points: np.ndarray  # (N, 3) [m] world
    target_mask: np.ndarray  # (N,) bool
    T_world_base: np.ndarray  # (4, 4)
    normals: np.ndarray | None = None  # (N, 3) unit; entries off the target are ignored
    part_labels: np.ndarray | None = None  # (N,) int; entries off the target are ignored
    part_names: tuple[str, ...] = ()
    object_kind: str | None = None
    task: str | None = None
    robot: str = DEFAULT_ROBOT  # a shipped robot's name: the arm and hand the criteria model

    @property
    def key(self) -> str:
        h = hashlib.sha256()
        for a in (self.points, self.target_mask, self.T_world_base, self.normals, self.part_labels):
            h.update(b"-" if a is None else np.ascontiguousarray(a).tobytes())
        h.update(repr((self.part_names, self.object_kind, self.task, self.robot)).encode())
        return h.hexdigest()


@dataclass(frozen=True)
class SceneSpec:
    scene: str  # built-in name, or a resolved path inside the rules folder
    target: str | None = None
    robot: str = DEFAULT_ROBOT  # a shipped robot's name: perceived, judged and planned for


ContextSpec = CloudSpec | SceneSpec


@dataclass(frozen=True)
class GraspRequest:
    rules: RulesSource
    contexts: tuple[ContextSpec, ...]  # one, or a batch: one answer each, in order
    method: str | None = None
    overrides: dict[str, Any] = field(default_factory=dict)  # seed, deadline included, unchecked
    batch: bool = False  # `targets` or `clouds`: the answer is a list of results
    trajectories: int = 0  # the best N grasps' arm motions, planned in the scene's world


def parse_request(
    body: Any, root: Path, max_batch: int = 16, max_trajectories: int = 10
) -> GraspRequest:
    """Check the decoded JSON `body` of a request against the format; files under `root`; a
    batch of at most `max_batch` targets or clouds; at most `max_trajectories` motions."""
    if not isinstance(body, dict):
        raise RequestError("the request must be a JSON object")
    keys = {"rules", "context", "method", "overrides", "seed", "deadline", "trajectories"}
    unknown = set(body) - keys
    if unknown:
        raise RequestError(f"unknown request keys {sorted(unknown)}; see docs/service.md")
    overrides = body.get("overrides", {})
    if not isinstance(overrides, dict):
        raise RequestError("'overrides' must be an object of method parameters")
    for key in ("seed", "deadline"):
        if key in body:
            overrides = {**overrides, key: body[key]}
    method = body.get("method")
    if method is not None and not isinstance(method, str):
        raise RequestError("'method' must be a string, e.g. \"grace\"")
    contexts, batch = _contexts(body.get("context"), root, max_batch)
    trajectories = _trajectories(body.get("trajectories", 0), contexts, max_trajectories)
    rules = _rules(body.get("rules"), root)
    return GraspRequest(rules, contexts, method, overrides, batch, trajectories)


def _trajectories(value: Any, contexts: tuple[ContextSpec, ...], cap: int) -> int:
    """How many of each context's best grasps get a planned motion: scenes only (a cloud has
    no world to plan in), at most `cap`."""
    if isinstance(value, bool) or not isinstance(value, int) or value < 0:
        raise RequestError("'trajectories' must be a whole number >= 0 (best grasps to plan)")
    if value and any(isinstance(c, CloudSpec) for c in contexts):
        raise RequestError(
            "'trajectories' needs a scene context: a cloud has no world to plan the arm in"
        )
    if value > cap:
        raise LimitError(
            f"trajectories = {value} is over the service's cap of {cap} "
            "(gracec serve --limits trajectories=N)"
        )
    return value


def context_key(spec: ContextSpec) -> Any:
    """What the service caches a context under."""
    return spec.key if isinstance(spec, CloudSpec) else spec


def confine(root: Path, name: str, what: str) -> Path:
    """`root / name` resolved; a RequestError unless it lies inside `root`."""
    if not isinstance(name, str) or not name or "\x00" in name:
        raise RequestError(f"{what} must be a non-empty path string")
    path = (root / name).resolve()
    if not path.is_relative_to(root):
        raise RequestError(f"{what} {name!r} is outside the service's rules folder")
    return path


def confined_uses(text: str, shown: str, base_dir: Path, root: Path) -> None:
    """Raise unless every file `text` uses, directly or through others, lies under `root`."""
    stack = [(text, shown, base_dir)]
    seen: set[Path] = set()
    while stack:
        text, shown, base = stack.pop()
        for value, line in use_paths(text, shown):
            if not value.strip() or "\x00" in value:
                continue  # the compiler reports it without reading anything
            path = (base / value).resolve()
            if not path.is_relative_to(root):
                raise RequestError(
                    f"{shown}:{line}: 'use \"{value}\"' reaches outside the "
                    "service's rules folder; a request may only use files inside it"
                )
            if path in seen or not path.is_file():
                continue  # a missing file: the compiler reports it (a path inside the folder)
            seen.add(path)
            used = path.read_text(encoding="utf-8", errors="replace")
            stack.append((used, os.path.relpath(path, root), path.parent))


def _rules(value: Any, root: Path) -> RulesSource:
    if isinstance(value, str):
        value = {"path": value}
    if not isinstance(value, dict) or len(set(value) & {"path", "text"}) != 1:
        raise RequestError('\'rules\' must be {"path": ...} or {"text": ...}')
    if "path" in value:
        path = confine(root, value["path"], "rules path")
        if not path.is_file():
            raise RequestError(f"no rules file {value['path']!r} in the service's rules folder")
        text = path.read_text(encoding="utf-8", errors="replace")
        source = RulesSource(text, os.path.relpath(path, root), path.parent)
    else:
        if not isinstance(value["text"], str):
            raise RequestError("'rules.text' must be a string")
        source = RulesSource(value["text"], "<request>", root)
    confined_uses(source.text, source.shown, source.base_dir, root)
    return source


CONTEXT_FORMS = (
    '\'context\' must be {"scene": ..., ["target": ...]}, {"scene": ..., "targets": [...]}, '
    '{"cloud": {...}} or {"clouds": [{...}, ...]}, each with an optional "robot"'
)


def _contexts(value: Any, root: Path, max_batch: int) -> tuple[tuple[ContextSpec, ...], bool]:
    """The request's contexts and whether it is a batch (`targets`, `clouds`)."""
    if not isinstance(value, dict) or len(set(value) & {"scene", "cloud", "clouds"}) != 1:
        raise RequestError(CONTEXT_FORMS)
    unknown = set(value) - {"scene", "target", "targets", "cloud", "clouds", "robot"}
    if (
        unknown
        or ("target" in value and "targets" in value)
        or ("scene" not in value and ({"target", "targets"} & set(value)))
    ):
        raise RequestError(CONTEXT_FORMS)
    batch = "targets" in value or "clouds" in value
    robot = _robot(value.get("robot"))
    items: list[Any] = [value.get("target")] if "scene" in value else [value.get("cloud")]
    if batch:
        items = value["targets"] if "scene" in value else value["clouds"]
        if not isinstance(items, list) or not items:
            key = "targets" if "scene" in value else "clouds"
            raise RequestError(f"'context.{key}' must be a non-empty list")
        if len(items) > max_batch:
            raise LimitError(
                f"the batch has {len(items)} contexts; the service's cap is batch = {max_batch} "
                "(gracec serve --limits batch=N)"
            )
    if "scene" in value:
        scene = value["scene"]
        if not isinstance(scene, str):
            raise RequestError("'context.scene' must be a scene name or file")
        if scene not in BUILTIN_SCENES:
            scene = str(confine(root, scene, "scene file"))
        for target in items:
            if target is not None and not isinstance(target, str):
                raise RequestError("'context.target' and each of 'targets' must be a name")
        return tuple(SceneSpec(scene, t, robot) for t in items), batch
    return tuple(replace(_cloud(c), robot=robot) for c in items), batch


def _robot(value: Any) -> str:
    """`context.robot`: a shipped robot's name (a description file would be a path on the
    service's machine, which a request may not name)."""
    from gracelang.robots import shipped_names

    if value is None:
        return DEFAULT_ROBOT
    names = shipped_names()
    if not isinstance(value, str) or value not in names:
        raise RequestError(
            f"'context.robot' must be one of the shipped robots {names}, not {value!r}"
        )
    return value


def _cloud(cloud: Any) -> CloudSpec:
    if not isinstance(cloud, dict):
        raise RequestError("'context.cloud' must be an object")
    points = _array(cloud, "points", np.float64, (-1, 3))
    mask = _array(cloud, "target_mask", bool, (len(points),))
    normals = _optional_array(cloud, "normals", np.float64, (len(points), 3))
    labels = _optional_array(cloud, "part_labels", np.int64, (len(points),))
    T = _optional_array(cloud, "T_world_base", np.float64, (4, 4))
    names = cloud.get("part_names", [])
    if not isinstance(names, list) or not all(isinstance(n, str) for n in names):
        raise RequestError("'cloud.part_names' must be a list of strings")
    for key in ("object_kind", "task"):
        if cloud.get(key) is not None and not isinstance(cloud[key], str):
            raise RequestError(f"'cloud.{key}' must be a string")
    if not mask.any():
        raise RequestError("'cloud.target_mask' marks no point as the target")
    return CloudSpec(
        points,
        mask,
        np.eye(4) if T is None else T,
        normals,
        labels,
        tuple(names),
        cloud.get("object_kind"),
        cloud.get("task"),
    )


def _optional_array(cloud: dict, key: str, dtype: Any, shape: tuple[int, ...]) -> np.ndarray | None:
    return None if cloud.get(key) is None else _array(cloud, key, dtype, shape)


def _array(cloud: dict, key: str, dtype: Any, shape: tuple[int, ...]) -> np.ndarray:
    if key not in cloud or cloud[key] is None:
        raise RequestError(f"'cloud.{key}' is missing")
    try:
        array = np.asarray(cloud[key], dtype=dtype)
    except (TypeError, ValueError) as e:
        raise RequestError(f"'cloud.{key}' is not an array of numbers: {e}") from e
    fits = array.ndim == len(shape) and all(
        s in (-1, n) for s, n in zip(shape, array.shape, strict=False)
    )
    if not fits:
        want = " x ".join("N" if s == -1 else str(s) for s in shape)
        raise RequestError(f"'cloud.{key}' must have shape ({want}), got {array.shape}")
    return array
