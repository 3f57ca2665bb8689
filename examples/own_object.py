"""Your own object in a scene: a mug mesh you made, with named parts, on a table.

    python examples/own_object.py [FOLDER]          # writes FOLDER (default: own_object/)
    gracec rules/sec.grace --scene own_object/scene.toml
    gracec rules/handover.grace --scene own_object/scene.toml --say "hand me the mug"

Writes `mug.obj` (made here with trimesh; any OBJ, STL, PLY or GLB of yours works the same way)
and `scene.toml`, which places it on a table with two part boxes (handle, rim) so that
`intention.region` knows where the handle is. See docs/own-object.md.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import trimesh

SCENE = """# A user's mesh object on a table (docs/own-object.md)
[scene]
name = "own_mug"
targets = ["mug"]
floor_z = -0.75

[[fixture]]
type = "table"
position = [0.6, 0, 0]
size = [0.7, 1.0]
thickness = 0.04

[[object]]
name = "mug"
mesh = "mug.obj"          # relative to this file; the mesh is in metres (else: scale = 0.001)
kind = "mug"              # use the task table's mug rows
mass = 0.25               # [kg]
position = [0.55, 0.0, 0.0]
yaw = 1.0

[[object.part]]           # boxes in the mesh's own frame [m]: xmin, ymin, zmin, xmax, ymax, zmax
name = "handle"
box = [0.042, -0.02, 0.0, 0.1, 0.02, 0.1]

[[object.part]]
name = "rim"
box = [-0.05, -0.05, 0.085, 0.05, 0.05, 0.11]
"""


def mug() -> trimesh.Trimesh:
    """A 4 cm radius, 10 cm tall cup with a ring handle, bottom at z = 0."""
    profile = [(0, 0), (0.04, 0), (0.04, 0.1), (0.035, 0.1), (0.035, 0.008), (0, 0.008)]
    cup = trimesh.creation.revolve(np.array(profile), sections=32)
    handle = trimesh.creation.torus(0.026, 0.006, major_sections=24, minor_sections=8)
    handle.apply_transform(trimesh.transformations.rotation_matrix(np.pi / 2, [1, 0, 0]))
    handle.apply_translation([0.052, 0, 0.05])
    return trimesh.util.concatenate([cup, handle])


def main() -> None:
    folder = Path(sys.argv[1] if len(sys.argv) > 1 else "own_object")
    folder.mkdir(parents=True, exist_ok=True)
    mug().export(folder / "mug.obj")
    (folder / "scene.toml").write_text(SCENE)
    print(f"wrote {folder / 'mug.obj'} and {folder / 'scene.toml'}")
    print(f"run:  gracec rules/sec.grace --scene {folder / 'scene.toml'}")


if __name__ == "__main__":
    main()
