"""`gracec serve --ray local|ADDRESS`: the grasp service as a Ray Serve application.

Behind Ray Serve's HTTP proxy, `GraspFront` (one replica, no CPU of its own) checks and reads
each request as `http.py` does and hands its bytes to one of N `GraspReplica` deployments of
one replica each (one CPU each, placed by Ray on whichever machines of the cluster have one).
Every replica holds a warm `GraspService` of its own: compiled rules, perceived contexts and the
criteria's caches, nothing shared. The statuses and bodies are those of the standard-library
server (`replies.py`: the checks before a body is read, `respond`, `health`), so
`gracelang.client.GraspClient` talks to it unchanged.

The front routes as `--workers` does (`workers.route`): a request goes to the replica that last
served its context unless another has fewer requests in hand, then to the least busy one; with
`QUEUE_PER_WORKER` in hand everywhere the answer is 503 `busy`. With `autoscale` > 1 each of the
N deployments scales out: Serve's autoscaler starts more replicas of it (up to `autoscale`)
while its requests queue and stops them when it is idle, and the front lets it hold
`QUEUE_PER_WORKER` requests per replica it may grow to. Routing changes only the speed:
an answer depends on the request alone, so every replica gives the same grasps for the same
request and seed. A replica that dies is started again by Serve, which sends the requests it
held to it again; where Serve gives up, they are answered with 500 `worker-crashed`. Taking
the deployment down (`RayService.close`: Ctrl-C or SIGTERM) first drains the front: it answers
new requests with 503 `shutting-down`, as `--workers` does, and waits up to `DRAIN_WAIT` for
the requests in hand to be answered. Ray is imported only here, when `--ray` asks for it
(`pip install 'gracelang[serve]'`).
"""

from __future__ import annotations

import asyncio
import contextlib
import json
import os
import socket
import time
from collections import OrderedDict
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from gracelang.errors import require_module
from gracelang.service.http import READ_TIMEOUT
from gracelang.service.limits import Limits
from gracelang.service.replies import bad, health, refuse_post, respond
from gracelang.service.workers import QUEUE_PER_WORKER, context_key, route

APP = "gracelang"  # the Serve application's name on the cluster
HEALTH_TIMEOUT = 5.0  # [s] for a replica to tell its state; else it is reported not alive
FRONT_REQUESTS = 256  # requests the front holds at once (reading, waiting for a replica)
REPLICA_HEADER = "X-Gracelang-Replica"  # which replica answered: host:pid
INSTALL = "pip install 'gracelang[serve]'"
# Serve's autoscaler (`autoscale` > 1): a replica per request in hand, decided on the last
# seconds' load, so that a burst gets replicas while it lasts; idle replicas stop after a minute
UPSCALE_DELAY = 1.0  # [s]
DOWNSCALE_DELAY = 60.0  # [s]
LOOK_BACK = 2.0  # [s]
DRAIN_WAIT = 30.0  # [s] the requests in hand get to be answered when the deployment goes down
DRAIN_POLL = 0.05  # [s]


class GraspReplica:
    """One replica: a warm service answering one grasp request at a time (in a thread, so that
    its health is answered while it works)."""

    def __init__(self, rules_dir: str, limits: Limits) -> None:
        import torch

        from gracelang.service.grasps import GraspService

        torch.set_num_threads(int(os.environ.get("GRACE_THREADS", "1")))
        import gracelang.optim  # noqa: F401  (warm: the optimizer and torch loaded before serving)

        self.service = GraspService(rules_dir, limits)
        self.name = f"{socket.gethostname()}:{os.getpid()}"
        self.served = 0
        self._turn = asyncio.Lock()

    async def answer(self, data: bytes, arrived: float) -> tuple[int, dict[str, Any], str]:
        """`respond`'s status and body for the request bytes `data`, and this replica's name."""
        async with self._turn:
            status, body = await asyncio.to_thread(respond, self.service, data, arrived)
            self.served += 1
        return int(status), body, self.name

    async def health(self) -> dict[str, Any]:
        state = health(self.service)
        return {"replica": self.name, "served": self.served, "contexts": state["contexts"]}


