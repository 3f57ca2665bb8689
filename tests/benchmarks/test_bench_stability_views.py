"""bench_stability's clouds seen from above: the points that face down are gone, the count kept."""

from __future__ import annotations

import numpy as np

from benchmarks.bench_stability import UNSEEN_BELOW, seen_from_above
from gracelang.training.dataset import StabilityData


def test_a_cloud_seen_from_above_keeps_only_points_that_do_not_face_down() -> None:
    normals = np.array([[[0, 0, 1.0], [0, 0, -1.0], [1.0, 0, 0], [0, 0.6, -0.8]]])
    points = np.arange(12, dtype=float).reshape(1, 4, 3)
    data = StabilityData(
        np.array(["can"]), points, normals, np.eye(4)[None], np.array([1]), np.array([0])
    )
    above = seen_from_above(data)
    assert above.points.shape == points.shape
    assert (above.normals[0, :, 2] >= UNSEEN_BELOW).all()
    assert {tuple(p) for p in above.points[0]} == {tuple(points[0, 0]), tuple(points[0, 2])}
    assert above.labels is data.labels
