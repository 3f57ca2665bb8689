# rules/sec.grace — stable, then executable and collision-free (the paper's S; E and C).
hierarchy sec
use "common.grace"

priority 1: stable
priority 2: reachable and clear and arm_clear

optimize grace(samples = 50, steps = 10, inner_steps = 2)
