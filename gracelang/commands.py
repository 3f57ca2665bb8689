"""The bodies of `gracec`'s commands; `cli.py` parses the command line and dispatches here."""

from __future__ import annotations

import argparse
from typing import TextIO

from gracelang.compiler.frontend import Analysis, analyze_file
from gracelang.lang.diagnostics import render_all

EXIT_OK, EXIT_DIAGNOSTICS, EXIT_USAGE, EXIT_RUNTIME = 0, 1, 2, 3


def _report(analysis: Analysis, err: TextIO) -> None:
    if analysis.diagnostics:
        print(render_all(analysis.diagnostics, analysis.sources), file=err)


def _one_torch_thread() -> None:
    """The criteria run many small tensor operations: on a shared 2-core machine one torch
    thread is 3-4x faster than two (benchmarks/bench_criteria.py --threads). GRACE_THREADS
    overrides."""
    import os

    import torch

    torch.set_num_threads(int(os.environ.get("GRACE_THREADS", "1")))


def cmd_check(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """Check every file; all problems of all files are printed before the exit code is set."""
    failed = False
    for path in args.files:
        analysis = analyze_file(path)
        _report(analysis, err)
        warned = any(d.severity == "warning" for d in analysis.diagnostics)
        failed |= not analysis.ok or (args.strict and warned)
        if analysis.spec is not None and not args.quiet:
            spec = analysis.spec
            print(
                f"{path}: ok ({spec.n_levels} level{'s' * (spec.n_levels != 1)}, "
                f"{len(spec.criteria)} criteri{'a' if len(spec.criteria) != 1 else 'on'})",
                file=out,
            )
    return EXIT_DIAGNOSTICS if failed else EXIT_OK


def cmd_explain(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    from gracelang.compiler import explain as dumps

    analysis = analyze_file(args.file)
    _report(analysis, err)
    if args.emit == "ast":
        from gracelang.lang.diagnostics import DiagnosticSink
        from gracelang.lang.loader import load_file
        from gracelang.lang.printer import dump_ast

        program, _ = load_file(args.file, DiagnosticSink())
        if program is None:
            return EXIT_DIAGNOSTICS
        print(dump_ast(program.main), file=out)
        return EXIT_OK if analysis.ok else EXIT_DIAGNOSTICS
    if analysis.spec is None:
        return EXIT_DIAGNOSTICS
    render = {"explain": dumps.explain, "ir": dumps.ir_text, "json": dumps.canonical_json}
    print(render[args.emit](analysis.spec), file=out)
    return EXIT_OK


def cmd_backends(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    from gracelang.criteria.registry import REGISTRY

    names = REGISTRY.names()
    if args.name:
        schema = REGISTRY.schema(args.name)
        if schema is None:
            guess = REGISTRY.suggest(args.name)
            tip = f"; did you mean '{guess}'?" if guess else ""
            print(
                f"gracec: error: no criterion backend '{args.name}'{tip} "
                f"available: {', '.join(names)}",
                file=err,
            )
            return EXIT_USAGE
        print(f"{schema.name}: {schema.doc}", file=out)
        for p in schema.params:
            unit = {"length": " [m]", "angle": " [rad]"}.get(p.kind, "")
            default = "required" if p.required else f"default {p.default!r}"
            print(
                f"  {p.name:<16} {p.kind}{unit}, {default}, {p.describe_range()}: {p.doc}", file=out
            )
        return EXIT_OK
    for name in names:
        schema = REGISTRY.schema(name)
        print(f"{name:<22} {schema.doc if schema else ''}", file=out)
    for family, reason in REGISTRY.unavailable().items():
        print(f"{family + '.*':<22} unavailable: {reason}", file=err)
    return EXIT_OK


def cmd_intent(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """Print the reading as JSON; an unclear sentence is an answer (task null), not an error."""
    from gracelang.criteria.intention import read_intent

    print(read_intent(args.sentence, method=args.method).to_json(), file=out)
    return EXIT_OK


def cmd_scene(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """Describe, optionally check in simulation, and render a scene."""
    from gracelang.sim import scene_command

    print(scene_command(args.scene, args.png, args.grasps, args.check), file=out)
    return EXIT_OK


def cmd_bench(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """Run or resume an experiment; print where its table and plots went."""
    import sys

    from gracelang.experiments import run_experiment

    _one_torch_thread()
    run = run_experiment(
        args.experiment,
        scenes=args.scenes,
        seeds=args.seeds,
        targets=args.targets,
        workers=args.workers,
        ray=args.ray,
        out=args.out,
        rules=args.rules,
        without=tuple(args.without),
        methods=args.methods,
        top=args.top,
        retry_failed=args.retry_failed,
        command=" ".join(["gracec", *sys.argv[1:]]),
    )
    for name, path in run.files.items():
        print(f"{name}: {path}", file=out)
    print(
        f"{run.ran} trials in {run.seconds:.1f} s (trials summed {run.trial_seconds:.1f} s), "
        f"{run.resumed} resumed, {run.failed} failed",
        file=out,
    )
    return EXIT_OK


def cmd_run(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """Compile the rules, then perceive, optimize and execute; print the summary table."""
    from pathlib import Path

    from gracelang.runner import Display, RunRequest, run_job, summary_table

    _one_torch_thread()
    analysis = analyze_file(args.rules)
    _report(analysis, err)
    if analysis.spec is None:
        return EXIT_DIAGNOSTICS
    overrides = {
        "samples": args.samples,
        "steps": args.steps,
        "inner_steps": args.inner_steps,
        "seed": args.seed,
    }
    request = RunRequest(
        rules=Path(args.rules),
        scene=args.scene,
        target=args.object,
        say=args.say,
        method=args.method,
        overrides={k: v for k, v in overrides.items() if v is not None},
        top=args.top,
        execute=not args.no_execute,
        out=Path(args.out) if args.out else None,
    )
    outcome = run_job(request, Display(err))
    print(summary_table(outcome.report, outcome.result), file=out)
    print(f"run folder: {outcome.folder}", file=out)
    return EXIT_OK
