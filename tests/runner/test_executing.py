"""Executing grasps in worker processes gives the outcomes of executing them here, and the
main job's seed-0 run on the shelf keeps its pinned grasps and outcomes (see `seed0_testkit`)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import torch
from seed0_testkit import RULES, load_reference, perceived, perception_digest, request

from gracelang.compiler import compile_file
from gracelang.context import Context
from gracelang.runner import run_job
from gracelang.runner.executing import Executor, default_workers


def test_workers_only_for_enough_trials_and_free_cores(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr("os.cpu_count", lambda: 2)
    monkeypatch.setattr("os.getloadavg", lambda: (1.8, 1.8, 1.8))
    assert default_workers(10) == 2
    assert default_workers(2) == 1  # too few trials to pay for starting a worker
    monkeypatch.setattr("os.getloadavg", lambda: (6.0, 6.0, 6.0))
    assert default_workers(10) == 1  # oversubscribed: workers would only add their start


@pytest.fixture(scope="module")
def shelf() -> Context:
    return perceived()


@pytest.mark.slow
def test_seed0_shelf_pinned_grasps_keep_their_utilities(shelf: Context) -> None:
    """On any machine: the pinned grasps, scored afresh, get the utilities and levels the run
    gave them (the run's IK is warm-started, a fresh one is not: they agree to ~1e-6)."""
    reference = load_reference()
    T = torch.tensor(reference["transforms"], dtype=torch.float64)
    evaluation = compile_file(RULES).evaluate(T, shelf)
    np.testing.assert_allclose(evaluation.utility.numpy(), reference["utility"], atol=1e-5)
    assert evaluation.level_satisfied.tolist() == reference["level_satisfied"]


@pytest.mark.slow
def test_seed0_shelf_handover_same_grasps_and_outcomes(shelf: Context, tmp_path: Path) -> None:
    """`made_by` in the fixture: the serial run; here with two workers."""
    reference = load_reference()
    if perception_digest(shelf) != reference["perception_sha256"]:
        pytest.skip(
            "this machine perceives the seed-0 shelf with other last bits than the machine "
            "that made the pin, and the run's top ten follow those bits (seed0_testkit); the "
            "pinned grasps' utilities are checked on their own. Re-pin on the machine that "
            "runs CI: python tests/runner/make_seed0_fixture.py"
        )
    outcome = run_job(request(tmp_path, workers=2))
    assert outcome.result is not None
    np.testing.assert_allclose(
        outcome.result.grasps[:10].numpy(), np.array(reference["transforms"]), atol=1e-7
    )
    np.testing.assert_allclose(outcome.result.utility[:10], reference["utility"], atol=1e-7)
    # the details go on with the distance moved and the motion: "lifted and held: moved ..."
    assert [(e.rank, e.category, e.detail.split(":")[0]) for e in outcome.report.executed] == [
        (e["rank"], e["category"], e["detail"]) for e in reference["executed"]
    ]


@pytest.mark.slow
@pytest.mark.parametrize("motion", ["kinematic", "tracked"])
def test_workers_give_the_outcomes_of_this_process(motion: str) -> None:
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
        serial = Executor.start(scene, 0, workers=1, motion=motion)
        parallel = Executor.start(scene, 0, workers=2, motion=motion)
        try:
            seeds = [3, 4, 5]
            here = serial.run(world, grasps, scene.target, seeds, lambda n, o: None)
            there = parallel.run(world, grasps, scene.target, seeds, lambda n, o: None)
        finally:
            parallel.close()
    assert [(o.category, o.detail) for o in here] == [(o.category, o.detail) for o in there]
    # the motors followed the way in ("track") exactly when asked to, in both processes
    for o in here + there:
        assert ("track" in o.timings) == (motion == "tracked" and o.trajectory is not None)
