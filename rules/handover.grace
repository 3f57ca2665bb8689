# rules/handover.grace — hand an object to a person (the paper's ranking).
#
# Stability first; then the arm must reach the grasp and the gripper stay clear; last, hold the
# object by the part that leaves the handle free for the person (blade, head, body).
hierarchy handover

criterion stable    = stability.net()
criterion reachable = execution.reach(omega_min = 0.001, ik_tolerance = 1 cm, pregrasp = 5 cm,
                                      sharpness = 1000)
criterion clear     = collision.boxes(clearance = 2.5 mm, sharpness = 1000)
criterion arm_clear = collision.robot(pregrasp = 5 cm)
criterion handover  = intention.region(task = "handover", radius = 3 cm)

priority 1: stable
priority 2: reachable and clear and arm_clear
priority 3: handover

optimize grace(samples = 50, steps = 10, inner_steps = 2)
