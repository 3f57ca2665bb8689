"""Executing grasps in worker processes gives the outcomes of executing them here, and the
main job's seed-0 run on the shelf keeps the grasps and outcomes it had before the speed-ups."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from gracelang.runner import RunRequest, run_job
from gracelang.runner.executing import Executor, default_workers

ROOT = Path(__file__).parents[2]
REFERENCE = Path(__file__).parent / "fixtures" / "handover_shelf_seed0.json"


def test_workers_only_for_enough_trials_and_free_cores(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr("os.cpu_count", lambda: 2)
    monkeypatch.setattr("os.getloadavg", lambda: (1.8, 1.8, 1.8))
    assert default_workers(10) == 2
    assert default_workers(2) == 1  # too few trials to pay for starting a worker
    monkeypatch.setattr("os.getloadavg", lambda: (6.0, 6.0, 6.0))
    assert default_workers(10) == 1  # oversubscribed: workers would only add their start


@pytest.mark.slow
def test_seed0_shelf_handover_same_grasps_and_outcomes(tmp_path: Path) -> None:
    """`make_by` in the fixture: the serial, all-pairs version's run; here with two workers."""
    reference = json.loads(REFERENCE.read_text())
    request = RunRequest(
        rules=ROOT / "rules" / "handover.grace",
        scene="shelf",
        overrides={"seed": 0},
        out=tmp_path,
        render=False,
        workers=2,
    )
    outcome = run_job(request)
    assert outcome.result is not None
    # the region criterion now agrees with the old one to ~1e-10 (test_region_reference), which
    # moves the optimized grasps by ~1e-10 and U by ~1e-9: far inside these tolerances
    np.testing.assert_allclose(
        outcome.result.grasps[:10].numpy(), np.array(reference["transforms"]), atol=1e-7
    )
    np.testing.assert_allclose(outcome.result.utility[:10], reference["utility"], atol=1e-7)
    executed = [
        {"rank": e.rank, "utility": e.utility, "success": e.success, "category": e.category,
         "detail": e.detail}
        for e in outcome.report.executed
    ]  # fmt: skip
    # the details now go on with the distance moved and the motion: "lifted and held: moved ..."
    assert [(e["rank"], e["category"], e["detail"].split(":")[0]) for e in executed] == [
        (e["rank"], e["category"], e["detail"]) for e in reference["executed"]
    ]


@pytest.mark.slow
def test_workers_give_the_outcomes_of_this_process() -> None:
    from gracelang import sim

    scene = sim.load_scene("shelf")
    with sim.build_world(scene) as world:
        centre = world.object_pose(scene.target)[:3, 3]
        grasps = []
        for dz in (0.0, 0.02, 0.3):  # side grasps on the mug, and one far above it
            T = np.eye(4)
            T[:3, :3] = [[0, 0, 1], [1, 0, 0], [0, 1, 0]]  # approach along world +x
            T[:3, 3] = centre + np.array([-0.1, 0.0, dz])
            grasps.append(T)
        serial = Executor.start(scene, 0, workers=1)
        parallel = Executor.start(scene, 0, workers=2)
        try:
            seeds = [3, 4, 5]
            here = serial.run(world, grasps, scene.target, seeds, lambda n, o: None)
            there = parallel.run(world, grasps, scene.target, seeds, lambda n, o: None)
        finally:
            parallel.close()
    assert [(o.category, o.detail) for o in here] == [(o.category, o.detail) for o in there]
