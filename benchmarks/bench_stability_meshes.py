"""The shipped stability network on meshes it never saw: floating-hand labels, ROC AUC.

    python benchmarks/bench_stability_meshes.py [--count 20] [--grasps 40] [--label held|firm]

Objects: the evaluation set of bench_own_objects.py (shape i with seed 100 + i, trimesh shapes
that are not the procedural library's), each decomposed as a scene would do it. Each gets a
surface cloud, grasps (half antipodal, half perturbed) and floating-hand labels by the same code
that labels the training set (gracelang.training.label.label_object; `held` by default, the
labelling the shipped weights were trained on; `firm` asks for a firm hold). Prints per object
and the pooled ROC AUC of `stability.net` (and of `stability.antipodal` for comparison).
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import torch

from gracelang.context import Context
from gracelang.criteria.stability import AntipodalStability, NetStability
from gracelang.scenes.mesh_shapes import make_shape
from gracelang.scenes.model import MeshSource
from gracelang.sim.decompose import mesh_model
from gracelang.training.label import HELD, LABELS, SIM_FAILED, label_object
from gracelang.training.metrics import roc_auc

sys.path.insert(0, str(Path(__file__).parent))
from _machine import machine


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--count", type=int, default=20)
    parser.add_argument("--grasps", type=int, default=40)
    parser.add_argument("--cloud-points", type=int, default=2048)
    parser.add_argument("--label", choices=LABELS, default="held")
    args = parser.parse_args()
    print(f"machine: {machine()}")
    critics = (NetStability(), AntipodalStability())
    logits: dict[str, list[np.ndarray]] = {c.name: [] for c in critics}
    labels: list[np.ndarray] = []
    start = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="bench_stab_") as tmp:
        for i in range(args.count):
            shape = make_shape(i, 100 + i)
            path = Path(tmp) / f"{shape.name}.obj"
            shape.mesh.export(path)
            obj = mesh_model(MeshSource(str(path)), shape.kind)
            rng = np.random.default_rng([100 + i, 14])
            data = label_object(obj, args.grasps, args.cloud_points, rng, args.label)
            valid = data["labels"] != SIM_FAILED
            y = (data["labels"][valid] == HELD).astype(int)
            context = Context.from_arrays(
                data["points"].astype(np.float64),
                object_normals=data["normals"].astype(np.float64),
            )
            T = torch.from_numpy(data["T_object_grasp"][valid].astype(np.float64))
            row = f"{shape.name:>14}: {len(y):>3} grasps, {y.mean():>4.0%} held"
            for c in critics:
                with torch.no_grad():
                    z = c.logits(T, context).numpy()
                logits[c.name].append(z)
                row += f"  {c.name} AUC {roc_auc(z, y):.3f}"
            labels.append(y)
            print(row, flush=True)
    y_all = np.concatenate(labels)
    print(f"pooled: {len(y_all)} grasps on {args.count} meshes, {y_all.mean():.1%} held")
    for c in critics:
        print(f"  {c.name}: ROC AUC {roc_auc(np.concatenate(logits[c.name]), y_all):.3f}")
    print(f"({time.perf_counter() - start:.0f} s)")


if __name__ == "__main__":
    main()
