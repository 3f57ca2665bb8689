"""`gracec RULES.grace --scene NAME` (= `gracec run ...`): perceive, optimize, execute, report."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TextIO

from gracelang import shipped_rules
from gracelang.cli.common import (
    add_min_level,
    add_robot,
    check_min_level,
    executes,
    one_torch_thread,
    report_diagnostics,
)
from gracelang.cli.registry import EXIT_DIAGNOSTICS, EXIT_OK, EXIT_REFUSED, EXIT_USAGE, command
from gracelang.cli.sensor import add_sensor_arguments, run_sensor
from gracelang.compiler.frontend import analyze_file
from gracelang.io.catalog import FORMATS, WRITABLE
from gracelang.schema.check import check_values
from gracelang.schema.methods import METHODS, method_owner

# flag -> the method parameter it sets; checked against the method's schema like the file's
# `optimize` block (gracelang.schema.check)
OPTIMIZER_FLAGS = {
    "samples": "grasps drawn from the sampler (R)",
    "pool": "grasps drawn and scored once; the R lineages start from their best (0: off)",
    "pool_max": "the pool doubles up to this many while fewer than --top of it are feasible",
    "steps": "outer iterations (T)",
    "inner_steps": "gradient steps per child (K)",
    "seed": "random seed (default: 0)",
}


# gracelang.sim.extraction.EXTRACTIONS and sim.execute.MOTIONS, spelled out so that `run --help`
# starts without pybullet (tests/runner/test_extraction_option.py checks they agree)
EXTRACTIONS = ("extract", "lift")
MOTIONS = ("kinematic", "tracked")

# a run has no camera pose to write camera-frame formats (Contact-GraspNet) in
EXPORTS = tuple(name for name in WRITABLE if not FORMATS[name].camera_frame)


def _arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("rules", metavar="RULES.grace")
    parser.add_argument(
        "--scene",
        help="built-in scene (shelf, diner, box, bowl) or a path to a scene .toml file",
    )
    add_sensor_arguments(parser)
    parser.add_argument("--object", help="target object in the scene (default: the scene's)")
    parser.add_argument("--say", help='what the user wants, e.g. "hand over the scissors"')
    parser.add_argument(
        "--method",
        choices=tuple(METHODS),
        help="optimizer (default: the file's optimize block, else grace)",
    )
    for name, help_text in OPTIMIZER_FLAGS.items():
        parser.add_argument(f"--{name.replace('_', '-')}", type=int, help=help_text)
    parser.add_argument(
        "--deadline",
        type=float,
        help="time budget [s] of the optimization: its best grasps by then",
    )
    parser.add_argument("--top", type=int, help="best grasps to execute (default: 10)")
    parser.add_argument("--no-execute", action="store_true", help="optimize only")
    add_min_level(parser)
    add_robot(parser)
    parser.add_argument(
        "--workers",
        type=int,
        help="processes that execute the grasps (default: one per core for 6+ grasps, unless the "
        "machine is oversubscribed); "
        "the outcomes do not depend on it",
    )
    parser.add_argument(
        "--extraction",
        choices=EXTRACTIONS,
        default="extract",
        help="how an executed grasp takes the object away: extract (default: lift as far as the "
        "space above allows, then retreat along the approach, 15 cm in all) or lift (15 cm "
        "straight up)",
    )
    parser.add_argument(
        "--motion",
        choices=MOTIONS,
        default="kinematic",
        help="how the arm goes to each grasp: kinematic (default: set along the collision-checked "
        "path, so nothing is pushed on the way in) or tracked (the joint motors follow the timed "
        "trajectory from home; a neighbour knocked or the target pushed before the close is "
        "`disturbed`)",
    )
    parser.add_argument("--out", help="run folder (default: a new folder under runs/)")
    parser.add_argument(
        "--export",
        choices=EXPORTS,
        help="also write the grasps in this format (grasps-FORMAT.EXT in the run folder)",
    )


@command(
    "run",
    "perceive, optimize and execute (the default command)",
    "Perceive a scene, optimize grasps against RULES.grace, execute the best with the Panda "
    "in simulation, and write a run folder (grasps.npz, report.json, pictures).",
    _arguments,
    epilog="examples:\n  gracec rules/handover.grace --scene shelf --say 'hand over the scissors'\n"
    "  gracec rules/sec.grace --cloud scan.ply --near 0.5,0,0.05 --base 0,0,0,0\n"
    "  gracec rules/sec.grace --depth d.png --intrinsics K.json --camera-pose cam.txt",
)
def run(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """Compile the rules, check the flags, then perceive, optimize and execute."""
    args.rules = shipped_rules.resolve(args.rules)  # a path, or a shipped name: `handover`
    analysis = analyze_file(args.rules)
    report_diagnostics(analysis, err)
    if analysis.spec is None:
        return EXIT_DIAGNOSTICS
    method = args.method or analysis.spec.optimize.method
    given = {name: getattr(args, name) for name in (*OPTIMIZER_FLAGS, "deadline")}
    given = {k: v for k, v in given.items() if v is not None}
    if args.top is not None:
        given["top"] = args.top
    overrides = check_values(METHODS[method], given, method_owner(method))  # ParameterError: 2
    overrides.pop("top", None)
    if not check_min_level(args, analysis.spec, err):
        return EXIT_USAGE

    sources = [f for f in ("scene", "cloud", "depth") if getattr(args, f) is not None]
    if len(sources) != 1:
        print(
            "gracec run: error: give exactly one of --scene, --cloud or --depth"
            + (f" (got {', '.join('--' + f for f in sources)})" if sources else ""),
            file=err,
        )
        return EXIT_USAGE
    if args.scene is None:
        if args.object is not None:
            print(
                "gracec run: error: --object names a scene object; with --cloud or --depth "
                "give the target as --mask, --crop or --near",
                file=err,
            )
            return EXIT_USAGE
        return run_sensor(args, overrides, out, err)
    from gracelang.explanation.summary import summary_table
    from gracelang.runner import Display, RunRequest, run_job
    from gracelang.runner.executing import default_workers

    one_torch_thread()
    request = RunRequest(
        rules=Path(args.rules),
        scene=args.scene,
        target=args.object,
        say=args.say,
        method=args.method,
        overrides=overrides,
        top=args.top,
        execute=executes(args.robot, not args.no_execute, err),
        out=Path(args.out) if args.out else None,
        export=args.export,
        workers=args.workers or default_workers(args.top or 10),  # the default `top` is 10
        extraction=args.extraction,
        motion=args.motion,
        min_level=args.min_level,
        robot=args.robot,
    )
    outcome = run_job(request, Display(err))
    print(summary_table(outcome.report, outcome.result), file=out)
    print(f"run folder: {outcome.folder}", file=out)
    return EXIT_REFUSED if outcome.report.refusal else EXIT_OK
