"""Stability weights for any robot's gripper, end to end (`gracec train stability`).

1. label: `train` training-kind and `heldout` held-out-kind object instances, `grasps` grasps
   each, in that gripper's floating hand (`generate`; `label` firm or held, see
   `training.label`; the chunks go to `data_folder`, so an interrupted run resumes);
2. train: the network with the gripper's geometry on the CPU (`train`);
3. measure: `stability.net` itself (contact gate included) on the held-out kinds, never used
   for training: ROC AUC and accuracy go into the card;
4. keep: `<gripper hash>.pt` and its `.json` card written atomically into the weights folder
   (the user cache by default, where `stability.net` looks after the shipped weights).
"""

from __future__ import annotations

import json
import time
from pathlib import Path

import torch

from gracelang.cache import write_atomic
from gracelang.criteria.stability.net import NetStability
from gracelang.criteria.stability.weights import SHIPPED_GRIPPERS, cache_folder, gripper_key
from gracelang.robots import DEFAULT_ROBOT, resolve_robot, robot_key
from gracelang.training import generate
from gracelang.training import train as training
from gracelang.training.budget import Budget
from gracelang.training.dataset import load_chunks
from gracelang.training.metrics import accuracy, criterion_logits, roc_auc

DEFAULT_LABEL = "held"  # the shipped weights'


def data_folder(key: str) -> Path:
    """Where a gripper's labelled chunks are kept between runs (resumable)."""
    return cache_folder() / "data" / key


def train_gripper(
    robot: str,
    budget: Budget,
    out: Path | None = None,
    data: Path | None = None,
    engine: str = generate.DEFAULT_ENGINE,
    label: str = DEFAULT_LABEL,
) -> dict:
    """Label, train, measure and keep weights for `robot`'s gripper (a shipped name or a
    description file), labelling in `engine`'s floating hand with `label` labels; returns the
    card. Progress goes to stdout."""
    described = resolve_robot(robot)
    key = gripper_key(described)
    robot_arg = robot_key(robot)
    out = cache_folder() if out is None else out
    if data is None:  # each engine's and each kind of label's in their own folder
        parts = [engine] if engine != generate.DEFAULT_ENGINE else []
        data = data_folder(key).joinpath(*parts, *([label] if label != DEFAULT_LABEL else []))
    start = time.perf_counter()
    if (
        key == gripper_key(resolve_robot(DEFAULT_ROBOT))
        or (SHIPPED_GRIPPERS / f"{key}.pt").is_file()
    ):
        print(
            f"note: the {described.name} gripper's weights ship with gracelang and stability.net "
            f"keeps using them; these go to {out}",
            flush=True,
        )
    print(f"labelling with the {described.name} gripper ({key[:12]}) into {data}", flush=True)
    generate.run(
        generate.parse(
            [
                str(data),
                "--train",
                str(budget.train),
                "--heldout",
                str(budget.heldout),
                "--grasps",
                str(budget.grasps),
                "--workers",
                str(budget.workers),
                "--seed",
                str(budget.seed),
                "--label",
                label,
                "--robot",
                robot_arg,
                "--engine",
                engine,
            ]
        )
    )
    labelled = time.perf_counter() - start
    print(f"labelled in {labelled / 60:.1f} min; training", flush=True)
    args = training.parse(
        [
            str(data),
            "--epochs",
            str(budget.epochs),
            "--seed",
            str(budget.seed),
            "--robot",
            robot_arg,
        ]
    )
    result = training.train(args)
    card = training.make_card(result, args)
    candidate = data / "candidate"
    candidate.mkdir(exist_ok=True)
    torch.save(result["state"], candidate / f"{key}.pt")
    (candidate / f"{key}.json").write_text(json.dumps(card, indent=2) + "\n")
    card["heldout"] = heldout_figures(candidate / f"{key}.pt", data, robot_arg)
    card["gripper"], card["robot"], card["engine"] = key, described.name, engine
    card["label"] = label
    card["wall_s"] = round(time.perf_counter() - start, 1)
    h = card["heldout"]
    print(
        f"held-out kinds ({h['grasps']} grasps, {h['held']:.0%} held): ROC AUC {h['auc']:.3f}, "
        f"accuracy {h['accuracy']:.3f}",
        flush=True,
    )
    write_atomic(out / f"{key}.json", (json.dumps(card, indent=2) + "\n").encode())
    write_atomic(out / f"{key}.pt", (candidate / f"{key}.pt").read_bytes())  # the card first
    print(f"wrote {out / f'{key}.pt'} in {card['wall_s'] / 60:.1f} min", flush=True)
    return card


def heldout_figures(weights: Path, data: Path, robot: str) -> dict:
    """`stability.net` with `weights` on the held-out split of `data`, in `robot`'s contexts."""
    heldout = load_chunks(data, "heldout")
    candidate = type("Candidate", (NetStability,), {"weights": str(weights)})()
    logits = criterion_logits(candidate, heldout, robot)
    return {
        "objects": len(heldout.kinds),
        "grasps": len(heldout.labels),
        "held": round(float(heldout.labels.mean()), 4),
        "auc": roc_auc(logits, heldout.labels),
        "accuracy": accuracy(logits, heldout.labels),
    }
