"""Execute the chosen grasps, in this process or spread over worker processes.

Every trial starts from a fresh build of the settled world (`World.reset`), seeded by its own
index, so a worker that builds the same scene with the same seed gives the same outcome as this
process would: the job's outcomes do not depend on the number of workers (tested). Workers are
started the way `gracelang.experiments.executors` starts its trial pool (spawn context: fork
and PyBullet/torch threads do not mix); each builds its world once and keeps it for the grasps
it is handed, and this process executes trials too. They are started before perception and
optimization, so that their imports and world builds overlap with that work.
"""

from __future__ import annotations

import multiprocessing
import os
from collections.abc import Callable, Sequence
from concurrent.futures import Future, ProcessPoolExecutor
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from gracelang.robots import DEFAULT_ROBOT

if TYPE_CHECKING:
    from gracelang.scenes import Scene
    from gracelang.sim import TrialOutcome, World

_WORLDS: dict[tuple[str, int, str], World] = {}  # a worker's built worlds: (scene, seed, robot)


TRIALS_PER_WORKER = 3  # a worker's start (imports, world build: ~1.2 s CPU) ≈ 3 trials


def default_workers(trials: int) -> int:
    """Workers for the command line: one per core while the machine is not oversubscribed, and
    only as many as `trials` keeps busy for TRIALS_PER_WORKER trials each; else 1 (here).

    Oversubscribed: a 1-minute load average of cores + 0.5 or more. A helper's start (imports,
    a world build) only pays back when a core is free for it; on a busy machine it adds CPU time
    and the job runs slower than here alone (docs/performance.md has the figures).
    """
    cores = os.cpu_count() or 1
    if os.getloadavg()[0] >= cores + 0.5:
        return 1
    workers = min(cores, trials // TRIALS_PER_WORKER)
    return workers if workers >= 2 else 1


@dataclass
class Executor:
    """Runs trials on `scene` built with `seed` and `robot`: in `world` here, or on a pool if
    started."""

    scene: Scene
    seed: int
    pool: ProcessPoolExecutor | None = None
    extraction: str = "extract"  # how the object is taken away (gracelang.sim.extraction)
    motion: str = "kinematic"  # set along the checked path, or tracked by the motors
    robot: str = DEFAULT_ROBOT  # a shipped robot's name or a description file (gracelang.robots)

    @classmethod
    def start(
        cls,
        scene: Scene,
        seed: int,
        workers: int,
        extraction: str = "extract",
        motion: str = "kinematic",
        robot: str = DEFAULT_ROBOT,
    ) -> Executor:
        """With workers > 1, start workers - 1 helper processes now (this process is the
        last worker) and have each build its world."""
        if workers <= 1:
            return cls(scene, seed, extraction=extraction, motion=motion, robot=robot)
        context = multiprocessing.get_context("spawn")
        pool = ProcessPoolExecutor(workers - 1, mp_context=context)
        for _ in range(workers - 1):
            pool.submit(_warm, scene, seed, robot)
        return cls(scene, seed, pool, extraction, motion, robot)

    def run(
        self,
        world: World,
        grasps: Sequence[np.ndarray],
        target: str,
        seeds: Sequence[int],
        on_done: Callable[[int, TrialOutcome], None],
        hints: Sequence[np.ndarray | None] | None = None,
    ) -> list[TrialOutcome]:
        """Outcomes of the grasps (4, 4) in order; `on_done(n, outcome)` for each, in order
        (n counts from 1). `hints`: per grasp, the pre-grasp configuration the criteria judged
        (the executor's first IK seed), or None. The helpers take trials from the front, this
        process from the back (every trial not yet started), until they meet."""
        from gracelang.sim import execute_grasp

        hints = list(hints) if hints is not None else [None] * len(grasps)
        trials = list(zip(grasps, seeds, hints, strict=True))

        def here_now(j: int) -> TrialOutcome:
            T, seed, hint = trials[j]
            return execute_grasp(
                world,
                T,
                target,
                seed=seed,
                extraction=self.extraction,
                q_pre_hint=hint,
                motion=self.motion,
            )

        if self.pool is None:
            outcomes = []
            for j in range(len(trials)):
                outcomes.append(here_now(j))
                on_done(j + 1, outcomes[-1])
            return outcomes
        futures: list[Future] = [
            self.pool.submit(
                _execute,
                self.scene,
                self.seed,
                self.robot,
                np.asarray(T),
                target,
                seed,
                self.extraction,
                hint,
                self.motion,
            )
            for T, seed, hint in trials
        ]
        here: dict[int, TrialOutcome] = {}
        for j in reversed(range(len(trials))):
            if not futures[j].cancel():
                break  # a helper has it, and every trial before it
            here[j] = here_now(j)
        outcomes = []
        for j in range(len(trials)):
            if j not in here:
                try:
                    here[j] = futures[j].result()
                except Exception:  # a dead helper: the same trial here gives the same outcome
                    here[j] = here_now(j)
            outcomes.append(here[j])
            on_done(j + 1, here[j])
        return outcomes

    def close(self) -> None:
        if self.pool is not None:
            self.pool.shutdown(wait=False, cancel_futures=True)


def _world(scene: Scene, seed: int, robot: str) -> World:
    from gracelang.sim import build_world

    key = (scene.name, seed, robot)
    if key not in _WORLDS or not _WORLDS[key].is_open:
        _WORLDS[key] = build_world(scene, seed=seed, robot=robot)
    return _WORLDS[key]


def _warm(scene: Scene, seed: int, robot: str) -> None:
    from gracelang.sim.motion.timing import warm

    _world(scene, seed, robot)
    warm()  # the trajectories' timing library, before the first trial needs it


def _execute(
    scene: Scene,
    seed: int,
    robot: str,
    T: np.ndarray,
    target: str,
    trial_seed: int,
    extraction: str,
    hint: np.ndarray | None,
    motion: str,
) -> TrialOutcome:
    from gracelang.sim import execute_grasp

    return execute_grasp(
        _world(scene, seed, robot),
        T,
        target,
        seed=trial_seed,
        extraction=extraction,
        q_pre_hint=hint,
        motion=motion,
    )
