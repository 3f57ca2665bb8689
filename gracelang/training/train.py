"""Train the stability network on a generated dataset and write the shipped weights.

    python -m gracelang.training.train data/stability \
        --out gracelang/criteria/stability/weights --epochs 8 --seed 0

Training instances are split by instance into fit (90 %) and validation (10 %); the epoch with
the best validation ROC AUC is kept. The held-out kinds are never looked at here; the benchmark
reports on them. The weights are a plain state dict of tensors (`torch.load(weights_only=True)`)
with a JSON card beside it (architecture, dataset manifest, seed, validation figures).
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np
import torch

from gracelang.criteria.stability.features import REGION_CENTER, region_center
from gracelang.criteria.stability.model import StabilityNet
from gracelang.geometry.gripper import gripper_model
from gracelang.robots import DEFAULT_ROBOT
from gracelang.training.dataset import StabilityData, load_chunks
from gracelang.training.inputs import dataset_inputs
from gracelang.training.metrics import accuracy, roc_auc

WEIGHTS_FILE = "stability_net.pt"
CARD_FILE = "stability_net.json"


def split_instances(data: StabilityData, seed: int, val_share: float = 0.1) -> np.ndarray:
    """(G,) True for grasps whose instance falls in the validation share."""
    rng = np.random.default_rng(seed)
    count = max(1, round(val_share * len(data.kinds)))
    val = np.zeros(len(data.kinds), bool)
    val[rng.permutation(len(data.kinds))[:count]] = True
    return val[data.instance]


def build_inputs(
    data: StabilityData, points: int, seed: int, centre: torch.Tensor = REGION_CENTER
) -> tuple[torch.Tensor, ...]:
    """Points, normals, labels for every grasp, plus a sparser-cloud copy (augmentation),
    selected around the labelling gripper's closing-region centre `centre`."""
    p1, n1 = dataset_inputs(data, points, seed, centre=centre)
    p2, n2 = dataset_inputs(data, points, seed + 1, pool_fraction=0.4, centre=centre)
    y = torch.from_numpy(data.labels.astype(np.float32))
    return torch.cat([p1, p2]), torch.cat([n1, n2]), torch.cat([y, y])


def rotate_half_turn(p: torch.Tensor, n: torch.Tensor, flip: torch.Tensor) -> tuple:
    """Rz(π) on the rows where `flip`: the hand is symmetric under it, so the label is too."""
    s = torch.where(flip, -1.0, 1.0)[:, None, None]  # (B, 1, 1)
    sign = torch.cat((s, s, torch.ones_like(s)), -1)  # (B, 1, 3): x, y flip, z stays
    return p * sign, n * sign


def evaluate(model: StabilityNet, p: torch.Tensor, n: torch.Tensor, y: torch.Tensor) -> dict:
    model.eval()
    with torch.no_grad():
        logits = torch.cat([model(a, b) for a, b in zip(p.split(2048), n.split(2048), strict=True)])
    model.train()
    return {
        "auc": roc_auc(logits.numpy(), y.numpy()),
        "accuracy": accuracy(logits.numpy(), y.numpy()),
    }


def train(args: argparse.Namespace) -> dict:
    """Fit the network on the training split of `args.data`, for the gripper of `args.robot`
    (the Panda's hand when empty); the state of the best validation epoch and its figures."""
    torch.manual_seed(args.seed)
    hand = gripper_model(args.robot or DEFAULT_ROBOT)
    data = load_chunks(args.data, "train")
    val = split_instances(data, args.seed)
    p, n, y = build_inputs(data, args.points, args.seed, region_center(hand))
    val2 = np.concatenate([val, val])
    fit_idx = torch.from_numpy(np.flatnonzero(~val2))
    val_idx = torch.from_numpy(np.flatnonzero(val))  # full-density copy only
    model = StabilityNet(args.width, args.features, args.hidden, hand)
    opt = torch.optim.AdamW(model.parameters(), lr=args.lr, weight_decay=1e-4)
    steps = args.epochs * (len(fit_idx) // args.batch + 1)
    sched = torch.optim.lr_scheduler.OneCycleLR(opt, max_lr=args.lr, total_steps=steps)
    gen = torch.Generator().manual_seed(args.seed)
    best, best_state, history = -1.0, None, []
    print(f"{len(fit_idx)} fit samples, {len(val_idx)} validation grasps, {y.mean():.0%} held")
    for epoch in range(args.epochs):
        start = time.perf_counter()
        order = fit_idx[torch.randperm(len(fit_idx), generator=gen)]
        for batch in order.split(args.batch):
            flip = torch.rand(len(batch), generator=gen) < 0.5
            bp, bn = rotate_half_turn(p[batch], n[batch], flip)
            loss = torch.nn.functional.binary_cross_entropy_with_logits(model(bp, bn), y[batch])
            opt.zero_grad()
            loss.backward()
            opt.step()
            sched.step()
        figures = evaluate(model, p[val_idx], n[val_idx], y[val_idx])
        history.append(figures)
        print(
            f"epoch {epoch + 1}/{args.epochs}: loss {loss.item():.3f}, validation AUC "
            f"{figures['auc']:.3f}, accuracy {figures['accuracy']:.3f} "
            f"({time.perf_counter() - start:.0f} s)",
            flush=True,
        )
        score = figures["auc"] if np.isfinite(figures["auc"]) else 0.0  # nan: one class only
        if score > best:
            best = score
            best_state = {k: v.detach().clone() for k, v in model.state_dict().items()}
    return {
        "state": best_state,
        "validation": max(history, key=lambda f: f["auc"]),
        "grasps": len(data.labels),
        "held": float(data.labels.mean()),
    }


def make_card(result: dict, args: argparse.Namespace) -> dict:
    """The JSON card of trained weights: architecture, settings, dataset manifest, figures."""
    manifest = json.loads((Path(args.data) / "manifest.json").read_text())
    return {
        "architecture": {"width": args.width, "features": args.features, "hidden": args.hidden},
        "points": args.points,
        "training": {k: getattr(args, k) for k in ("epochs", "batch", "lr", "seed")},
        "dataset": manifest,
        "training_grasps": result["grasps"],
        "training_held_share": round(result["held"], 4),
        "validation": result["validation"],
    }


def save(result: dict, args: argparse.Namespace) -> None:
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    torch.save(result["state"], out / WEIGHTS_FILE)
    (out / CARD_FILE).write_text(json.dumps(make_card(result, args), indent=2) + "\n")
    print(f"wrote {out / WEIGHTS_FILE} and {out / CARD_FILE}")


def parse(argv: list[str] | None = None) -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("data", help="folder written by the generator")
    p.add_argument("--out", default="gracelang/criteria/stability/weights")
    p.add_argument("--points", type=int, default=512)
    p.add_argument("--width", type=int, default=8, help="first layer of the point MLP")
    p.add_argument("--features", type=int, default=32, help="pooled features per point")
    p.add_argument("--hidden", type=int, default=32)
    p.add_argument("--epochs", type=int, default=8)
    p.add_argument("--batch", type=int, default=128)
    p.add_argument("--lr", type=float, default=3e-3)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--robot", default="", help="the gripper that labelled the data (the Panda's)")
    return p.parse_args(argv)


if __name__ == "__main__":
    args = parse()
    save(train(args), args)
