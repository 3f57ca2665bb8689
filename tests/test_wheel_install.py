"""The wheel works outside the checkout: built, installed into a fresh venv and run from a folder
elsewhere.

The venv reaches this environment's dependencies through a `.pth` file, so nothing is downloaded
and only the wheel's own files decide what the installed `gracec` can do; gracelang itself comes
from the wheel (the checkout is on no path there).
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
import sysconfig
import zipfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).parents[1]
CHECKOUT_RULES = sorted(p.name for p in (ROOT / "rules").glob("*.grace"))

# the files the package reads at run time, named so that a missing one reads plainly
RUNTIME_DATA = (
    "gracelang/rules/handover.grace",
    "gracelang/rules/common.grace",
    "gracelang/grammar/grace.lark",
    "gracelang/criteria/stability/weights/stability_net.pt",
    "gracelang/criteria/stability/weights/grippers/"  # the 2F-85's, by its gripper hash
    "7982d74dfc23975a7f9d0bb438e1dc3f8407bcb721cd2e94c98bda34b082b940.pt",
    "gracelang/criteria/collision/arm_spheres.json",
    "gracelang/criteria/intention/tasks.toml",
    "gracelang/intent/lexicon.toml",
    "gracelang/intent/prototypes.toml",
    "gracelang/scenes/data/shelf.toml",
    "gracelang/report/assets/three.min.js",
    "gracelang/report/assets/viewer.js",
    "gracelang/py.typed",
)


@pytest.fixture(scope="module")
def wheel(tmp_path_factory: pytest.TempPathFactory) -> Path:
    folder = tmp_path_factory.mktemp("wheel")
    subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-q",
         "-w", str(folder), str(ROOT)],
        check=True, capture_output=True,
    )  # fmt: skip
    return next(folder.glob("gracelang-*.whl"))


@dataclass(frozen=True)
class Installed:
    venv: Path
    elsewhere: Path  # the current folder of every command: outside the checkout

    def run(self, *argv: str | Path, timeout: float = 120) -> subprocess.CompletedProcess[str]:
        env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
        return subprocess.run(
            [str(a) for a in argv], cwd=self.elsewhere, env=env, capture_output=True, text=True,
            timeout=timeout,
        )  # fmt: skip

    def gracec(self, *argv: str | Path, timeout: float = 120) -> subprocess.CompletedProcess[str]:
        return self.run(self.venv / "bin" / "gracec", *argv, timeout=timeout)


@pytest.fixture(scope="module")
def installed(wheel: Path, tmp_path_factory: pytest.TempPathFactory) -> Installed:
    """The wheel in a fresh venv (no pip of its own: this environment's pip installs into it)."""
    root = tmp_path_factory.mktemp("installed")
    venv = root / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(venv)], check=True)
    python = venv / "bin" / "python"
    site = subprocess.run(
        [python, "-c", "import sysconfig; print(sysconfig.get_path('purelib'))"],
        check=True, capture_output=True, text=True,
    ).stdout.strip()  # fmt: skip
    (Path(site) / "outer_dependencies.pth").write_text("\n".join(dependency_paths()) + "\n")
    subprocess.run(
        [sys.executable, "-m", "pip", "--python", str(python), "install", "-q", "--no-deps",
         "--no-index", str(wheel)],
        check=True, capture_output=True,
    )  # fmt: skip
    elsewhere = root / "elsewhere"
    elsewhere.mkdir()
    return Installed(venv, elsewhere)


def dependency_paths() -> list[str]:
    """This environment's site-packages and the folders its `.pth` files add inside them
    (pinocchio's cmeel prefix), without an editable install's checkout."""
    sites = [Path(sysconfig.get_path(k)) for k in ("purelib", "platlib")]
    inside = (p for p in sys.path if any(Path(p).is_relative_to(site) for site in sites))
    return list(dict.fromkeys(inside))


def test_the_wheel_holds_every_file_the_package_reads(wheel: Path) -> None:
    names = set(zipfile.ZipFile(wheel).namelist())
    assert [name for name in RUNTIME_DATA if name not in names] == []
    package = {
        "gracelang/" + p.relative_to(ROOT / "gracelang").as_posix()
        for p in (ROOT / "gracelang").rglob("*")
        if p.is_file() and "__pycache__" not in p.parts
    }
    rules = {"gracelang/rules/" + p.relative_to(ROOT / "rules").as_posix()
             for p in (ROOT / "rules").rglob("*") if p.is_file()}  # fmt: skip
    assert sorted(package - names) == [] and sorted(rules - names) == []


def test_the_installed_gracelang_is_the_wheel(installed: Installed) -> None:
    done = installed.run(
        installed.venv / "bin" / "python",
        "-c",
        "import gracelang, gracelang.shipped_rules as s; print(gracelang.__file__, s.folder())",
    )
    assert done.returncode == 0, done.stderr
    module, folder = done.stdout.split()
    assert Path(module).is_relative_to(installed.venv), module
    assert Path(folder).is_relative_to(installed.venv) and Path(folder).name == "rules"


def test_check_rules_and_init_work_outside_the_checkout(installed: Installed) -> None:
    done = installed.gracec("check", "handover")
    assert done.returncode == 0, done.stderr
    assert re.search(r"/gracelang/rules/handover\.grace: ok \(3 levels, 5 criteria\)", done.stdout)

    done = installed.gracec("check", "rules/handover.grace")  # a checkout's path: not here
    assert done.returncode == 1 and "did you mean 'handover'?" in done.stderr

    done = installed.gracec("rules")
    assert done.returncode == 0, done.stderr
    levels = r"^ +handover +stable > reachable & clear & arm_clear > handover$"
    assert re.search(levels, done.stdout, re.MULTILINE), done.stdout

    mine = installed.elsewhere / "mine"
    done = installed.gracec("init", mine)
    assert done.returncode == 0, done.stderr
    assert sorted(p.name for p in mine.glob("*.grace")) == CHECKOUT_RULES
    done = installed.gracec("check", *sorted(mine.glob("*.grace")))
    assert done.returncode == 0, done.stderr
    assert done.stdout.count(": ok (") == len(CHECKOUT_RULES)
    assert installed.gracec("init", mine).returncode == 2  # never overwrites unasked


@pytest.mark.slow
def test_a_run_and_rank_work_outside_the_checkout(installed: Installed) -> None:
    """A small optimize-only run on the shelf, then its first grasps ranked from a .npy file."""
    folder = installed.elsewhere / "run"
    done = installed.gracec(
        "handover", "--scene", "shelf", "--no-execute", "--samples", "10", "--steps", "1",
        "--inner-steps", "1", "--pool", "0", "--top", "4", "--out", folder, timeout=600,
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert f"run folder: {folder}" in done.stdout
    with np.load(folder / "grasps.npz") as saved:
        poses = saved["transforms"][:4]
    assert poses.shape == (4, 4, 4)
    grasps = installed.elsewhere / "grasps.npy"
    np.save(grasps, poses)

    ranked = installed.elsewhere / "ranked"
    done = installed.gracec(
        "rank", "handover", "--grasps", grasps, "--scene", "shelf", "--top", "4",
        "--out", ranked, timeout=600,
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert "4 grasps" in done.stdout and "ranked by U" in done.stdout
    with np.load(ranked / "grasps.npz") as saved:
        assert saved["transforms"].shape == (4, 4, 4)
