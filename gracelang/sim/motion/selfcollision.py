"""The arm's self-collision pairs: every pair of its links with collision geometry, less the
pairs the robot's SRDF disables (adjacent links, and pairs that can never or always touch).

The Panda's SRDF is example-robot-data's `panda_description/srdf/panda.srdf`; its link names are
those of pybullet_data's Panda URDF.
"""

from __future__ import annotations

import itertools
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import pybullet as pb

PANDA_SRDF = "example-robot-data/robots/panda_description/srdf/panda.srdf"


def find_panda_srdf() -> Path | None:
    """The example-robot-data Panda SRDF (its wheel installs it under `cmeel.prefix/share` in
    site-packages), or None where it is not installed."""
    for base in (sys.prefix, *sys.path):
        for share in (Path(base) / "cmeel.prefix" / "share", Path(base) / "share"):
            if (share / PANDA_SRDF).is_file():
                return share / PANDA_SRDF
    return None


def disabled_pairs(srdf: Path) -> set[frozenset[str]]:
    """The link pairs the SRDF's `disable_collisions` elements name."""
    root = ET.parse(srdf).getroot()
    return {
        frozenset((e.attrib["link1"], e.attrib["link2"])) for e in root.iter("disable_collisions")
    }


def link_pairs(body: int, client: int, srdf: Path | None) -> list[tuple[int, int]]:
    """(link, link) indices of `body` (the base is -1) to check against each other: the links
    with a collision shape, every pair not disabled by `srdf`; none without an SRDF."""
    if srdf is None:
        return []
    disabled = disabled_pairs(srdf)
    names = {-1: pb.getBodyInfo(body, physicsClientId=client)[0].decode()}
    for j in range(pb.getNumJoints(body, physicsClientId=client)):
        names[j] = pb.getJointInfo(body, j, physicsClientId=client)[12].decode()
    shaped = [
        link for link in names if pb.getCollisionShapeData(body, link, physicsClientId=client)
    ]
    return [
        (a, b)
        for a, b in itertools.combinations(shaped, 2)
        if frozenset((names[a], names[b])) not in disabled
    ]
