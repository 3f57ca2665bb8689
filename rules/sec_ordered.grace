# rules/sec_ordered.grace — Table V variant S > E > C: reachability outranks clearance.
hierarchy sec_ordered
use "common.grace"

priority 1: stable
priority 2: reachable
priority 3: clear and arm_clear
