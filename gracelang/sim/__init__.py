"""Simulation: PyBullet worlds from scenes, perception, arm and floating-hand grasp trials.

The arm is the Panda, or any robot description's (`build_world(scene, robot="ur5e_2f85")`).

with build_world("shelf", seed=0) as world:
    context = perceive(world).context()          # what criteria see
    outcome = execute_grasp(world, T_world_grasp)  # TrialOutcome(success, category, ...)
    motion = plan_grasp(world, T_world_grasp).trajectory  # the same motion, not run
"""

from typing import TYPE_CHECKING

from gracelang.lazy import lazy_exports
from gracelang.scenes import Scene, SceneError, builtin_scenes, describe_scene, load_scene
from gracelang.sim import _quiet  # noqa: F401  (first: silences the pybullet banner)
from gracelang.sim.execute import execute_grasp, execute_grasps, plan_grasp
from gracelang.sim.floating import FloatingHand, floating_hand_trial
from gracelang.sim.handgrasps import reference_grasps
from gracelang.sim.outcome import (
    CATEGORIES,
    DISTURBED,
    GRASP_FAILURE,
    NO_GRASP,
    PLANNED,
    ROBOT_ERROR,
    SIM_ERROR,
    SUCCESS,
    TrialOutcome,
)
from gracelang.sim.perception import Perception, perceive
from gracelang.sim.validate import SceneCheck, check_scene
from gracelang.sim.world import SimError, World, build_world

# the pictures need matplotlib (~0.5 s to import): loaded when first asked for, so that a trial
# worker or a run without a picture never pays for it
_PICTURES = {
    "load_grasps_npz": "gracelang.sim.render",
    "render_scene_png": "gracelang.sim.render",
    "render_world_png": "gracelang.sim.render",
}
__getattr__ = lazy_exports(__name__, _PICTURES, globals())
if TYPE_CHECKING:
    from gracelang.sim.render import load_grasps_npz, render_scene_png, render_world_png

__all__ = [
    "CATEGORIES",
    "DISTURBED",
    "GRASP_FAILURE",
    "NO_GRASP",
    "PLANNED",
    "ROBOT_ERROR",
    "SIM_ERROR",
    "SUCCESS",
    "FloatingHand",
    "Perception",
    "Scene",
    "SceneCheck",
    "SceneError",
    "SimError",
    "TrialOutcome",
    "World",
    "build_world",
    "builtin_scenes",
    "check_scene",
    "describe_scene",
    "execute_grasp",
    "execute_grasps",
    "floating_hand_trial",
    "load_grasps_npz",
    "load_scene",
    "perceive",
    "plan_grasp",
    "reference_grasps",
    "render_scene_png",
    "render_world_png",
]
