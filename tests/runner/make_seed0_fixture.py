"""Write `fixtures/handover_shelf_seed0.json`: the main job's seed-0 shelf run, executed
serially, and the digest of the perception it optimized on (see `seed0_testkit`).

Rerun only where the pinned run cannot hold: on a machine whose perception digest differs from
the fixture's (the slow test says so), or after a change that is meant to move the grasps, whose
commit then says why the new grasps are right. From the repository root:

    python tests/runner/make_seed0_fixture.py
"""

from __future__ import annotations

import json
import subprocess
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parents[2]))  # this checkout's gracelang
sys.path.insert(0, str(Path(__file__).parent))
from seed0_testkit import REFERENCE, ROOT, perceived, perception_digest, request

from gracelang.runner import run_job


def main() -> None:
    with tempfile.TemporaryDirectory() as out:
        outcome = run_job(request(Path(out), workers=1))
    result = outcome.result
    assert result is not None, outcome.report.no_grasp_reason
    commit = subprocess.run(
        ["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True, text=True
    ).stdout.strip()
    reference = {
        "made_by": f"tests/runner/make_seed0_fixture.py at commit {commit} (serial execution)",
        "perception_sha256": perception_digest(perceived()),
        "executed": [
            {
                "rank": e.rank,
                "utility": e.utility,
                "success": e.success,
                "category": e.category,
                "detail": e.detail.split(":")[0],
            }
            for e in outcome.report.executed
        ],
        "transforms": result.grasps[:10].numpy().tolist(),
        "utility": result.utility[:10].tolist(),
        "level_satisfied": result.level_satisfied[:10].tolist(),
    }
    REFERENCE.write_text(json.dumps(reference, indent=1) + "\n")
    print(f"wrote {REFERENCE}")


if __name__ == "__main__":
    main()
