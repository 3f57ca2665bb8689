"""Upright objects: mug, pan, bowl, bottle, can and box; axis along z, standing on z = 0."""

from __future__ import annotations

import numpy as np

from gracelang.scenes.objects.parts import PartedObject, box, build, frustum, loop_xz, ring


def mug(radius: float = 0.04, height: float = 0.095) -> PartedObject:
    """A mug: a walled body with a bottom and a C-shaped handle on +x."""
    wall = 0.006
    pieces = [frustum("body", radius, radius, 0.0, 0.008, sections=16)]
    pieces += ring("body", radius - wall, radius, 0.004, height, segments=14)  # on the foot
    pieces += loop_xz(
        "handle", 0.022, 0.032, 0.014, 5, (-np.pi / 2, np.pi / 2), (radius - 0.004, height / 2)
    )
    return build("mug", pieces, 1200.0, radius=radius, height=height)


def pan(radius: float = 0.10, handle_length: float = 0.17) -> PartedObject:
    """A frying pan: a low walled body and a long handle rising slightly on -x."""
    wall, height = 0.006, 0.04
    pieces = [frustum("body", radius, radius, 0.0, 0.006, sections=20)]
    pieces += ring(
        "body",
        radius - wall,
        radius,
        0.003,
        height,
        segments=16,
        r_in_top=radius + 0.004,
        r_out_top=radius + 0.01,
    )
    hl = handle_length
    x0 = -radius - 0.004
    pieces.append(box("handle", (hl, 0.028, 0.02), (x0 - hl / 2, 0.0, height - 0.01)))
    return build("pan", pieces, 1500.0, radius=radius, handle_length=hl)


def bowl(radius: float = 0.075, height: float = 0.065) -> PartedObject:
    """A bowl: a foot, a flaring wall and a rim band on top (the part named `rim`)."""
    wall, r_foot = 0.006, radius * 0.55
    rim_z = height - 0.012
    flare = (radius - r_foot) * (rim_z / height)
    pieces = [frustum("body", r_foot, r_foot, 0.0, 0.008, sections=16)]
    pieces += ring(
        "body",
        r_foot - wall,
        r_foot,
        0.004,
        rim_z,
        segments=14,
        r_in_top=r_foot + flare - wall,
        r_out_top=r_foot + flare,
    )
    pieces += ring(
        "rim",
        r_foot + flare - wall,
        r_foot + flare,
        rim_z,
        height,
        segments=14,
        r_in_top=radius - wall,
        r_out_top=radius,
    )
    return build("bowl", pieces, 1100.0, radius=radius, height=height)


def bottle(radius: float = 0.032, height: float = 0.23) -> PartedObject:
    """A bottle: a cylindrical body, a shoulder and a narrow neck."""
    body_h, neck_r = height * 0.65, 0.013
    pieces = [
        frustum("body", radius, radius, 0.0, body_h, sections=16),
        frustum("body", radius, neck_r, body_h, height * 0.82, sections=16),
        frustum("neck", neck_r, neck_r, height * 0.82, height, sections=12),
    ]
    return build("bottle", pieces, 250.0, radius=radius, height=height)


def can(radius: float = 0.033, height: float = 0.12) -> PartedObject:
    """A drink or food can: one cylinder."""
    pieces = [frustum("body", radius, radius, 0.0, height, sections=18)]
    return build("can", pieces, 300.0, radius=radius, height=height)


def box_object(size_x: float = 0.06, size_y: float = 0.05, size_z: float = 0.12) -> PartedObject:
    """A closed carton (tea, crackers): one box."""
    pieces = [box("body", (size_x, size_y, size_z), (0.0, 0.0, size_z / 2))]
    return build("box", pieces, 250.0, size_x=size_x, size_y=size_y, size_z=size_z)
