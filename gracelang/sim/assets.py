"""Writing library objects as OBJ files PyBullet can load, and the floating Panda hand URDF.

PyBullet turns an OBJ holding several `o` groups into a compound of convex hulls, which is how a
concave mug or bowl gets stable contact. Files go to a directory owned by the World.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pybullet_data

from gracelang.scenes.objects import PartedObject

PANDA_URDF = str(Path(pybullet_data.getDataPath()) / "franka_panda" / "panda.urdf")
_PANDA_MESHES = Path(pybullet_data.getDataPath()) / "franka_panda" / "meshes"


def _write_obj(path: Path, groups: list[tuple[str, np.ndarray, np.ndarray]]) -> None:
    lines, offset = [], 1
    for name, vertices, faces in groups:
        lines.append(f"o {name}")
        lines += [f"v {x:.6f} {y:.6f} {z:.6f}" for x, y, z in vertices]
        lines += [f"f {a + offset} {b + offset} {c + offset}" for a, b, c in faces]
        offset += len(vertices)
    path.write_text("\n".join(lines) + "\n")


def write_object_assets(obj: PartedObject, folder: Path, stem: str) -> tuple[str, list[str]]:
    """Write `stem_collision.obj` (one group per convex piece) and one visual OBJ per part."""
    collision = folder / f"{stem}_collision.obj"
    visuals = [str(folder / f"{stem}_{name}.obj") for name in obj.visual_parts]
    if collision.exists():  # written by an earlier build of the same world
        return str(collision), visuals
    _write_obj(
        collision, [(f"piece{k}", p.hull.vertices, p.hull.faces) for k, p in enumerate(obj.pieces)]
    )
    for path, (name, mesh) in zip(visuals, obj.part_meshes().items(), strict=True):
        _write_obj(Path(path), [(name, mesh.vertices, mesh.faces)])
    return str(collision), visuals


_HAND_URDF = """<?xml version="1.0"?>
<robot name="panda_hand_floating">
  <link name="panda_hand">
    <inertial><origin xyz="0 0 0"/><mass value="0.73"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <visual><geometry><mesh filename="{m}/visual/hand.obj"/></geometry></visual>
    <collision><geometry><mesh filename="{m}/collision/hand.obj"/></geometry></collision>
  </link>
  <link name="panda_leftfinger">
    <contact><friction_anchor/><stiffness value="30000.0"/><damping value="1000.0"/>
      <spinning_friction value="0.1"/><lateral_friction value="1.0"/></contact>
    <inertial><origin xyz="0 0.01 0.02"/><mass value="0.015"/>
      <inertia ixx="2.375e-6" ixy="0" ixz="0" iyy="2.375e-6" iyz="0" izz="7.5e-7"/></inertial>
    <visual><geometry><mesh filename="{m}/visual/finger.obj"/></geometry></visual>
    <collision><geometry><mesh filename="{m}/collision/finger.obj"/></geometry></collision>
  </link>
  <link name="panda_rightfinger">
    <contact><friction_anchor/><stiffness value="30000.0"/><damping value="1000.0"/>
      <spinning_friction value="0.1"/><lateral_friction value="1.0"/></contact>
    <inertial><origin xyz="0 -0.01 0.02"/><mass value="0.015"/>
      <inertia ixx="2.375e-6" ixy="0" ixz="0" iyy="2.375e-6" iyz="0" izz="7.5e-7"/></inertial>
    <visual><origin rpy="0 0 3.14159265359"/>
      <geometry><mesh filename="{m}/visual/finger.obj"/></geometry></visual>
    <collision><origin rpy="0 0 3.14159265359"/>
      <geometry><mesh filename="{m}/collision/finger.obj"/></geometry></collision>
  </link>
  <joint name="panda_finger_joint1" type="prismatic">
    <parent link="panda_hand"/><child link="panda_leftfinger"/>
    <origin xyz="0 0 0.0584"/><axis xyz="0 1 0"/>
    <limit effort="20" lower="0.0" upper="0.04" velocity="0.2"/>
  </joint>
  <joint name="panda_finger_joint2" type="prismatic">
    <parent link="panda_hand"/><child link="panda_rightfinger"/>
    <origin xyz="0 0 0.0584"/><axis xyz="0 -1 0"/>
    <limit effort="20" lower="0.0" upper="0.04" velocity="0.2"/>
  </joint>
</robot>
"""


def write_hand_urdf(folder: Path) -> str:
    """A URDF of the Panda hand alone (pybullet_data's meshes), for floating-hand trials."""
    path = folder / "panda_hand_floating.urdf"
    path.write_text(_HAND_URDF.format(m=_PANDA_MESHES.as_posix()))
    return str(path)
