# rules/handover_holds.grace — hand an object over: hold the blade, head or body, leaving the handle to the person; the variant WITHOUT a stability criterion.
#
# Same ranking as rules/handover.grace (the paper's S; E and C; N), with `stability.net` replaced
# by `holds`: the contact region between the finger pads must close on object points
# (intention.region with the "hold" task: any part, within 1 mm). Without some such criterion at
# the top, grasps that hover a centimetre beside the object satisfy reach, clearance and even the
# task region (its 3 cm gate), and the fingers close on air. `holds` says nothing about friction
# or balance: rules/handover.grace puts `stability.net` at the top instead.
# Clearance 4 mm instead of the paper's 2.5 mm: collision.boxes models the hand, not the arm, and
# on diner_blocked a steep grasp on the fork head that passed at 2.5 mm (p = 0.76) hit the table
# with the arm at the pre-grasp in simulation.
# The optimizer settings are small so that one case takes well under a minute on 2 cores.
hierarchy handover_holds

criterion holds     = intention.region(task = "hold", radius = 1 mm, sharpness = 1000)
criterion reachable = execution.reach(omega_min = 0.001, ik_tolerance = 1 cm, pregrasp = 5 cm,
                                      sharpness = 1000)
criterion clear     = collision.boxes(clearance = 4 mm, sharpness = 1000)
criterion arm_clear = collision.robot(pregrasp = 5 cm)
criterion handover  = intention.region(task = "handover", radius = 3 cm)

priority 1: holds
priority 2: reachable and clear and arm_clear
priority 3: handover

optimize grace(samples = 30, steps = 4, perturbations = 4, inner_steps = 1)