class GraspFront:
    """The ingress: `GET /health` and `POST /grasps` as Starlette requests, each answered by
    one of the `replicas` (deployment handles), routed by context."""

    def __init__(self, rules_dir: str, limits: Limits, autoscale: int, *replicas: Any) -> None:
        self.rules_dir, self.limits, self.replicas = rules_dir, limits, replicas
        self.queue = QUEUE_PER_WORKER * autoscale  # requests a deployment may hold
        self.busy = [0] * len(replicas)
        self.affinity: OrderedDict[str, int] = OrderedDict()
        self.draining = False

    async def drain(self, wait: float = DRAIN_WAIT) -> int:
        """Refuse new requests (503 `shutting-down`) and wait up to `wait` [s] for those in
        hand to be answered; returns how many are still in hand."""
        self.draining = True
        until = time.monotonic() + wait
        while sum(self.busy) and time.monotonic() < until:
            await asyncio.sleep(DRAIN_POLL)
        return sum(self.busy)

    async def __call__(self, request: Any) -> Any:
        arrived = time.time()  # the deadline counts from here, waiting for a replica included
        path, method = request.url.path, request.method
        if method == "GET":
            if path != "/health":
                return _reply(404, bad("not-found", "GET /health only"))
            return _reply(200, await self._health())
        if method != "POST":
            return _reply(501, bad("bad-request", "GET /health or POST /grasps"))
        if self.draining:
            return _reply(503, bad("shutting-down", "the service is shutting down"))
        length = request.headers.get("content-length")
        refused = refuse_post(path, length)
        if refused is not None:
            return _reply(*refused)
        try:
            data = await asyncio.wait_for(request.body(), READ_TIMEOUT)
        except Exception:  # the client stalled or went away mid-request: nobody to answer
            return _reply(400, bad("bad-request", "the body did not arrive"))
        try:
            key = context_key(json.loads(data))
        except (UnicodeDecodeError, json.JSONDecodeError):
            key = ""  # the replica answers it with `bad-json`
        index = route(self.busy, self.affinity, key, self.queue)
        if index is None:
            limit = self.queue * len(self.busy)
            message = f"all replicas have {self.queue} requests in hand ({limit} in all)"
            return _reply(503, bad("busy", message + "; retry later"))
        self.busy[index] += 1
        from ray.exceptions import RayTaskError

        try:
            status, body, replica = await self.replicas[index].answer.remote(data, arrived)
        except RayTaskError as e:  # a bug in the replica's code: `respond` itself never raises
            return _reply(500, bad("internal", str(e.cause if e.cause is not None else e)))
        except Exception as e:  # RayActorError and kin: Serve starts the replica again
            for held in [k for k, i in self.affinity.items() if i == index]:
                del self.affinity[held]
            message = f"replica {index} stopped while it held this request ({type(e).__name__}); "
            message += "it is being restarted: the request may be sent again"
            return _reply(500, bad("worker-crashed", message))
        finally:
            self.busy[index] -= 1
        return _reply(status, body, replica)

    async def _health(self) -> dict[str, Any]:
        """`http.py`'s pooled health: the folder, each replica's state, the caps."""
        asked = (
            asyncio.wait_for(_awaited(r.health.remote()), HEALTH_TIMEOUT) for r in self.replicas
        )
        states = await asyncio.gather(*asked, return_exceptions=True)
        replicas = []
        for index, state in enumerate(states):
            alive = isinstance(state, dict)
            replicas.append(
                {"index": index, "alive": alive, "busy": self.busy[index]}
                | (state if isinstance(state, dict) else {})
            )
        return {
            "ok": not self.draining,
            "rules_dir": self.rules_dir,
            "replicas": replicas,
            "limits": self.limits.as_dict(),
        }


async def _awaited(response: Any) -> Any:
    return await response


def _reply(status: int, body: dict[str, Any], replica: str = "") -> Any:
    from starlette.responses import Response

    headers = {"Connection": "close"}  # one request a connection, as the standard library's
    if replica:
        headers[REPLICA_HEADER] = replica
    content = json.dumps(body).encode()
    return Response(content, int(status), headers, media_type="application/json")


