"""Stability weights: dataset generator, dataset reader, training script, and the whole run for
any robot's gripper (`robot_weights.py`, `gracec train stability`).

A stage of its own (training → sim, criteria; docs/architecture.md): nothing in the criteria
imports it; only `label.py` touches the simulator (PyBullet), and only inside the generator's
worker processes. See docs/stability.md for the commands.
"""
