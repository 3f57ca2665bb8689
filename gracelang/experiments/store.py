"""Append-only JSONL results: one line per finished trial, flushed as it finishes.

An interrupted sweep loses at most the trials that were running; rerunning it reads the file,
skips every key already there and runs the rest. A line cut short by a crash is ignored (and
the trial runs again). When a key appears twice (a failed trial retried), the last line wins.
"""

from __future__ import annotations

import json
import os
import warnings
from collections.abc import Iterable
from pathlib import Path

from gracelang.experiments.trial import FAILED, NOT_EXECUTED, GraspRecord, TrialRow

RESULTS = "results.jsonl"


class ResultStore:
    """The results file of one experiment folder."""

    def __init__(self, folder: str | Path) -> None:
        self.folder = Path(folder)
        self.path = self.folder / RESULTS

    def rows(self) -> dict[str, TrialRow]:
        """Every recorded trial by key (the last line of a key wins)."""
        found: dict[str, TrialRow] = {}
        if not self.path.exists():
            return found
        with self.path.open(encoding="utf-8") as f:
            for number, line in enumerate(f, start=1):
                row = _parse(line, self.path, number)
                if row is not None:
                    found[row.key] = row
        return found

    def pending(self, keys: Iterable[str], retry_failed: bool = False) -> list[str]:
        """The keys that still have to run, in the given order."""
        done = self.rows()
        return [k for k in keys if k not in done or (retry_failed and done[k].status == FAILED)]

    def append(self, row: TrialRow) -> None:
        """Write one row and push it to disk before returning (a crash after it keeps it)."""
        self.folder.mkdir(parents=True, exist_ok=True)
        _repair_tail(self.path)
        with self.path.open("a", encoding="utf-8") as f:
            f.write(row.to_json() + "\n")
            f.flush()
            os.fsync(f.fileno())


def _parse(line: str, path: Path, number: int) -> TrialRow | None:
    line = line.strip()
    if not line:
        return None
    try:
        return TrialRow.from_dict(json.loads(line))
    except (json.JSONDecodeError, TypeError, KeyError) as e:
        warnings.warn(f"{path}:{number}: unreadable row skipped ({e})", stacklevel=3)
        return None


def _repair_tail(path: Path) -> None:
    """End the file with a newline, so a line cut short by a crash stays a line of its own."""
    if not path.exists() or path.stat().st_size == 0:
        return
    with path.open("rb+") as f:
        f.seek(-1, os.SEEK_END)
        if f.read(1) != b"\n":
            f.write(b"\n")


GRASP_COLUMNS = (
    "key",
    "experiment",
    "method",
    "optimizer",
    "scene",
    "target",
    "seed",
    "status",
    "rank",
    "utility",
    "level_satisfied",
    "executed",
    "success",
    "firm",
    "category",
    "detail",
    "rise",
    "rotation",  # [rad] in the grip (gracelang.sim.grip)
    "slip",  # [m] in the grip
    "optimize_s",
    "trial_s",
)


def write_grasps_csv(rows: Iterable[TrialRow], path: str | Path) -> Path:
    """One line per ranked grasp (a failed trial: one line without grasp), `p_<criterion>` too;
    where the engines judged the grasps, `<engine>_held` and `<engine>_firm` of each engine,
    `disagreement` and `pad_depth` [m] last."""
    import csv

    rows = list(rows)
    criteria = list(dict.fromkeys(c for r in rows for g in r.grasps for c in g.probabilities))
    engines = list(dict.fromkeys(e.engine for r in rows for g in r.grasps for e in g.engines))
    judged = [f"{e}_{what}" for e in engines for what in ("held", "firm")]
    judged += ["disagreement", "pad_depth"] if engines else []
    path = Path(path)
    with path.open("w", newline="", encoding="utf-8") as f:
        writer = csv.writer(f)
        writer.writerow([*GRASP_COLUMNS, *(f"p_{c}" for c in criteria), *judged])
        for r in rows:
            head = [r.key, r.experiment, r.method, r.optimizer, r.scene, r.target, r.seed, r.status]
            times = [r.timings.get("optimize", ""), r.timings.get("trial", "")]
            if not r.grasps:
                category = FAILED if r.status == FAILED else NOT_EXECUTED
                detail = r.error or r.no_grasp_reason or ""
                blank = ["", "", ""]
                writer.writerow(
                    [*head, *blank, False, False, False, category, detail, *blank, *times]
                )
            for g in r.grasps:
                writer.writerow(
                    [
                        *head,
                        g.rank,
                        g.utility,
                        g.level_satisfied,
                        g.executed,
                        g.success,
                        g.firm,
                        g.category,
                        g.detail,
                        *("" if v is None else v for v in (g.rise, g.rotation, g.slip)),
                        *times,
                        *(g.probabilities.get(c, "") for c in criteria),
                        *(_judged(g, engines) if engines else ()),
                    ]
                )
    return path


def _judged(g: GraspRecord, engines: list[str]) -> list[object]:
    """The engines' columns of one grasp (blank where an engine did not judge it)."""
    verdicts = {e.engine: e for e in g.engines}
    cells: list[object] = []
    for engine in engines:
        v = verdicts.get(engine)
        cells += ["", ""] if v is None else [v.success, v.firm]
    depth = "" if g.pad_depth is None else g.pad_depth
    return [*cells, g.disagreement or "", depth]
