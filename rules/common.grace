# rules/common.grace — criteria shared by the other rule files (bring them in with `use`).
# Its priorities are never read by a file that uses it; this one is a valid hierarchy on its own.
hierarchy common

criterion stable    = stability.net()
criterion reachable = execution.reach(omega_min = 0.001, ik_tolerance = 1 cm, pregrasp = 5 cm,
                                      sharpness = 1000)
criterion clear     = collision.boxes(clearance = 2.5 mm, sharpness = 1000)
# the whole arm at the IK solutions `reachable` finds (the same pre-grasp: solved once, shared)
criterion arm_clear = collision.robot(pregrasp = 5 cm)

priority 1: stable
priority 2: reachable and clear and arm_clear
