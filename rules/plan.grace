# rules/plan.grace — stable, then a way from home to the pre-grasp, then executable and
# collision-free: sec.grace with execution.plan above execution.reach.
hierarchy plan
use "common.grace"

# the arm's paths from the ready pose to the pre-grasp `reachable` solves (shared IK)
criterion path = execution.plan(pregrasp = 5 cm)

priority 1: stable
priority 2: path
priority 3: reachable and clear and arm_clear

optimize grace(samples = 50, steps = 10, inner_steps = 2)
