"""An executed grasp's arm motion in the run folder: `trajectories/rank-NNN.json` (gracelang's
trajectory record) and `trajectories/rank-NNN-ros.yaml` (a ROS 2 JointTrajectory message);
docs/trajectories.md describes both."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import TYPE_CHECKING, Any

from gracelang.artifacts.folder import RunFolder
from gracelang.artifacts.run_report import RunReport

# plain words YAML 1.1 reads as booleans or null, so never written unquoted
YAML_WORDS = frozenset({"y", "n", "yes", "no", "on", "off", "true", "false", "null"})

if TYPE_CHECKING:
    from gracelang.sim.motion.trajectory import Trajectory


def save_trajectory(
    folder: RunFolder, report: RunReport, rank: int, trajectory: Trajectory
) -> Path:
    """Write the grasp of `rank`'s trajectory and its ROS export, listed in the report's files
    as `trajectory RANK` and `trajectory RANK (ros)`. Returns the JSON file's path."""
    stem = f"trajectories/rank-{rank:03d}"
    path = folder.path(f"{stem}.json")
    path.write_text(json.dumps(trajectory.to_json()) + "\n", encoding="utf-8")
    ros = folder.path(f"{stem}-ros.yaml")
    ros.write_text(ros_yaml(trajectory.joint_trajectory()), "utf-8")
    report.files[f"trajectory {rank}"] = folder.published(path)
    report.files[f"trajectory {rank} (ros)"] = folder.published(ros)
    return path


def ros_yaml(message: dict[str, Any]) -> str:
    """A message as YAML: its keys in block style, a list of mappings one flow-style item a line
    (a point of a JointTrajectory), everything else in flow style. PyYAML's emitter takes about
    0.25 s for a 500-point trajectory, this about 20 ms; the text loads with any YAML reader as the
    same message (floats keep a '.' and a signed exponent, as YAML 1.1 needs)."""
    lines = []
    for key, value in message.items():
        if isinstance(value, list) and value and all(isinstance(v, dict) for v in value):
            lines.append(f"{_key(key)}:")
            lines += [f"- {_flow(item)}" for item in value]
        else:
            lines.append(f"{_key(key)}: {_flow(value)}")
    return "\n".join(lines) + "\n"


def _flow(value: Any) -> str:
    if isinstance(value, dict):
        return "{" + ", ".join(f"{_key(k)}: {_flow(v)}" for k, v in value.items()) + "}"
    if isinstance(value, list | tuple):
        return "[" + ", ".join(_flow(v) for v in value) + "]"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        return _float(value)
    if isinstance(value, str):
        return json.dumps(value)  # a double-quoted YAML scalar
    raise TypeError(f"no YAML for {type(value).__name__} {value!r}")


def _key(name: str) -> str:
    """A message field's name as written (a lower-case identifier), anything else quoted."""
    plain = name.isidentifier() and name.islower() and name not in YAML_WORDS
    return name if plain else json.dumps(name)


def _float(x: float) -> str:
    if not math.isfinite(x):
        raise ValueError(f"a trajectory holds {x}, not a finite number")
    text = repr(x)
    if "e" in text and "." not in text.split("e")[0]:
        mantissa, exponent = text.split("e")
        text = f"{mantissa}.0e{exponent}"
    return text
