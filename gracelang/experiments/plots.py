"""PNG plots of an experiment: bars with error bars (paper Fig. 4), curves (paper Fig. 12).

`successes.png`: per scene, the mean successes among the executed grasps per object, one bar per
method, standard deviation as error bars; below, each method's optimization time.
`curves.png` (experiments with curves): success and time along the swept parameter.
`priorities.png`: mean criterion probabilities, initial, optimized and top k, per ordering
(per scene), with the paper's Table V marked. For `generalize`, `successes.png` shows executed
success per scene family instead; for `targets`, successes per scene/target on one axis.
"""

from __future__ import annotations

import textwrap
from collections.abc import Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only; never a window (workers and CI have no display)
import matplotlib.pyplot as plt
import numpy as np

from gracelang.experiments.grid import Experiment, curve_points
from gracelang.experiments.metrics import family, success
from gracelang.experiments.rowstats import by, ok_rows, scene_objects, stat, top_mean
from gracelang.experiments.trial import TrialRow


def success_bars(experiment: Experiment, rows: Sequence[TrialRow], path: Path) -> Path:
    good = ok_rows(rows)
    scenes = list(dict.fromkeys(r.scene for r in good))
    methods = [m.label for m in experiment.methods]
    groups = by(good, lambda r: (r.method, r.scene, r.target))
    fig, axes = plt.subplots(2, max(1, len(scenes)), figsize=(5 * max(1, len(scenes)), 7))
    axes = np.asarray(axes).reshape(2, -1)
    width = 0.8 / max(1, len(methods))
    for j, scene in enumerate(scenes):
        targets = [t for s, t in scene_objects(good) if s == scene]
        ax = axes[0, j]
        for i, m in enumerate(methods):
            stats = [stat(r.successes for r in groups.get((m, scene, t), [])) for t in targets]
            xs = np.arange(len(targets)) + (i - (len(methods) - 1) / 2) * width
            ax.bar(
                xs, [s.mean for s in stats], width, yerr=[s.std for s in stats], label=m, capsize=2
            )
        ax.set_xticks(np.arange(len(targets)), targets)
        ax.set_ylim(0, experiment.top)
        ax.set_ylabel(f"successes / {experiment.top}")
        ax.set_title(scene)
        times = [
            stat(r.optimize_seconds or 0.0 for r in good if r.method == m and r.scene == scene)
            for m in methods
        ]
        axes[1, j].bar(
            methods,
            [t.mean for t in times],
            yerr=[t.std for t in times],
            capsize=2,
            color=[f"C{i}" for i in range(len(methods))],
        )
        axes[1, j].set_ylabel("optimization time [s]")
        axes[1, j].tick_params(axis="x", labelrotation=45)
    # beside the last panel: inside one, it hid the bars that reach the top
    axes[0, -1].legend(fontsize="small", loc="upper left", bbox_to_anchor=(1.02, 1.0))
    _suptitle(fig, experiment.title)
    return _save(fig, path)


def curves(experiment: Experiment, rows: Sequence[TrialRow], path: Path) -> Path:
    """Success (top) and time (bottom) along x; curves sharing an x axis share a panel."""
    good = by(ok_rows(rows), lambda r: r.method)
    axes_names = list(dict.fromkeys(c.axis for c in experiment.curves))
    n = max(1, len(axes_names))
    fig, axes = plt.subplots(2, n, figsize=(5 * n, 7), squeeze=False)
    for curve in experiment.curves:
        j = axes_names.index(curve.axis)
        points = curve_points(experiment, curve)
        xs = [x for _, x in points]
        success = [stat(r.successes for r in good.get(m.label, [])) for m, _ in points]
        time = [stat(r.optimize_seconds or 0.0 for r in good.get(m.label, [])) for m, _ in points]
        for ax, values in ((axes[0, j], success), (axes[1, j], time)):
            means, stds = [v.mean for v in values], [v.std for v in values]
            ax.errorbar(xs, means, stds, marker="o", capsize=3, label=curve.series)
    for j, name in enumerate(axes_names):
        axes[0, j].set_ylim(0, experiment.top)
        axes[0, j].set_ylabel(f"successes / {experiment.top}")
        axes[1, j].set_ylabel("optimization time [s]")
        for ax in axes[:, j]:
            ax.set_xlabel(name)
            ax.legend(fontsize="small")
            if experiment.log_x:
                ax.set_xscale("log")
    _suptitle(fig, experiment.title)
    return _save(fig, path)


