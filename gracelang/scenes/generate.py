"""Generated scene families: seeded layouts that nobody tuned for (`gen-shelf:7`, `gen-table:3`).

Each family draws furniture, clutter from the object library and a target from one seed, and
places the furniture around the robot so that the target lies in the arm's reach band (0.4 to
0.75 m from the base, at a height the arm reaches) without being in front of it: at an angle of
up to ±65° and, for shelves, turned up to ±35° off facing the robot. Objects stand upright on
their bottom-centre frame at random yaws, apart by their footprints; the world settles them when
it is built. Nothing here imports the simulator: `load_scene("gen-shelf:7")` returns a `Scene`.

    gen-table:SEED   a table with up to 9 objects, the robot at table height
    gen-shelf:SEED   a shelf with 1 to 3 boards at random heights and depth, up to 6 upright
                     objects a board, the target on a random board
    gen-box:SEED     an open container on a table, up to 8 small objects inside
    gen-lying:SEED   a table as gen-table's with a thin shape lying on its side as the target (a
                     rod, capsule, marker, bottle or bar from mesh_shapes.LYING_THIN, sizes
                     from the seed) and 2 to 6 library objects apart from it

Fewer objects than drawn stand in a scene when they do not fit (footprints as circles). A
generated shape is not in the library: its mesh file is written once into the user cache
(gracelang.scenes.mesh_cache), so the name alone still gives the scene.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from gracelang.scenes.mesh_cache import mesh_source
from gracelang.scenes.mesh_shapes import GENERATORS, LYING_THIN, Shape, make_shape
from gracelang.scenes.model import FixtureSpec, ObjectSpec, RobotSpec, Scene, pose_matrix
from gracelang.scenes.objects import make_object

# Kinds that stand on a flat surface in their bottom-centre frame, and the flat ones that lie.
UPRIGHT = ("mug", "can", "bottle", "box", "bowl")
LYING = ("fork", "knife", "spoon", "spatula", "scissors", "screwdriver", "wooden_spoon", "pan")
SMALL = ("mug", "can", "bottle", "box", "fork", "spoon", "scissors", "screwdriver")  # in boxes
REACH = (0.4, 0.75)  # [m] horizontal distance of the target from the base
GAP = 0.015  # [m] between object footprints
TABLE_FLOOR = -0.75  # [m] the floor under a table whose top is at the base's height
HOME_CLEARANCE = 0.45  # [m] from the base to a shelf: the arm at its home pose reaches ~0.4 m


@dataclass(frozen=True)
class _Surface:
    """A rectangle to put objects on: pose of its centre (z up) and half sizes (x, y)."""

    T_world_surface: np.ndarray  # (4, 4)
    half: tuple[float, float]  # [m]
    clearance: float  # [m] free height above it (the board above)


def family_names() -> tuple[str, ...]:
    return tuple(FAMILIES)


def is_generated(name: str) -> bool:
    family, _, seed = name.partition(":")
    return family in FAMILIES and seed.isdigit()


def generate_scene(name: str) -> Scene:
    """The scene `FAMILY:SEED` (see the module doc); the same name gives the same scene."""
    family, _, seed = name.partition(":")
    rng = np.random.default_rng([hash_family(family), int(seed)])
    return FAMILIES[family](name, rng)


def hash_family(family: str) -> int:
    """A stable integer per family (Python's hash() of a str changes between runs)."""
    return sum((i + 1) * ord(c) for i, c in enumerate(family))


def _footprint(kind: str) -> float:
    """Radius [m] of the library object's footprint about its origin (xy half diagonal)."""
    return mesh_footprint(make_object(kind).mesh.bounds)


def mesh_footprint(bounds: np.ndarray) -> float:
    """Radius [m] of a footprint about the origin from (2, 3) mesh bounds (xy half diagonal)."""
    lo, hi = bounds
    return float(math.hypot(max(abs(lo[0]), hi[0]), max(abs(lo[1]), hi[1])))


def _height(kind: str) -> float:
    return float(make_object(kind).mesh.bounds[1][2])


def _place(
    rng: np.random.Generator, surface: _Surface, kinds: list[str], taken: list[tuple]
) -> list[tuple[str, np.ndarray]]:
    """Kinds that fit on `surface`, each with its pose, rejection-sampled apart from `taken`
    ((x, y, radius) in the world)."""
    placed: list[tuple[str, np.ndarray]] = []
    for kind in kinds:
        r = _footprint(kind)
        hx, hy = surface.half[0] - r, surface.half[1] - r
        if hx <= 0 or hy <= 0 or _height(kind) > surface.clearance - 0.03:
            continue
        for _ in range(60):
            local = np.array([rng.uniform(-hx, hx), rng.uniform(-hy, hy), 0.0, 1.0])
            xy = (surface.T_world_surface @ local)[:2]
            if all(math.dist(xy, t[:2]) > r + t[2] + GAP for t in taken):
                yaw = rng.uniform(-math.pi, math.pi)
                T = surface.T_world_surface @ pose_matrix(local[:3], (0.0, 0.0, yaw))
                T[2, 3] += 0.001  # just above the surface; the world settles it
                taken.append((xy[0], xy[1], r))
                placed.append((kind, T))
                break
    return placed


def _objects(placed: list[tuple[str, np.ndarray]]) -> tuple[ObjectSpec, ...]:
    counts: dict[str, int] = {}
    specs = []
    for kind, T in placed:
        counts[kind] = counts.get(kind, 0) + 1
        name = kind if counts[kind] == 1 else f"{kind}_{counts[kind]}"
        specs.append(ObjectSpec(name, kind, T))
    return tuple(specs)


def _kinds(rng: np.random.Generator, n: int, pool: tuple[str, ...]) -> list[str]:
    return [str(k) for k in rng.choice(pool, size=n)]


def _around(rng: np.random.Generator, distance: float) -> tuple[np.ndarray, float]:
    """A point at `distance` from the base at a random angle within ±65°, and that angle."""
    angle = rng.uniform(-math.radians(65), math.radians(65))
    return np.array([distance * math.cos(angle), distance * math.sin(angle)]), angle


def _target(rng: np.random.Generator, objects: tuple[ObjectSpec, ...], candidates: set[str]) -> str:
    """A target among `candidates` in the reach band, chosen at random."""
    reachable = [
        o.name
        for o in objects
        if o.name in candidates and REACH[0] <= np.linalg.norm(o.T_world_object[:2, 3]) <= REACH[1]
    ]
    names = reachable or sorted(candidates)
    return str(names[int(rng.integers(len(names)))])


def _table_top(rng: np.random.Generator) -> tuple[FixtureSpec, _Surface]:
    """A table of random size and yaw around the robot, and its top to put objects on."""
    size = (rng.uniform(0.5, 0.8), rng.uniform(0.6, 1.2))
    centre, angle = _around(rng, rng.uniform(0.5, 0.7))
    yaw = angle + rng.uniform(-0.5, 0.5)
    T_table = pose_matrix((*centre, 0.0), (0.0, 0.0, yaw))
    table = FixtureSpec("table", "table", T_table, size, thickness=0.04)
    return table, _Surface(T_table, (size[0] / 2 - 0.02, size[1] / 2 - 0.02), 1.0)


def _table(name: str, rng: np.random.Generator) -> Scene:
    table, surface = _table_top(rng)
    taken = [(0.0, 0.0, 0.2)]  # keep the robot's base clear
    objects = _objects(
        _place(rng, surface, _kinds(rng, int(rng.integers(4, 10)), UPRIGHT + LYING), taken)
    )
    target = _target(rng, objects, {o.name for o in objects})
    return _scene(name, "a generated table", (table,), objects, target, TABLE_FLOOR)


def _lying(name: str, rng: np.random.Generator) -> Scene:
    table, surface = _table_top(rng)
    maker = LYING_THIN[int(rng.integers(len(LYING_THIN)))]
    shape = make_shape(GENERATORS.index(maker), int(rng.integers(2**31)))
    taken = [(0.0, 0.0, 0.2)]
    T = _in_reach(rng, surface, mesh_footprint(shape.mesh.bounds), taken)
    target = ObjectSpec(shape.name, shape.kind, T, source=mesh_source(shape))
    clutter = _place(rng, surface, _kinds(rng, int(rng.integers(2, 7)), UPRIGHT + LYING), taken)
    objects = (target, *_objects(clutter))
    what = f"a generated table with a lying {_size(shape)}"
    return _scene(name, what, (table,), objects, target.name, TABLE_FLOOR)


def _in_reach(
    rng: np.random.Generator, surface: _Surface, radius: float, taken: list[tuple]
) -> np.ndarray:
    """A pose on `surface` in the reach band for a footprint of `radius`, added to `taken`; the
    surface's centre (always in the band: tables stand 0.5 to 0.7 m away) when none is drawn."""
    hx, hy = surface.half[0] - radius, surface.half[1] - radius
    local = np.array([0.0, 0.0, 0.0, 1.0])
    for _ in range(200):
        draw = np.array([rng.uniform(-hx, hx), rng.uniform(-hy, hy), 0.0, 1.0])
        xy = (surface.T_world_surface @ draw)[:2]
        if REACH[0] <= float(np.linalg.norm(xy)) <= REACH[1] and all(
            math.dist(xy, t[:2]) > radius + t[2] + GAP for t in taken
        ):
            local = draw
            break
    xy = (surface.T_world_surface @ local)[:2]
    taken.append((xy[0], xy[1], radius))
    T = surface.T_world_surface @ pose_matrix(local[:3], (0.0, 0.0, rng.uniform(-math.pi, math.pi)))
    T[2, 3] += 0.001  # just above the surface; the world settles it
    return T


def _size(shape: Shape) -> str:
    """`rod 1.6 x 14.2 cm`: the shape's name, thickness and length."""
    extent = sorted(shape.mesh.extents)
    return f"{shape.name} {100 * extent[0]:.1f} x {100 * extent[2]:.1f} cm"


def _shelf(name: str, rng: np.random.Generator) -> Scene:
    depth, width = rng.uniform(0.25, 0.4), rng.uniform(0.6, 1.0)
    n_boards = int(rng.integers(1, 4))
    lowest = rng.uniform(0.1, 0.35)
    heights = [float(lowest + rng.uniform(0.24, 0.34) * i) for i in range(n_boards)]
    top = heights[-1] + rng.uniform(0.25, 0.35)
    for _ in range(100):  # the arm at home must stay clear of the shelf's footprint
        centre, angle = _around(rng, rng.uniform(0.6, 0.8))
        yaw = angle + rng.uniform(-math.radians(35), math.radians(35))
        T_shelf = pose_matrix((*centre, 0.0), (0.0, 0.0, yaw))
        if _distance_to_footprint(T_shelf, depth, width) >= HOME_CLEARANCE:
            break
    shelf = FixtureSpec("shelf", "shelf", T_shelf, (depth, width, top), boards=tuple(heights))
    taken: list[tuple] = [(0.0, 0.0, 0.2)]
    placed: list[tuple[str, np.ndarray]] = []
    for i, h in enumerate(heights):
        above = (heights[i + 1] if i + 1 < len(heights) else top) - h - 0.02
        T_board = T_shelf @ pose_matrix((0.0, 0.0, h), (0.0, 0.0, 0.0))
        board = _Surface(T_board, (depth / 2 - 0.03, width / 2 - 0.04), above)
        placed += _place(rng, board, _kinds(rng, int(rng.integers(3, 7)), UPRIGHT), taken)
    objects = _objects(placed)
    target = _target(rng, objects, {o.name for o in objects})
    return _scene(name, f"a generated shelf with {len(heights)} boards", (shelf,), objects, target)


def _distance_to_footprint(T_world_fixture: np.ndarray, depth: float, width: float) -> float:
    """Horizontal distance [m] from the robot's base to a depth × width rectangle."""
    local = np.linalg.inv(T_world_fixture) @ np.array([0.0, 0.0, 0.0, 1.0])
    dx = max(abs(local[0]) - depth / 2, 0.0)
    dy = max(abs(local[1]) - width / 2, 0.0)
    return math.hypot(dx, dy)


def _box(name: str, rng: np.random.Generator) -> Scene:
    table_size = (0.6, 0.9)
    centre, angle = _around(rng, rng.uniform(0.5, 0.65))
    T_table = pose_matrix((*centre, 0.0), (0.0, 0.0, angle))
    table = FixtureSpec("table", "table", T_table, table_size, thickness=0.04)
    inner = (rng.uniform(0.28, 0.4), rng.uniform(0.26, 0.36), rng.uniform(0.08, 0.14))
    T_box = T_table @ pose_matrix((0.0, 0.0, 0.015), (0.0, 0.0, rng.uniform(-0.4, 0.4)))
    box = FixtureSpec("box", "container", T_box, inner, thickness=0.015, color=(0.55, 0.42, 0.3))
    surface = _Surface(T_box, (inner[0] / 2 - 0.01, inner[1] / 2 - 0.01), 1.0)
    kinds = _kinds(rng, int(rng.integers(4, 9)), SMALL)
    objects = _objects(_place(rng, surface, kinds, [(0.0, 0.0, 0.2)]))
    target = _target(rng, objects, {o.name for o in objects})
    return _scene(name, "a generated open box on a table", (table, box), objects, target, -0.75)


def _scene(
    name: str,
    what: str,
    fixtures: tuple[FixtureSpec, ...],
    objects: tuple[ObjectSpec, ...],
    target: str,
    floor_z: float = 0.0,
) -> Scene:
    return Scene(
        name=name,
        source=f"generated:{name}",
        fixtures=fixtures,
        objects=objects,
        targets=(target,),
        robot=RobotSpec(np.eye(4)),
        floor_z=floor_z,
        description=f"{what} ({len(objects)} objects; target {target})",
    )


FAMILIES: dict[str, Callable[[str, np.random.Generator], Scene]] = {
    "gen-table": _table,
    "gen-shelf": _shelf,
    "gen-box": _box,
    "gen-lying": _lying,
}
