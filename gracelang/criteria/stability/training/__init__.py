"""Rebuilding the shipped stability network: dataset generator, dataset reader, training script.

Nothing in the criteria imports this package; only `label.py` touches the simulator (PyBullet),
and only inside the generator's worker processes. See docs/stability.md for the commands.
"""
