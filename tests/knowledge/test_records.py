"""Box3D's geometry: right on boxes worked by hand, and the same float, bit for bit, as the numpy
expressions it is written after (fusion's merges and the object map must not move by an ulp)."""

from __future__ import annotations

import numpy as np
import pytest

from hiprl.knowledge.records import Box3D


def _numpy_reference(a: Box3D, b: Box3D, point: np.ndarray, min_extent: float) -> dict:
    lo, hi, other_lo, other_hi = (np.asarray(v) for v in (a.min, a.max, b.min, b.max))
    grow = np.maximum(min_extent - (hi - lo), 0.0) / 2
    overlap = np.minimum(hi, other_hi) - np.maximum(lo, other_lo)
    inter = float(np.prod(np.maximum(overlap, 0.0)))
    volume = float(np.prod(np.maximum(hi - lo, 0.0)))
    other_volume = float(np.prod(np.maximum(other_hi - other_lo, 0.0)))
    union = volume + other_volume - inter
    gap = np.maximum(np.maximum(lo - point, point - hi), 0.0)
    return {
        "centre": tuple(((lo + hi) / 2).tolist()),
        "size": tuple((hi - lo).tolist()),
        "volume": volume,
        "padded": (tuple((lo - grow).tolist()), tuple((hi + grow).tolist())),
        "union": (tuple(np.minimum(lo, other_lo).tolist()), tuple(np.maximum(hi, other_hi).tolist())),
        "intersection_volume": inter,
        "iou": inter / union if union > 0 else 0.0,
        "distance_to": float(np.linalg.norm(gap)),
    }


def _ours(a: Box3D, b: Box3D, point: np.ndarray, min_extent: float) -> dict:
    padded, union = a.padded(min_extent), a.union(b)
    return {
        "centre": a.centre,
        "size": a.size,
        "volume": a.volume,
        "padded": (padded.min, padded.max),
        "union": (union.min, union.max),
        "intersection_volume": a.intersection_volume(b),
        "iou": a.iou(b),
        "distance_to": a.distance_to(point),
    }


def _bits(value) -> object:
    """Floats by their exact representation, so that -0.0 and 0.0 differ too."""
    if isinstance(value, tuple):
        return tuple(_bits(v) for v in value)
    return float(value).hex()


def test_geometry_on_boxes_worked_by_hand():
    unit, shifted = Box3D((0.0, 0.0, 0.0), (1.0, 1.0, 1.0)), Box3D((0.5, 0.0, 0.0), (1.5, 1.0, 1.0))
    assert unit.centre == (0.5, 0.5, 0.5) and unit.size == (1.0, 1.0, 1.0) and unit.volume == 1.0
    assert unit.intersection_volume(shifted) == 0.5 and unit.iou(shifted) == pytest.approx(1 / 3)
    assert unit.union(shifted) == Box3D((0.0, 0.0, 0.0), (1.5, 1.0, 1.0))
    assert unit.distance_to((0.5, 0.5, 0.5)) == 0.0 and unit.distance_to((4.0, 5.0, 0.5)) == 5.0
    flat = Box3D((0.0, 0.0, 0.0), (1.0, 1.0, 0.0))
    assert flat.volume == 0.0 and flat.padded(0.1) == Box3D((0.0, 0.0, -0.05), (1.0, 1.0, 0.05))
    assert unit.iou(Box3D((2.0, 2.0, 2.0), (3.0, 3.0, 3.0))) == 0.0


def test_every_result_is_the_numpy_expressions_float():
    rng = np.random.default_rng(0)
    for _ in range(5_000):
        corners = rng.normal(scale=rng.choice([0.01, 1.0, 5.0]), size=(4, 3))
        # flat, touching and negative-zero sides happen in fused boxes; draw them often
        corners[rng.random((4, 3)) < 0.15] = 0.0
        corners[rng.random((4, 3)) < 0.05] = -0.0
        a = Box3D(tuple(np.minimum(corners[0], corners[1]).tolist()), tuple(np.maximum(corners[0], corners[1]).tolist()))
        b = Box3D(tuple(np.minimum(corners[2], corners[3]).tolist()), tuple(np.maximum(corners[2], corners[3]).tolist()))
        point = rng.normal(scale=2.0, size=3)
        min_extent = float(rng.choice([0.0, 0.05, 0.3]))
        expected, got = _numpy_reference(a, b, point, min_extent), _ours(a, b, point, min_extent)
        for name, value in expected.items():
            assert _bits(got[name]) == _bits(value), (name, a, b, point)