def priority_bars(experiment: Experiment, rows: Sequence[TrialRow], path: Path) -> Path:
    """Per scene (rows of panels) and criterion (columns): mean p of the initial samples, of
    the returned grasps and of the top k per ordering; the paper's Table V as black marks."""
    good = ok_rows(rows)
    criteria = list(dict.fromkeys(c for r in good for c in r.mean_probabilities))
    scenes = list(dict.fromkeys(r.scene for r in good))
    methods = [m.label for m in experiment.methods]
    paper = {(m, c): v for m, c, v in experiment.paper}
    ncol, nrow = max(1, len(criteria)), max(1, len(scenes))
    fig, axes = plt.subplots(nrow, ncol, figsize=(4 * ncol, 3.6 * nrow), squeeze=False)
    series = (
        ("initial", lambda r, c: r.initial_mean_probabilities.get(c, np.nan)),
        ("optimized", lambda r, c: r.mean_probabilities.get(c, np.nan)),
        (f"top {experiment.top}", lambda r, c: _or_nan(top_mean(r, c))),
    )
    for i, scene in enumerate(scenes):
        groups = by([r for r in good if r.scene == scene], lambda r: r.method)
        for j, c in enumerate(criteria):
            ax = axes[i, j]
            xs = np.arange(len(methods))
            for k, (label, value) in enumerate(series):
                stats = [stat(value(r, c) for r in groups.get(m, [])) for m in methods]
                ax.bar(
                    xs + (k - 1) * 0.27,
                    [v.mean for v in stats],
                    0.27,
                    yerr=[v.std for v in stats],
                    capsize=2,
                    label=label,
                )
            marks = [(x, paper[(m, c)]) for x, m in enumerate(methods) if (m, c) in paper]
            if marks:
                ax.scatter(
                    *zip(*[(x + 0.27, v) for x, v in marks], strict=True),
                    marker="_",
                    s=300,
                    color="black",
                    label="paper",
                    zorder=3,
                )
            ax.set_xticks(xs, methods)
            ax.set_ylim(0, 1.05)
            ax.set_title(f"{scene}: P({c})")
            ax.legend(fontsize="x-small")
    _suptitle(fig, experiment.title)
    return _save(fig, path)


def family_bars(experiment: Experiment, rows: Sequence[TrialRow], path: Path) -> Path:
    """Executed success per scene family (and over all), one bar per method; beside it each
    method's optimization time: the generalize experiment's figure."""
    good = ok_rows(rows)
    groups = [("all", good), *by(good, lambda r: family(r.scene)).items()]
    methods = [m.label for m in experiment.methods if any(r.method == m.label for r in good)]
    fig, (ax, ax_time) = plt.subplots(1, 2, figsize=(11, 4), width_ratios=(3, 1))
    width = 0.8 / max(1, len(methods))
    for i, m in enumerate(methods):
        rates = [success(r for r in mine if r.method == m).rate for _, mine in groups]
        xs = np.arange(len(groups)) + (i - (len(methods) - 1) / 2) * width
        ax.bar(xs, [100 * _or_nan(v) for v in rates], width, label=m)
    ax.set_xticks(np.arange(len(groups)), [str(name) for name, _ in groups])
    ax.set_ylim(0, 100)
    ax.set_ylabel(f"executed top-{experiment.top} grasps that succeed [%]")
    ax.legend(fontsize="small")
    times = [stat(r.optimize_seconds or 0.0 for r in good if r.method == m) for m in methods]
    colors = [f"C{i}" for i in range(len(methods))]
    ax_time.bar(
        methods, [t.mean for t in times], yerr=[t.std for t in times], capsize=2, color=colors
    )
    ax_time.set_ylabel("optimization time [s]")
    _suptitle(fig, experiment.title)
    return _save(fig, path)


def pair_bars(experiment: Experiment, rows: Sequence[TrialRow], path: Path) -> Path:
    """Mean successes of the top k per scene/target pair, one bar per method, on one axis
    (a panel per scene does not fit every built-in scene): the targets experiment's figure."""
    good = ok_rows(rows)
    pairs = scene_objects(good)
    methods = [m.label for m in experiment.methods if any(r.method == m.label for r in good)]
    groups = by(good, lambda r: (r.method, r.scene, r.target))
    fig, ax = plt.subplots(figsize=(max(6.0, 0.6 * len(pairs) * max(1, len(methods))), 4.5))
    width = 0.8 / max(1, len(methods))
    for i, m in enumerate(methods):
        stats = [stat(r.successes for r in groups.get((m, s, t), [])) for s, t in pairs]
        xs = np.arange(len(pairs)) + (i - (len(methods) - 1) / 2) * width
        ax.bar(xs, [v.mean for v in stats], width, yerr=[v.std for v in stats], capsize=2, label=m)
    ax.set_xticks(np.arange(len(pairs)), [f"{s}/{t}" for s, t in pairs], rotation=60, ha="right")
    ax.set_ylim(0, experiment.top)
    ax.set_ylabel(f"successes / {experiment.top}")
    ax.legend(fontsize="small")
    _suptitle(fig, experiment.title)
    return _save(fig, path)


def _or_nan(value: float | None) -> float:
    return np.nan if value is None else value


def plot_all(experiment: Experiment, rows: Sequence[TrialRow], folder: Path) -> list[Path]:
    """Every plot that applies to the experiment, written into `folder`."""
    if not ok_rows(rows):
        return []
    bars = {"generalize": family_bars, "targets": pair_bars}.get(experiment.table, success_bars)
    paths = [bars(experiment, rows, folder / "successes.png")]
    if experiment.curves:
        paths.append(curves(experiment, rows, folder / "curves.png"))
    if experiment.table == "priorities":
        paths.append(priority_bars(experiment, rows, folder / "priorities.png"))
    return paths


def _suptitle(fig: plt.Figure, title: str) -> None:
    """The figure's title, wrapped to its width (a one-panel figure cut a long title off)."""
    fig.suptitle(textwrap.fill(title, int(fig.get_figwidth() * 11)), fontsize="medium")


def _save(fig: plt.Figure, path: Path) -> Path:
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
