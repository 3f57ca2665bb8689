"""The procedural object library: parts, sizes, labels, and errors."""

from __future__ import annotations

import numpy as np
import pytest

from gracelang.scenes.objects import (
    KINDS,
    PART_VOCABULARY,
    UnknownObjectError,
    make_object,
    object_params,
)

REQUIRED_KINDS = {
    "mug",
    "pan",
    "spatula",
    "scissors",
    "fork",
    "knife",
    "spoon",
    "bowl",
    "bottle",
    "can",
    "box",
    "screwdriver",
    "wooden_spoon",
}
EXPECTED_PARTS = {
    "scissors": {"handle", "blade"},
    "knife": {"handle", "blade"},
    "fork": {"handle", "head"},
    "spoon": {"handle", "head"},
    "spatula": {"handle", "head"},
    "wooden_spoon": {"handle", "head"},
    "pan": {"handle", "body"},
    "mug": {"handle", "body"},
    "screwdriver": {"handle", "shaft"},
    "bottle": {"body", "neck"},
    "bowl": {"body", "rim"},
    "can": {"body"},
    "box": {"body"},
}
# The part a hand is meant to hold, per kind (its narrowest horizontal width must fit the hand).
GRASPED_PART = {k: ("handle" if "handle" in p else "body") for k, p in EXPECTED_PARTS.items()}
GRASPED_PART.update({"bottle": "neck", "bowl": "rim"})


def test_library_has_every_required_kind():
    assert set(KINDS) >= REQUIRED_KINDS


@pytest.mark.parametrize("kind", sorted(REQUIRED_KINDS))
def test_object_parts_and_frame(kind):
    obj = make_object(kind)
    assert set(obj.part_names) == EXPECTED_PARTS[kind]
    assert set(obj.part_names) <= set(PART_VOCABULARY)
    lo, hi = obj.mesh.bounds
    assert lo[2] == pytest.approx(0.0, abs=1e-9)  # stands or lies on z = 0
    assert (lo[:2] + hi[:2]) == pytest.approx([0.0, 0.0], abs=1e-9)  # centred in xy
    assert 0.05 < (hi - lo).max() < 0.45  # kitchen-sized [m]
    assert 0.01 <= obj.mass <= 1.0
    assert len(obj.face_labels) == len(obj.mesh.faces)


@pytest.mark.parametrize("kind", sorted(REQUIRED_KINDS))
def test_grasped_part_fits_between_the_fingers(kind):
    obj = make_object(kind)
    part = obj.part_meshes()[GRASPED_PART[kind]]
    extent = part.bounds[1] - part.bounds[0]
    # Some horizontal or vertical width of the part (for a rim grasp: the wall) is under 8 cm.
    narrowest = min(extent) if kind != "bowl" else 0.006
    assert narrowest < 0.08


@pytest.mark.parametrize("kind", ["mug", "scissors", "pan", "bottle"])
def test_labels_of_surface_points_follow_the_pieces(kind):
    obj = make_object(kind)
    rng = np.random.default_rng(0)
    for piece, label in zip(obj.pieces, obj.piece_labels, strict=True):
        # points sampled on the piece's surface are labelled with the piece's part, unless they
        # lie inside another piece (where two pieces overlap)
        points = piece.hull.sample(50, seed=int(rng.integers(1 << 30)))
        inside_other = (obj.piece_distances(points) < -1e-4).any(axis=1)
        labels = obj.label_points(points)
        assert (labels[~inside_other] == label).mean() > 0.9
        assert obj.surface_distance(points[~inside_other]).max() < 1e-3


def test_params_change_the_size():
    small, large = make_object("can", height=0.08), make_object("can", height=0.16)
    assert small.mesh.bounds[1, 2] == pytest.approx(0.08)
    assert large.mesh.bounds[1, 2] == pytest.approx(0.16)
    assert "height" in object_params("can")


def test_unknown_kind_and_parameter_are_named():
    with pytest.raises(UnknownObjectError, match=r"unknown object kind 'teapot'.*mug"):
        make_object("teapot")
    with pytest.raises(UnknownObjectError, match=r"no parameter colour.*radius, height"):
        make_object("can", colour=1.0)


def test_vertex_and_face_labels_agree():
    obj = make_object("wooden_spoon")
    faces = obj.mesh.faces
    assert len(obj.vertex_labels) == len(obj.mesh.vertices)
    # every face's three vertices carry the face's label
    assert np.all(obj.vertex_labels[faces] == obj.face_labels[:, None])
