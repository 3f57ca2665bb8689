# rules/handover_safe.grace — hand an object to a person; a knife or scissors never by its handle.
#
# The ranking is rules/handover.grace's: a grasp that leaves the handle free outranks one that
# does not, but where no such grasp is feasible the best is still one on the handle. For a knife
# or scissors that grasp must not be returned, since the person takes the handle: the
# requirement keeps every returned grasp off it, and where no feasible grasp keeps off it the run
# returns none. `handle_free` is the handover region (prefer the blade, avoid the handle) with a
# threshold of 0.98: over 16,000 grasps sampled on a knife and on scissors, p > 0.98 never held
# with a handle point within 2 mm of the fingers' contact region, and held for about nine in ten
# of the grasps with no handle point inside it.
hierarchy handover_safe

criterion stable      = stability.net()
criterion reachable   = execution.reach(omega_min = 0.001, ik_tolerance = 1 cm, pregrasp = 5 cm,
                                        sharpness = 1000)
criterion clear       = collision.boxes(clearance = 2.5 mm, sharpness = 1000)
criterion arm_clear   = collision.robot(pregrasp = 5 cm)
criterion handover    = intention.region(task = "handover", radius = 3 cm)
criterion handle_free = intention.region(task = "handover", radius = 3 cm)

priority 1: stable
priority 2: reachable and clear and arm_clear
priority 3: handover

require handle_free >= 0.98 when kind = "knife" or kind = "scissors"

optimize grace(samples = 50, steps = 10, inner_steps = 2)
