# rules/tasks.grace — one file for handing an object over and for using it.
#
# In a handover (`--say "hand me the knife"`) it is rules/handover.grace: stability, then reach
# and clearance, then a hold that leaves the handle to the person. To use a tool it is
# rules/use.grace: the same first two priorities, then a hold by the handle. With any other
# task, or none, the third priority is left out.
hierarchy tasks

criterion stable    = stability.net()
criterion reachable = execution.reach(omega_min = 0.001, ik_tolerance = 1 cm, pregrasp = 5 cm,
                                      sharpness = 1000)
criterion clear     = collision.boxes(clearance = 2.5 mm, sharpness = 1000)
criterion arm_clear = collision.robot(pregrasp = 5 cm)
criterion handover  = intention.region(task = "handover", radius = 3 cm)
criterion by_handle = intention.region(task = "use", radius = 3 cm)

priority 1: stable
priority 2: reachable and clear and arm_clear
priority 3: handover when task = "handover"
priority 3: by_handle when task = "use"

optimize grace(samples = 50, steps = 10, inner_steps = 2)
