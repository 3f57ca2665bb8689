# examples/reach_and_clear.grace — can the arm take the grasp, and does the hand stay clear?
#
# Used by criteria_on_arrays.py on point clouds a user supplies (no simulator): the gripper must
# keep 2.5 mm from every environment point first; then the Panda must reach the grasp and the
# pre-grasp 5 cm behind it at a well-conditioned configuration.
hierarchy reach_and_clear

criterion clear     = collision.boxes(clearance = 2.5 mm, sharpness = 1000)
criterion reachable = execution.reach(omega_min = 0.001, ik_tolerance = 1 cm, pregrasp = 5 cm,
                                      sharpness = 1000)

priority 1: clear
priority 2: reachable
