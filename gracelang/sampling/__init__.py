"""Grasp samplers q0: where GRaCE-OPT and the baselines start."""

from gracelang.sampling.antipodal import AntipodalSampler
from gracelang.sampling.base import Sampler, SamplingError
from gracelang.sampling.normals import estimate_normals

__all__ = ["AntipodalSampler", "Sampler", "SamplingError", "estimate_normals"]
