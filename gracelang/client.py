"""A client of `gracec serve`: ask a warm service for grasps (standard library only).

    client = GraspClient("http://127.0.0.1:8642", timeout=30)
    answer = client.grasps("handover.grace", scene="shelf", seed=0)
    answer["grasps"][0]        # best grasp, 4 x 4, world frame
    answer["probabilities"]    # per criterion, one value per grasp
    client.grasps("handover.grace", scene="shelf", deadline=0.5)   # the best within 0.5 s
    client.grasps("handover.grace", scene="shelf", targets=["mug", "bowl"])["results"]
    client.grasps("handover.grace", scene="shelf", trajectories=1)["trajectories"][0]
    # {"rank": 1, "trajectory": {"format": "gracelang.trajectory", "joint_names": ..., ...}}

Every failure is a `ServiceError` that says what went wrong: the service could not be
reached, did not answer within `timeout` seconds, or refused the request (then `kind` and
`status` say why, and `diagnostics` holds the rendered .grace diagnostics if any).
Message format: docs/service.md.
"""

from __future__ import annotations

import http.client
import json
from typing import Any
from urllib.parse import urlsplit

from gracelang.errors import GraceError

__all__ = ["GraspClient", "ServiceError"]


class ServiceError(GraceError):
    """The grasp service could not be reached, timed out, or refused the request."""

    def __init__(
        self,
        message: str,
        kind: str = "transport",
        status: int | None = None,
        diagnostics: str = "",
    ) -> None:
        self.kind, self.status, self.diagnostics = kind, status, diagnostics
        super().__init__(message)


class GraspClient:
    """Requests to one service; `timeout` [s] bounds connecting and waiting for the answer."""

    def __init__(self, url: str = "http://127.0.0.1:8642", timeout: float = 60.0) -> None:
        parts = urlsplit(url)
        if parts.scheme != "http" or not parts.hostname:
            raise ServiceError(f"the service URL must look like http://HOST:PORT, got {url!r}")
        self.host, self.port = parts.hostname, parts.port or 80
        self.timeout = timeout

    def health(self) -> dict[str, Any]:
        return self._call("GET", "/health", None)

    def grasps(
        self,
        rules: str | None = None,
        *,
        text: str | None = None,
        scene: str | None = None,
        target: str | None = None,
        targets: list[str] | None = None,
        cloud: dict[str, Any] | None = None,
        clouds: list[dict[str, Any]] | None = None,
        method: str | None = None,
        overrides: dict[str, Any] | None = None,
        seed: int | None = None,
        deadline: float | None = None,
        trajectories: int | None = None,
        robot: str | None = None,
    ) -> dict[str, Any]:
        """Ranked grasps for rules (a path under the service's rules folder, or `text`) in a
        context (`scene` [+ `target`], or `cloud`: points, target_mask, T_world_base, ...), or
        for a batch (`scene` + `targets`, or `clouds`: the answer's `results`, one each, in
        order); `deadline` [s]: the best grasps the service finds within it; `trajectories`:
        the arm motions of that many best grasps of a scene (docs/trajectories.md's record);
        `robot`: a shipped robot's name (`gracec robots`; default the Panda) that the criteria
        model and the motions are planned for."""
        if (rules is None) == (text is None):
            raise ServiceError("give either a rules path or the rules text", "usage")
        if sum(x is not None for x in (scene, cloud, clouds)) != 1:
            raise ServiceError("give one of a scene, a cloud or clouds", "usage")
        if target is not None and targets is not None:
            raise ServiceError("give a target or targets, not both", "usage")
        context: dict[str, Any] = (
            {"scene": scene}
            if scene is not None
            else {"cloud": cloud}
            if cloud is not None
            else {"clouds": clouds}
        )
        if target is not None:
            context["target"] = target
        if targets is not None:
            context["targets"] = targets
        if robot is not None:
            context["robot"] = robot
        body: dict[str, Any] = {
            "rules": {"path": rules} if rules is not None else {"text": text},
            "context": context,
        }
        if method is not None:
            body["method"] = method
        if overrides:
            body["overrides"] = overrides
        if seed is not None:
            body["seed"] = seed
        if deadline is not None:
            body["deadline"] = deadline
        if trajectories is not None:
            body["trajectories"] = trajectories
        return self._call("POST", "/grasps", body)

    def _call(self, verb: str, path: str, body: dict[str, Any] | None) -> dict[str, Any]:
        where = f"http://{self.host}:{self.port}{path}"
        data = None if body is None else json.dumps(body, default=_to_list).encode()
        connection = http.client.HTTPConnection(self.host, self.port, timeout=self.timeout)
        try:
            headers = {"Content-Type": "application/json"} if data is not None else {}
            connection.request(verb, path, body=data, headers=headers)
            response = connection.getresponse()
            raw = response.read()
        except TimeoutError as e:
            raise ServiceError(f"{where} did not answer within {self.timeout} s", "timeout") from e
        except OSError as e:
            raise ServiceError(f"cannot reach the grasp service at {where}: {e}") from e
        finally:
            connection.close()
        try:
            answer = json.loads(raw)
        except (UnicodeDecodeError, json.JSONDecodeError) as e:
            raise ServiceError(
                f"{where} answered {response.status} with no JSON", "protocol"
            ) from e
        if response.status != 200 or not answer.get("ok"):
            error = answer.get("error", {})
            raise ServiceError(
                f"{where}: {error.get('message', response.reason)}",
                error.get("kind", "unknown"),
                response.status,
                error.get("diagnostics", ""),
            )
        return answer


def _to_list(value: Any) -> Any:
    """numpy arrays (and torch tensors) in a request become nested lists."""
    if hasattr(value, "tolist"):
        return value.tolist()
    raise TypeError(f"cannot send a {type(value).__name__} as JSON")
