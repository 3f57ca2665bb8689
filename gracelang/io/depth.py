"""Reading a depth image with its pinhole intrinsics, and back-projecting it to a cloud.

Depth: a 16-bit PNG (units of `depth_scale` metres, 0.001 by default: millimetres, as RealSense
and Azure Kinect write them), a float image (TIFF/EXR-free: .npy in metres) or any image Pillow
reads. Intrinsics: a JSON object with fx, fy, cx, cy [pixels], optional width, height and
depth_scale, or a 3×3 "K". Points come out in the camera's optical frame (x right, y down,
z forward), in metres.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from gracelang.io.clouds import SensorInputError

DEPTH_FORMATS = (".png", ".npy", ".tif", ".tiff")


@dataclass(frozen=True)
class Intrinsics:
    """Pinhole intrinsics [pixels] and the depth image's unit [m per unit]."""

    fx: float
    fy: float
    cx: float
    cy: float
    width: int | None = None
    height: int | None = None
    depth_scale: float = 0.001


def read_intrinsics(path: str | Path) -> Intrinsics:
    """Intrinsics from JSON: {"fx", "fy", "cx", "cy"} or {"K": 3x3}; names the missing key."""
    path = Path(path)
    if not path.is_file():
        raise SensorInputError(path, "an existing intrinsics JSON file")
    try:
        data = json.loads(path.read_text())
    except json.JSONDecodeError as e:
        raise SensorInputError(path, "valid JSON", str(e)) from e
    if not isinstance(data, dict):
        raise SensorInputError(path, 'a JSON object with "fx", "fy", "cx", "cy"')
    if "K" in data:
        K = np.asarray(data["K"], dtype=np.float64)
        if K.shape != (3, 3):
            raise SensorInputError(path, 'key "K" as a 3x3 matrix', f"shape {K.shape}")
        data = {**data, "fx": K[0, 0], "fy": K[1, 1], "cx": K[0, 2], "cy": K[1, 2]}
    for key in ("fx", "fy", "cx", "cy"):
        if key not in data:
            raise SensorInputError(path, f'key "{key}" (intrinsics need fx, fy, cx, cy or K)')
        value = data[key]
        if isinstance(value, bool) or not isinstance(value, int | float) or value < 0:
            raise SensorInputError(path, f'key "{key}" as a non-negative number', repr(value))
    if data["fx"] <= 0 or data["fy"] <= 0:
        raise SensorInputError(path, '"fx" and "fy" positive')
    scale = data.get("depth_scale", 0.001)
    if not isinstance(scale, int | float) or scale <= 0:
        raise SensorInputError(path, 'key "depth_scale" as a positive number', repr(scale))
    size = {k: int(data[k]) for k in ("width", "height") if k in data}
    return Intrinsics(
        float(data["fx"]),
        float(data["fy"]),
        float(data["cx"]),
        float(data["cy"]),
        size.get("width"),
        size.get("height"),
        float(scale),
    )


def _image(path: Path, what: str) -> np.ndarray:
    if not path.is_file():
        raise SensorInputError(path, f"an existing {what} image")
    if path.suffix.lower() == ".npy":
        return np.load(path, allow_pickle=False)
    from PIL import Image, UnidentifiedImageError

    try:
        with Image.open(path) as image:
            return np.asarray(image)
    except (UnidentifiedImageError, OSError) as e:
        raise SensorInputError(path, f"a {what} image Pillow can read", str(e)) from e


def read_depth(path: str | Path, intrinsics: Intrinsics) -> np.ndarray:
    """(H, W) depth [m]; 0 where the sensor saw nothing. Integer images use depth_scale."""
    path = Path(path)
    if path.suffix.lower() not in DEPTH_FORMATS:
        raise SensorInputError(path, f"a depth image ending in {', '.join(DEPTH_FORMATS)}")
    raw = _image(path, "depth")
    if raw.ndim != 2:
        raise SensorInputError(path, "a single-channel depth image (H, W)", f"shape {raw.shape}")
    if (
        intrinsics.width
        and intrinsics.height
        and raw.shape != (intrinsics.height, intrinsics.width)
    ):
        raise SensorInputError(
            path,
            f"{intrinsics.height}x{intrinsics.width} pixels as the intrinsics say",
            f"{raw.shape[0]}x{raw.shape[1]}",
        )
    integer = np.issubdtype(raw.dtype, np.integer)
    depth = raw.astype(np.float64) * (intrinsics.depth_scale if integer else 1.0)
    depth[~np.isfinite(depth)] = 0.0
    if not (depth > 0).any():
        raise SensorInputError(path, "a depth image with some valid (non-zero) pixels")
    if np.median(depth[depth > 0]) > 20.0:
        raise SensorInputError(
            path,
            "depth in metres (float images) or in depth_scale units (integer images)",
            f"a median depth of {np.median(depth[depth > 0]):.4g} m: millimetres stored as "
            'floats? set "depth_scale" or save metres',
        )
    return depth


def read_mask(path: str | Path, shape: tuple[int, int]) -> np.ndarray:
    """(H, W) bool: non-zero pixels of a mask image (or label image) of the depth's size."""
    path = Path(path)
    mask = _image(path, "mask")
    if mask.ndim == 3:
        mask = mask[..., 0]
    if mask.shape != shape:
        raise SensorInputError(path, f"a mask of {shape[0]}x{shape[1]} pixels", str(mask.shape))
    mask = mask != 0
    if not mask.any():
        raise SensorInputError(path, "a mask with at least one target pixel", "an empty mask")
    return mask


def read_color(path: str | Path, shape: tuple[int, int]) -> np.ndarray:
    """(H, W, 3) colours in [0, 1] registered to the depth image."""
    path = Path(path)
    rgb = _image(path, "colour")
    if rgb.ndim != 3 or rgb.shape[:2] != shape:
        raise SensorInputError(path, f"an RGB image of {shape[0]}x{shape[1]}", str(rgb.shape))
    return rgb[..., :3].astype(np.float64) / (255.0 if rgb.dtype == np.uint8 else 1.0)


def depth_to_points(depth: np.ndarray, K: Intrinsics) -> tuple[np.ndarray, np.ndarray]:
    """((P, 3) points in the optical frame [m], (P,) flat pixel indices) of valid pixels."""
    v, u = np.nonzero(depth > 0)
    z = depth[v, u]
    points = np.column_stack([(u - K.cx) * z / K.fx, (v - K.cy) * z / K.fy, z])
    return points, v * depth.shape[1] + u