@dataclass
class RayService:
    """A running deployment: its URL, and `close` to take it down (and a local Ray with it)."""

    url: str
    replicas: int
    local: bool
    autoscale: int = 1  # the most replicas each of the `replicas` deployments may grow to

    def close(self) -> None:
        """Drain the front (`GraspFront.drain`), then take the application down (and a local
        Ray instance with it)."""
        import ray
        from ray import serve

        try:
            with contextlib.suppress(Exception):  # a front that is gone has nothing to drain
                serve.get_app_handle(APP).drain.remote().result(timeout_s=DRAIN_WAIT + 5)
            if self.local:
                serve.shutdown()
            else:
                serve.delete(APP)
        finally:
            ray.shutdown()


def import_serve() -> Any:
    """Ray Serve, or a BackendUnavailableError with the install line."""
    return require_module("ray.serve", "ray", "'gracelang[serve]'", "Ray Serve is not installed")


def start(
    address: str,
    rules_dir: str | Path,
    limits: Limits,
    replicas: int = 1,
    host: str = "127.0.0.1",
    port: int = 8642,
    cpus: int | None = None,
    autoscale: int = 1,
) -> RayService:
    """Deploy `replicas` warm services reading `rules_dir` on Ray (`address`, or "local": a
    Ray instance started here with `cpus` CPUs), behind Serve's proxy on host:port (port 0:
    a free one); returns once every replica is ready. With `autoscale` > 1 each deployment
    grows to that many replicas under load. A deployment that fails is taken down (and a
    local Ray with it) before the error is raised."""
    if autoscale < 1:
        raise ValueError(f"autoscale must be at least 1, got {autoscale}")
    serve = import_serve()
    import ray

    if not ray.is_initialized():
        ray.init(**_init_args(address, cpus))
    port = _free_port(host) if port == 0 else port
    deployed = RayService(f"http://{host}:{port}", replicas, address == "local", autoscale)
    try:
        serve.start(http_options={"host": host, "port": port})
        serve.run(_application(Path(rules_dir).resolve(), limits, replicas, autoscale), name=APP)
    except BaseException:
        with contextlib.suppress(Exception):  # the deployment's own error is the one to see
            deployed.close()
        raise
    return deployed


def _application(folder: Path, limits: Limits, replicas: int, autoscale: int = 1) -> Any:
    """The front bound to `replicas` deployments of `GraspReplica`: one replica each, or
    1 .. `autoscale` by Serve's autoscaler."""
    from ray import serve

    scaling: dict[str, Any] = {"num_replicas": 1}
    if autoscale > 1:
        scaling = {
            "autoscaling_config": {
                "min_replicas": 1,
                "initial_replicas": 1,
                "max_replicas": autoscale,
                "target_ongoing_requests": 1,
                "upscale_delay_s": UPSCALE_DELAY,
                "downscale_delay_s": DOWNSCALE_DELAY,
                "look_back_period_s": LOOK_BACK,
            }
        }
    grasps = serve.deployment(
        GraspReplica,
        max_ongoing_requests=QUEUE_PER_WORKER + 1,  # the front's requests and a health call
        ray_actor_options={"num_cpus": 1},
        **scaling,
    )
    front = serve.deployment(
        GraspFront,
        name="front",
        num_replicas=1,
        max_ongoing_requests=FRONT_REQUESTS,
        ray_actor_options={"num_cpus": 0},
    )
    bound = [grasps.options(name=f"grasps-{i}").bind(str(folder), limits) for i in range(replicas)]
    return front.bind(str(folder), limits, autoscale, *bound)


def _init_args(address: str, cpus: int | None) -> dict[str, Any]:
    """`ray.init`'s arguments: connect to `address`, or start a quiet local instance whose
    workers import this very gracelang."""
    if address != "local":
        return {"address": address, "log_to_driver": False}
    os.environ.setdefault("RAY_worker_niceness", "0")  # Ray nices workers to 15 by default
    root = str(Path(__file__).resolve().parents[2])
    path = os.pathsep.join(p for p in (root, os.environ.get("PYTHONPATH")) if p)
    return {
        "num_cpus": cpus or os.cpu_count(),
        "include_dashboard": False,
        "log_to_driver": False,
        "runtime_env": {"env_vars": {"PYTHONPATH": path}},
    }


def _free_port(host: str) -> int:
    with socket.socket() as s:
        s.bind((host, 0))
        return int(s.getsockname()[1])
