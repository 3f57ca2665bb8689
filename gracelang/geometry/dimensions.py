"""The default robot's gripper dimensions in the grasp frame, as plain numbers.

Read from the shipped `panda` description (gracelang/robots/shipped/panda.toml) through
`gracelang.robots`, which loads no numerical library, so that the parameter schemas of the
criteria (read by `gracec check` and the language server) can use them without numpy. Another
robot's numbers come from its own description: `gracelang.geometry.gripper.gripper_model`.
"""

from gracelang.robots import DEFAULT_ROBOT, resolve_robot

_GRIPPER = resolve_robot(DEFAULT_ROBOT).gripper

TCP_OFFSET = _GRIPPER.tcp_depth  # [m] hand base to the TCP, along +z
FINGER_MOUNT = _GRIPPER.finger.mount_depth  # [m] hand base to the finger joint, along +z
# [m] hand base to the fingertips along +z, as ACRONYM and Contact-GraspNet model the Panda
# (`panda_gripper_coords.yml`; ACRONYM's gripper collision mesh ends there). Other tools' grasp
# frames (graspnetAPI) are placed by their fingertips, so gracelang.io converts with this one.
FINGERTIP_DEPTH = _GRIPPER.fingertip_depth
FINGER_LENGTH = _GRIPPER.finger.length  # [m] along +z, finger joint to fingertip
FINGER_THICKNESS = _GRIPPER.finger.thickness  # [m] along x, from the inner pad outwards
FINGER_WIDTH = _GRIPPER.finger.width  # [m] along y
PAD_WIDTH = _GRIPPER.pad.width  # [m] along y, the rubber tip
PAD_LENGTH = _GRIPPER.pad.length  # [m] along z, the rubber tip
MAX_OPENING = _GRIPPER.max_opening  # [m] distance between the finger pads, fully open
# The pre-grasp: this far back along -z from the grasp. The executor moves there first and then
# straight in, so the reach criterion, the swept collision boxes, the sampler and the stability
# terms all take this one number (the paper's pre-grasp pose, 5 cm behind the grasp).
PREGRASP_DISTANCE = _GRIPPER.pregrasp_distance  # [m]
DEFAULT_PADDING = _GRIPPER.collision_padding  # [m] added on every side by `collision_boxes`
