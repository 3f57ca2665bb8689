"""Flat-lying tools and cutlery: long axis along x, handle towards -x, lying on z = 0.

Handles are a little chunkier than store-bought cutlery (1.4-2.2 cm high) so that a Panda hand can
pinch them off a table without its fingertips striking the table, as the paper's scenes need.
"""

from __future__ import annotations

import numpy as np

from gracelang.scenes.objects.parts import PartedObject, box, build, ellipsoid, plate, rod


def knife(handle_length: float = 0.10, blade_length: float = 0.12) -> PartedObject:
    """A table knife: a thick handle and a thin tapering blade lying flat."""
    hl, bl = handle_length, blade_length
    pieces = [
        box("handle", (hl, 0.022, 0.018), (-hl / 2, 0.0, 0.009)),
        plate(
            "blade",
            np.array([[0, -0.011], [bl * 0.8, -0.011], [bl, 0.0], [bl, 0.006], [0, 0.011]]),
            0.0,
            0.003,
        ),
    ]
    return build("knife", pieces, 900.0, handle_length=hl, blade_length=bl)


def fork(handle_length: float = 0.11, head_lift: float = 0.010) -> PartedObject:
    """A fork: handle, then a flat head (tines as one plate) held off the table by the handle.

    The head leaves the handle's front face above its middle, `head_lift` [m] over the table, as
    the steel of a thick-handled fork leaves its handle and the neck of a real fork bends its
    head up: a real fork lying on a table does not press its head flat onto it. The handle
    carries most of the mass, so the fork rests on the handle with the head overhanging.
    """
    hl = handle_length
    # The head is one plate (tines closed up): thin separate tines make contact slow and jittery.
    outline = np.array(
        [[0.0, -0.009], [0.02, -0.013], [0.06, -0.013], [0.06, 0.013], [0.02, 0.013], [0.0, 0.009]]
    )
    pieces = [
        box("handle", (hl, 0.018, 0.014), (-hl / 2, 0.0, 0.007)),
        plate("head", outline, head_lift, head_lift + 0.004),
    ]
    return build("fork", pieces, 1500.0, handle_length=hl, head_lift=head_lift)


def spoon(handle_length: float = 0.11) -> PartedObject:
    """A spoon: handle and a shallow oval bowl."""
    hl = handle_length
    pieces = [
        box("handle", (hl, 0.016, 0.014), (-hl / 2, 0.0, 0.007)),
        ellipsoid("head", (0.028, 0.019, 0.012), (0.026, 0.0, 0.012), z_cut=0.0),
    ]
    return build("spoon", pieces, 1500.0, handle_length=hl)


def wooden_spoon(handle_length: float = 0.20) -> PartedObject:
    """A wooden cooking spoon: long round handle and an oval head."""
    hl = handle_length
    pieces = [
        rod("handle", 0.010, -hl, 0.0, 0.009, sections=8),
        ellipsoid("head", (0.036, 0.026, 0.011), (0.032, 0.0, 0.011), z_cut=0.0),
    ]
    return build("wooden_spoon", pieces, 700.0, handle_length=hl)


def spatula(handle_length: float = 0.14) -> PartedObject:
    """A kitchen turner: handle, a thin neck and a wide flat head."""
    hl = handle_length
    pieces = [
        box("handle", (hl, 0.024, 0.02), (-hl / 2, 0.0, 0.01)),
        box("handle", (0.04, 0.014, 0.006), (0.02, 0.0, 0.003)),  # the neck, held with the handle
        plate(
            "head",
            np.array([[0.035, -0.03], [0.13, -0.035], [0.13, 0.035], [0.035, 0.03]]),
            0.0,
            0.004,
        ),
    ]
    return build("spatula", pieces, 900.0, handle_length=hl)


def screwdriver(handle_length: float = 0.10, shaft_length: float = 0.10) -> PartedObject:
    """A screwdriver: a fat hexagonal handle and a thin shaft held off the table by it."""
    hl, sl = handle_length, shaft_length
    r = 0.015
    pieces = [
        rod("handle", r, -hl, 0.0, r * np.cos(np.pi / 6), sections=6),
        rod("shaft", 0.0035, 0.0, sl, r * np.cos(np.pi / 6), sections=6),
    ]
    return build("screwdriver", pieces, 1000.0, handle_length=hl, shaft_length=sl)


def scissors(blade_length: float = 0.09, loop_height: float = 0.014) -> PartedObject:
    """Scissors lying flat: two finger loops (handle) and two closed blades.

    The loops are moulded plastic, `loop_height` [m] thick like the other handles here, and,
    the pair being closed, lie side by side 2 mm apart (5.6 cm across both), so the hand can
    take both together. The steel of the blades runs through the upper half of the mouldings,
    so the closed blades (6 mm together) stand out from the pivot above the table, 1 mm under
    the loops' top, as the blades of plastic-handled scissors do.
    """
    bl, lh = blade_length, loop_height
    pieces = []
    for y in (-0.0145, 0.0145):  # two loops, each three bars round a hole
        pieces += [
            box("handle", (0.05, 0.007, lh), (-0.035, y - 0.01 * np.sign(y), lh / 2)),
            box("handle", (0.05, 0.007, lh), (-0.035, y + 0.01 * np.sign(y), lh / 2)),
            box("handle", (0.007, 0.027, lh), (-0.064, y, lh / 2)),
        ]
    pieces.append(box("handle", (0.02, 0.03, lh), (0.0, 0.0, lh / 2)))  # the pivot
    pieces.append(
        plate(
            "blade",
            np.array([[0.01, -0.008], [bl, -0.002], [bl, 0.002], [0.01, 0.008]]),
            lh - 0.007,
            lh - 0.001,
        )
    )
    return build("scissors", pieces, 1200.0, blade_length=bl, loop_height=lh)
