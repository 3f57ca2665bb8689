"""The dataset generator (tiny, real floating-hand labels), its resume, packing and training."""

from __future__ import annotations

import json

import numpy as np
import pytest
import torch
from stability_testkit import box_context, good_grasp, tensor

from gracelang.criteria.stability import NetStability
from gracelang.training import generate, train
from gracelang.training.dataset import load_chunks, load_packed, pack
from gracelang.training.metrics import accuracy, roc_auc

TINY = ["--train", "2", "--heldout", "1", "--grasps", "3", "--cloud-points", "256"]


@pytest.fixture(scope="module")
def tiny_dataset(tmp_path_factory):
    folder = tmp_path_factory.mktemp("stab") / "data"
    generate.run(generate.parse([str(folder), *TINY, "--workers", "0", "--seed", "5"]))
    return folder


def test_generator_writes_chunks_and_manifest(tiny_dataset):
    files = sorted(p.name for p in tiny_dataset.glob("*.npz"))
    assert files == ["heldout_00000.npz", "train_00000.npz", "train_00001.npz"]
    manifest = json.loads((tiny_dataset / "manifest.json").read_text())
    assert manifest["seed"] == 5 and manifest["grasps"] == 3
    data = load_chunks(tiny_dataset, "train")
    assert data.points.shape == (2, 256, 3)
    assert set(np.unique(data.labels)) <= {0, 1}
    assert set(data.kinds) <= set(manifest["train_kinds"])


def test_resume_keeps_labelled_chunks_and_refuses_other_parameters(tiny_dataset, capsys):
    before = {p: p.stat().st_mtime_ns for p in tiny_dataset.glob("*.npz")}
    generate.run(generate.parse([str(tiny_dataset), *TINY, "--workers", "0", "--seed", "5"]))
    assert "0 to go" in capsys.readouterr().out
    assert before == {p: p.stat().st_mtime_ns for p in tiny_dataset.glob("*.npz")}
    with pytest.raises(SystemExit, match="seed"):
        generate.run(generate.parse([str(tiny_dataset), *TINY, "--workers", "0", "--seed", "6"]))


def test_chunks_are_reproducible(tiny_dataset, tmp_path):
    spec = generate.ChunkSpec(5, "train", 1, 3, 256)
    generate.write_chunk(tmp_path, spec)
    with np.load(tmp_path / "train_00001.npz") as a, np.load(tiny_dataset / "train_00001.npz") as b:
        np.testing.assert_array_equal(a["T_object_grasp"], b["T_object_grasp"])
        np.testing.assert_array_equal(a["labels"], b["labels"])


def test_pack_round_trip(tiny_dataset, tmp_path):
    data = load_chunks(tiny_dataset, "train")
    pack(data, tmp_path / "packed.npz", {"seed": 5})
    back = load_packed(tmp_path / "packed.npz")
    np.testing.assert_array_equal(back.labels, data.labels)
    np.testing.assert_allclose(back.points, data.points, atol=6e-6)
    np.testing.assert_allclose(back.T_object_grasp, data.T_object_grasp, atol=1e-6)


def test_training_writes_loadable_weights(tiny_dataset, tmp_path):
    args = train.parse(
        [str(tiny_dataset), "--out", str(tmp_path), "--epochs", "1", "--points", "64"]
    )
    train.save(train.train(args), args)

    class Retrained(NetStability):
        weights = str(tmp_path / train.WEIGHTS_FILE)

    crit = Retrained(points=64)
    with torch.no_grad():
        assert torch.isfinite(crit.logits(tensor(good_grasp()), box_context())).all()


def test_auc_matches_pair_counting():
    rng = np.random.default_rng(0)
    scores, labels = rng.normal(size=40).round(1), rng.random(40) < 0.4
    pos, neg = scores[labels], scores[~labels]
    pairs = (pos[:, None] > neg[None]).mean() + 0.5 * (pos[:, None] == neg[None]).mean()
    assert roc_auc(scores, labels) == pytest.approx(pairs)
    assert accuracy(np.array([1.0, -1.0]), np.array([1, 1])) == 0.5


def test_firm_labels_are_held_grasps_that_neither_turned_nor_slid(tiny_dataset, tmp_path):
    from gracelang.sim.grip import FIRM_ROTATION, FIRM_SLIP

    with np.load(tiny_dataset / "train_00001.npz") as z:
        labels, held, rotation, slip = z["labels"], z["held"], z["rotation"], z["slip"]
    closed = ~np.isnan(rotation)
    firm = held & closed & (np.nan_to_num(rotation) < FIRM_ROTATION)
    firm &= np.nan_to_num(slip) < FIRM_SLIP
    np.testing.assert_array_equal(labels == 1, firm)
    spec = generate.ChunkSpec(5, "train", 1, 3, 256, "held")
    generate.write_chunk(tmp_path, spec)
    with np.load(tmp_path / "train_00001.npz") as z:
        np.testing.assert_array_equal(z["labels"] == 1, held)


def test_held_labelling_reads_as_the_shipped_weights_dataset():
    from pathlib import Path

    import gracelang.criteria.stability as stability

    card = Path(stability.__file__).parent / "weights" / train.CARD_FILE
    shipped = json.loads(card.read_text())["dataset"]
    assert shipped == generate.manifest(generate.parse(["x", "--label", "held", "--train", "400"]))
    assert generate.manifest(generate.parse(["x"]))["labeller"] == generate.LABELLERS["firm"]


def test_mujoco_labels_the_same_grasps_and_its_manifest_says_so(tiny_dataset, tmp_path):
    pytest.importorskip("mujoco")
    generate.run(
        generate.parse(
            [str(tmp_path), *TINY, "--workers", "0", "--seed", "5", "--engine", "mujoco"]
        )
    )
    assert json.loads((tmp_path / "manifest.json").read_text())["engine"] == "mujoco"
    assert "engine" not in generate.manifest(generate.parse(["x"]))  # pybullet: as shipped
    with np.load(tmp_path / "train_00001.npz") as a, np.load(tiny_dataset / "train_00001.npz") as b:
        np.testing.assert_array_equal(a["T_object_grasp"], b["T_object_grasp"])
        assert set(np.unique(a["labels"])) <= {0, 1}
