"""Sensor runs against the scene they came from: success, time and memory of `--cloud`/`--depth`.

    python benchmarks/bench_cloud.py [--scene diner] [--target spatula] [--skip-memory]

1. The scene run (`gracec rules/sec.grace --scene S`): top-10 executed success.
2. `--cloud`: the fused cloud of the same perception saved as NPZ, the target the cluster nearest
   its true position; the grasps (world frame) executed back in the scene.
3. `--depth`: one simulated camera's 16-bit depth PNG, intrinsics JSON, mask PNG and pose file;
   the grasps executed back in the scene.
4. Time of a `--cloud` run on that cloud (about 200,000 points) after imports, wall and CPU.
5. Peak memory of a fresh process running `--cloud` on 2,000,000+ points (the cloud repeated
   with jitter), against a scene run's peak.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import torch

from gracelang.runner import Display, RunRequest, SensorRequest, run_job, run_sensor_job, stages
from gracelang.sensor import SensorInput
from gracelang.sim import build_world, perceive
from gracelang.sim.export import save_cloud, save_depth

sys.path.insert(0, str(Path(__file__).parent))
from _machine import machine

ROOT = Path(__file__).resolve().parents[1]
RULES = ROOT / "rules" / "sec.grace"


def execute_top(world, result, report, target: str, top: int = 10) -> tuple[int, int]:  # type: ignore[no-untyped-def]
    """(successes, executed) of the best `top` grasps whose first priority holds, executed by
    the pipeline's stages (trial seeds 0, 1, ...)."""
    display = Display(quiet=True)
    try:
        eligible = stages.eligible_grasps(result, top, report)
    except stages.NoGrasp:
        return 0, 0
    stages.execute_grasps(display, report, world, result, eligible, 0, target)
    return report.successes, len(report.executed)


def peak_memory(cloud: Path, near: str, folder: Path) -> float:
    """[GB] peak resident memory of a fresh process doing one `--cloud` run."""
    code = (
        "import resource, sys\n"
        "from gracelang.cli import main\n"
        f"code = main([{str(RULES)!r}, '--cloud', {str(cloud)!r}, '--near', {near!r}, "
        f"'--out', {str(folder)!r}], open('/dev/null', 'w'), open('/dev/null', 'w'))\n"
        "print(code, resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    ).stdout.split()
    if out[0] != "0":
        raise RuntimeError(f"the 2M-point run exited {out[0]}")
    return int(out[1]) / 1024**2


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scene", default="diner")
    parser.add_argument("--target", default="spatula")
    parser.add_argument("--camera", type=int, default=1, help="which default camera for --depth")
    parser.add_argument("--skip-memory", action="store_true")
    args = parser.parse_args()
    torch.set_num_threads(1)  # as the CLI runs (gracelang.cli.common.one_torch_thread)
    print(f"machine: {machine()}")
    tmp = Path(tempfile.mkdtemp(prefix="bench_cloud_"))
    scene_run = run_job(
        RunRequest(RULES, args.scene, args.target, out=tmp / "scene", render=False),
        Display(quiet=True),
    ).report
    print(f"scene run ({args.scene}/{args.target}): {scene_run.successes}/10 top-10 success")

    world = build_world(args.scene)
    position = world.object_pose(args.target)[:3, 3]
    near = ",".join(f"{v:.4f}" for v in position)
    perception = perceive(world, target=args.target)
    cloud, _ = save_cloud(perception, tmp / "cloud.npz", args.target)
    base = world.scene.robot.T_world_base
    sensor = SensorInput(cloud=cloud, near=tuple(position), T_world_base=base)
    request = SensorRequest(RULES, sensor, out=tmp / "cloud_run", render=False)
    outcome = run_sensor_job(request, Display(quiet=True))
    ok, n = execute_top(world, outcome.result, outcome.report, args.target)
    points = outcome.report.sensor["points_read"]  # type: ignore[index]
    print(f"--cloud ({points} points, {outcome.report.target}): {ok}/10 ({n} executed)")

    files = save_depth(world, perception.cameras[args.camera], tmp / "depth", args.target)
    from gracelang.io.clouds import read_pose

    sensor_d = SensorInput(
        depth=files["depth"],
        intrinsics=files["intrinsics"],
        mask=files["mask"],
        T_world_base=base,
        T_world_camera=read_pose(str(files["camera_pose"]), "--camera-pose"),
    )
    outcome_d = run_sensor_job(
        SensorRequest(RULES, sensor_d, out=tmp / "depth_run"), Display(quiet=True)
    )
    ok_d, n_d = execute_top(world, outcome_d.result, outcome_d.report, args.target)
    points_d = outcome_d.report.sensor["target_points"]  # type: ignore[index]
    print(f"--depth (camera {args.camera}, {points_d} target points): {ok_d}/10 ({n_d} executed)")

    wall, cpu = time.perf_counter(), time.process_time()
    timed = run_sensor_job(
        SensorRequest(RULES, sensor, out=tmp / "timed"), Display(quiet=True)
    ).report
    wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
    stages = ", ".join(f"{k} {v:.2f}" for k, v in timed.timings.items())
    print(f"--cloud {points} points after imports: {wall:.2f} s wall, {cpu:.2f} s CPU ({stages})")

    if not args.skip_memory:
        base = np.load(cloud)["points"]
        rng = np.random.default_rng(0)
        copies = int(np.ceil(2_000_000 / len(base)))
        big = np.concatenate([base + rng.normal(0, 0.001, base.shape) for _ in range(copies)])
        np.save(tmp / "big.npy", big)
        del big
        gb = peak_memory(tmp / "big.npy", near, tmp / "big_run")
        print(f"--cloud {copies * len(base)} points: peak memory {gb:.2f} GB (fresh process)")
    world.close()


if __name__ == "__main__":
    main()
