"""The Panda hand's dimensions in the grasp frame, as plain numbers (docs/architecture.md, Frames).

`gripper.py` builds the hand's boxes and regions from these; they are kept apart only so that
the parameter schemas of the criteria (read by `gracec check` and the language server) can use
them without loading numpy. Sources of the numbers: see `gripper.py`.
"""

TCP_OFFSET = 0.1034  # [m] hand base to the TCP, along +z
FINGER_MOUNT = 0.0584  # [m] hand base to the finger joint, along +z
# [m] hand base to the fingertips along +z, as ACRONYM and Contact-GraspNet model the Panda
# (`panda_gripper_coords.yml`; ACRONYM's gripper collision mesh ends there). Other tools' grasp
# frames (graspnetAPI) are placed by their fingertips, so gracelang.io converts with this one.
FINGERTIP_DEPTH = 0.1122
FINGER_LENGTH = 0.0545  # [m] along +z, finger joint to fingertip
FINGER_THICKNESS = 0.0264  # [m] along x, from the inner pad outwards
FINGER_WIDTH = 0.022  # [m] along y
PAD_WIDTH = 0.0175  # [m] along y, the rubber tip
PAD_LENGTH = 0.0185  # [m] along z, the rubber tip
MAX_OPENING = 0.08  # [m] distance between the finger pads, fully open
# The pre-grasp: this far back along -z from the grasp. The executor moves there first and then
# straight in, so the reach criterion, the swept collision boxes, the sampler and the stability
# terms all take this one number (the paper's pre-grasp pose, 5 cm behind the grasp).
PREGRASP_DISTANCE = 0.05  # [m]
DEFAULT_PADDING = 0.002  # [m] added on every side by `collision_boxes`
