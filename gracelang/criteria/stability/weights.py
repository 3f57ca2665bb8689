"""Loading the network weights: the shipped file inside the package, or a user's, offline.

Weights are a plain state dict of tensors read with `torch.load(weights_only=True)`, which
refuses pickled code; the JSON card beside them gives the architecture.
"""

from __future__ import annotations

import functools
import json
from pathlib import Path

import torch

from gracelang.criteria.stability.model import StabilityNet
from gracelang.errors import BackendError

SHIPPED = Path(__file__).parent / "weights" / "stability_net.pt"


def card_path(weights: Path) -> Path:
    return weights.with_suffix(".json")


@functools.lru_cache(maxsize=4)
def load_network(path: str = "", double: bool = False) -> StabilityNet:
    """The network in eval mode with its weights loaded; `path` empty means the shipped weights.

    `double` gives a float64 copy (gradient checks); the criterion runs in float32.
    """
    weights = Path(path) if path else SHIPPED
    try:
        card = json.loads(card_path(weights).read_text())
        state = torch.load(weights, map_location="cpu", weights_only=True)
        model = StabilityNet(**card["architecture"])
        model.load_state_dict(state)
    except (OSError, ValueError, KeyError, RuntimeError) as e:
        raise BackendError("stability.net", f"cannot load weights {weights}: {e}") from e
    model.eval()
    if double:
        model.double()
    for parameter in model.parameters():
        parameter.requires_grad_(False)  # gradients flow to the grasps, never to the weights
    return model
