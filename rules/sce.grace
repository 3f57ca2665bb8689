# rules/sce.grace — Table V variant S > C > E: clearance outranks reachability.
hierarchy sce
use "common.grace"

priority 1: stable
priority 2: clear and arm_clear
priority 3: reachable
