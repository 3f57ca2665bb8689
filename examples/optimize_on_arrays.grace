# examples/optimize_on_arrays.grace — used by optimize_on_arrays.py on clouds a user supplies.
hierarchy arrays

criterion clear     = collision.boxes(clearance = 2.5 mm)
criterion reachable = execution.reach(pregrasp = 5 cm)

priority 1: clear
priority 2: reachable

optimize grace(samples = 20, steps = 4, inner_steps = 2, perturbations = 4)
