"""`gracec serve`: the warm grasp service (grasps.py), its requests (requests.py) and its HTTP
transport (http.py); `gracelang.client` is its client."""

from gracelang.service.grasps import GraspService
from gracelang.service.http import make_server
from gracelang.service.requests import RequestError

__all__ = ["GraspService", "RequestError", "make_server"]
