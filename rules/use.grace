# rules/use.grace — grasp a tool so that it can be used: by the handle (spatula, pan, knife).
hierarchy use
use "common.grace"

criterion by_handle = intention.region(task = "use", radius = 3 cm)

priority 1: stable
priority 2: reachable and clear and arm_clear
priority 3: by_handle

optimize grace(samples = 50, steps = 10, inner_steps = 2)
