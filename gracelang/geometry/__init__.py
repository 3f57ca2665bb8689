"""Batched SE(3) in torch and the Panda hand model in the grasp frame."""
