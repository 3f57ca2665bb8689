"""The sensor flags of `gracec run` (`--cloud`, `--depth`, ...) and the run without a simulator.

Bad sensor input (a missing key, NaN rows, an empty mask, a cloud in millimetres) exits 2 with
a message naming the file; nothing of the run folder is left behind.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TextIO

from gracelang.cli.registry import EXIT_OK, EXIT_USAGE


def add_sensor_arguments(parser: argparse.ArgumentParser) -> None:
    g = parser.add_argument_group("sensor input (instead of --scene; nothing is executed)")
    g.add_argument("--cloud", help="point cloud file: .ply, .pcd, .npy or .npz")
    g.add_argument("--depth", help="depth image (.png in depth_scale units, or .npy in metres)")
    g.add_argument("--intrinsics", help="JSON with fx, fy, cx, cy (or K), optional depth_scale")
    g.add_argument("--color", help="colour image registered to --depth (for the picture)")
    g.add_argument(
        "--mask",
        help="the target: a mask image for --depth, an .npy of per-point labels for --cloud",
    )
    g.add_argument("--crop", help="the target inside a box: xmin,ymin,zmin,xmax,ymax,zmax [m]")
    g.add_argument("--near", help="the target: the cluster nearest x,y,z [m]")
    g.add_argument(
        "--base",
        help="robot base pose in the world: x,y,z,yaw or a 4x4 file (write --base=-0.2,... "
        "when the first number is negative)",
    )
    g.add_argument(
        "--camera-pose",
        help="pose of the cloud's (camera's) frame in the world: x,y,z,yaw or 4x4 file",
    )
    g.add_argument("--units", choices=("m", "mm"), default="m", help="units of the cloud file")
    g.add_argument("--drop-nan", action="store_true", help="drop NaN rows instead of refusing")


def run_sensor(args: argparse.Namespace, overrides: dict, out: TextIO, err: TextIO) -> int:
    """Optimize on a sensor cloud and write the run folder; bad input exits 2."""
    from gracelang.cli.common import one_torch_thread
    from gracelang.explanation.summary import summary_table
    from gracelang.runner import Display, SensorRequest, run_sensor_job
    from gracelang.sensor import SensorInputError, sensor_input

    one_torch_thread()
    try:
        request = SensorRequest(
            rules=Path(args.rules),
            sensor=sensor_input(
                cloud=args.cloud,
                depth=args.depth,
                intrinsics=args.intrinsics,
                color=args.color,
                mask=args.mask,
                crop=args.crop,
                near=args.near,
                base=args.base,
                camera_pose=args.camera_pose,
                units=args.units,
                drop_nan=args.drop_nan,
            ),
            say=args.say,
            method=args.method,
            overrides=overrides,
            out=Path(args.out) if args.out else None,
        )
        outcome = run_sensor_job(request, Display(err))
    except SensorInputError as e:
        print(f"gracec: error: {e}", file=err)
        return EXIT_USAGE
    print(summary_table(outcome.report, outcome.result), file=out)
    print(f"run folder: {outcome.folder}", file=out)
    return EXIT_OK
