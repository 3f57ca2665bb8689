"""`gracec serve`: the warm grasp service (grasps.py), its requests (requests.py), caps
(limits.py), replies (replies.py), worker processes (workers.py), its HTTP transport (http.py)
and its Ray Serve application (ray_serve.py, imported only by `gracec serve --ray`: it needs
Ray); `gracelang.client` is its client."""

from gracelang.service.grasps import GraspService
from gracelang.service.http import make_pool_server, make_server
from gracelang.service.limits import Limits
from gracelang.service.requests import LimitError, RequestError
from gracelang.service.workers import WorkerPool

__all__ = [
    "GraspService",
    "LimitError",
    "Limits",
    "RequestError",
    "WorkerPool",
    "make_pool_server",
    "make_server",
]
