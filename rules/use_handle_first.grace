# rules/use_handle_first.grace — rules/use.grace with the intention raised above feasibility:
# a what-if for `gracec compare rules/use.grace rules/use_handle_first.grace --scene conflict_tool`.
# Holding the tool by its handle outranks reaching it and staying clear.
hierarchy use_handle_first
use "common.grace"

criterion by_handle = intention.region(task = "use", radius = 3 cm)

priority 1: stable
priority 2: by_handle
priority 3: reachable and clear and arm_clear

optimize grace(samples = 50, steps = 10, inner_steps = 2)
