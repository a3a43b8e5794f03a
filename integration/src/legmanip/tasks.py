"""The paper's five object-pose-alignment tasks: what object, where it starts, where its goal is.

Goals are relative to the object's start pose, in the robot frame at the start of the episode (paper,
Experiment Setup). Every sample takes a `numpy.random.Generator`; the same seed gives the same episode in
every method, since the episode is drawn before any method acts.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

import numpy as np

from legmanip.geometry import make_transform, planar_transform, rotation_about_axis

TASK_NAMES = (
    "box-push-fixed",
    "box-push-random",
    "box-flip-push",
    "multi-push-fixed",
    "multi-push-random",
)

SUCCESS_MEAN_FLOW_M = 0.03


@dataclass(frozen=True, kw_only=True)
class TaskConfig:
    """How one task draws its episodes (lengths in m, angles in rad, robot frame at episode start)."""

    name: str
    object_kind: str  # "box" or "multi"
    goal: str  # "fixed" or "random"
    flip: bool = False
    fixed_goal_xy: tuple[float, float] = (0.15, 0.0)
    random_goal_x: tuple[float, float] = (0.10, 0.20)
    random_goal_y: tuple[float, float] = (-0.05, 0.05)
    box_length: tuple[float, float] = (0.05, 0.10)
    box_width: tuple[float, float] = (0.05, 0.10)
    box_height: tuple[float, float] = (0.04, 0.08)
    box_mass_kg: tuple[float, float] = (0.15, 0.4)
    object_friction: float = 0.5
    # Nominal object centre in the base frame: in front of the front-left foot, close enough that its back
    # face stays within the leg's reach (x <= ~0.48 m at 3 cm height) after the farthest goal (+20 cm).
    object_xy: tuple[float, float] = (0.30, 0.11)
    object_xy_jitter: float = 0.01
    object_yaw_jitter_rad: float = 0.05
    lateral_offset_m: tuple[float, float] = (0.0, 0.0)  # leg-selection ablation: extra y offset range
    robot_xy_jitter: float = 0.01
    robot_yaw_jitter_rad: float = 0.03
    max_steps: int = 7
    success_mean_flow_m: float = SUCCESS_MEAN_FLOW_M
    # Multi-object tasks: each episode's mesh is scaled along z by a factor drawn from this range, a training
    # augmentation (the lowest training object is 3.8 cm high, a held-out one 2.2 cm); (1, 1) keeps the set's shapes
    # and draws nothing, so the episodes of every other setting stay as they were.
    mesh_height_scale: tuple[float, float] = (1.0, 1.0)
    object_split: str = "train"  # multi-object tasks: which split of the object set
    objects_dir: str | None = None  # a directory of .obj meshes replacing the standard set
    # ExecutorConfig fields this task sets (name, value): how its primitives run.
    executor_overrides: tuple[tuple[str, object], ...] = ()


def task_config(name: str, **overrides) -> TaskConfig:
    """Returns the configuration of a named task, with keyword overrides."""
    presets = {
        "box-push-fixed": dict(object_kind="box", goal="fixed"),
        "box-push-random": dict(object_kind="box", goal="random"),
        # A lateral push at a box's top edge tips it only if the ground friction exceeds about w / 2h (w its
        # lateral width, h its height); at 0.5 (x 1.0 ground) most of the 5-10 cm x 4-8 cm boxes slide instead
        # (measured: no tilt in any of 24 probe pushes), at 1.0 they tip. The paper does not give the friction.
        # Its lateral pushes land on a box's far top edge, above the lift height: the foot must rise over the box
        # (legctl's approach clearance) or it strikes the near top edge on the way in and tips the box forward.
        # The longer path needs a longer primitive timeout at full fidelity.
        "box-flip-push": dict(object_kind="box", goal="random", flip=True, object_friction=1.0,
                              executor_overrides=(("approach_clearance_m", 0.035), ("primitive_timeout_s", 8.0))),
        "multi-push-fixed": dict(object_kind="multi", goal="fixed"),
        "multi-push-random": dict(object_kind="multi", goal="random"),
    }
    if name not in presets:
        raise ValueError(f"unknown task {name!r}; expected one of {TASK_NAMES}")
    return TaskConfig(name=name, **(presets[name] | overrides))


@dataclass(frozen=True, kw_only=True)
class ObjectChoice:
    """The object of an episode: a box by size, or a named mesh of an object set."""

    kind: str  # "box" or "mesh"
    name: str
    size: tuple[float, float, float] | None = None  # box full extents (x, y, z), m
    mass_kg: float = 0.25
    friction: float = 0.5
    height_scale: float = 1.0  # mesh objects: the set's mesh scaled by this along z (TaskConfig.mesh_height_scale)

    def __post_init__(self):
        if self.kind not in ("box", "mesh"):
            raise ValueError(f"object {self.name!r}: kind must be 'box' or 'mesh', got {self.kind!r}")
        if not (np.isfinite(self.height_scale) and self.height_scale > 0.0):
            raise ValueError(f"object {self.name!r}: height_scale must be a positive number, got {self.height_scale}")


@dataclass(frozen=True, kw_only=True)
class Episode:
    """One drawn episode: the object, its start pose, its goal pose and the robot's start pose (world)."""

    task: str
    seed: int
    obj: ObjectChoice
    robot_base_xy_yaw: tuple[float, float, float]
    object_start_xy_yaw: tuple[float, float, float]  # object z comes from its resting height in the sim
    goal_offset_base: tuple[float, float]  # goal displacement (x, y) in the robot frame at start
    flip_rad: float = 0.0  # rotation about the robot-frame x axis in the goal (+: left, -: right)
    extras: dict = field(default_factory=dict)

    def goal_pose(self, object_start_pose: np.ndarray, rest_height_after_flip: float | None = None) -> np.ndarray:
        """Returns the 4x4 world goal pose from the object's settled start pose (4x4, world).

        `rest_height_after_flip` is the object centre's height above the ground once flipped (m); it is
        needed for flip tasks only.
        """
        x, y, yaw = self.robot_base_xy_yaw
        robot_rotation = rotation_about_axis("z", yaw)
        goal = object_start_pose.copy()
        displacement = robot_rotation @ np.array([*self.goal_offset_base, 0.0])
        goal[:3, 3] += displacement
        if self.flip_rad:
            if rest_height_after_flip is None:
                raise ValueError("a flip goal needs the object's resting height after the flip")
            flip_axis = robot_rotation @ np.array([1.0, 0.0, 0.0])
            goal[:3, :3] = rotation_about_axis(flip_axis, self.flip_rad) @ goal[:3, :3]
            goal[2, 3] = rest_height_after_flip
        return goal

    def robot_pose(self, base_height: float) -> np.ndarray:
        """Returns the robot's 4x4 world start pose at a given trunk height (m)."""
        x, y, yaw = self.robot_base_xy_yaw
        return planar_transform(x, y, yaw, base_height)


def sample_episode(
    config: TaskConfig, rng: np.random.Generator, *, seed: int = 0, object_names: tuple[str, ...] = ()
) -> Episode:
    """Returns one episode of a task.

    Args:
      config: the task.
      rng: the only source of randomness.
      seed: recorded with the episode.
      object_names: for multi-object tasks, the mesh names to draw from (the split's objects).
    """
    # Robot start: at the origin facing +x, with small offsets (paper: set in front of the object).
    robot_x, robot_y = rng.uniform(-config.robot_xy_jitter, config.robot_xy_jitter, size=2)
    robot_yaw = rng.uniform(-config.robot_yaw_jitter_rad, config.robot_yaw_jitter_rad)

    # Object
    if config.object_kind == "box":
        size = (
            rng.uniform(*config.box_length),
            rng.uniform(*config.box_width),
            rng.uniform(*config.box_height),
        )
        obj = ObjectChoice(
            kind="box",
            name="box",
            size=tuple(float(s) for s in size),
            mass_kg=float(rng.uniform(*config.box_mass_kg)),
            friction=config.object_friction,
        )
    elif config.object_kind == "multi":
        if not object_names:
            raise ValueError(f"task {config.name!r} needs object_names from an object set")
        name = object_names[int(rng.integers(len(object_names)))]
        mass = float(rng.uniform(*config.box_mass_kg))
        scale = 1.0 if config.mesh_height_scale == (1.0, 1.0) else float(rng.uniform(*config.mesh_height_scale))
        obj = ObjectChoice(kind="mesh", name=name, mass_kg=mass, friction=config.object_friction, height_scale=scale)
    else:
        raise ValueError(f"unknown object kind {config.object_kind!r}")

    # Object start, in the robot frame, then in the world
    lateral = rng.uniform(*config.lateral_offset_m)
    local = np.array(config.object_xy) + rng.uniform(-config.object_xy_jitter, config.object_xy_jitter, 2)
    local[1] += lateral
    robot_rotation = rotation_about_axis("z", robot_yaw)[:2, :2]
    object_xy = np.array([robot_x, robot_y]) + robot_rotation @ local
    object_yaw = robot_yaw + rng.uniform(-config.object_yaw_jitter_rad, config.object_yaw_jitter_rad)

    # Goal
    if config.goal == "fixed":
        offset = config.fixed_goal_xy
    else:
        offset = (rng.uniform(*config.random_goal_x), rng.uniform(*config.random_goal_y))
    flip = float(rng.choice([-1.0, 1.0])) * np.pi / 2 if config.flip else 0.0

    return Episode(
        task=config.name,
        seed=seed,
        obj=obj,
        robot_base_xy_yaw=(float(robot_x), float(robot_y), float(robot_yaw)),
        object_start_xy_yaw=(float(object_xy[0]), float(object_xy[1]), float(object_yaw)),
        goal_offset_base=(float(offset[0]), float(offset[1])),
        flip_rad=flip,
        extras={"lateral_offset_m": float(lateral)},
    )


def episodes(config: TaskConfig, n: int, seed: int, object_names: tuple[str, ...] = ()) -> list[Episode]:
    """Returns `n` episodes; episode i depends only on (seed, i), so every method sees the same ones."""
    return [
        sample_episode(config, np.random.default_rng([seed, i]), seed=seed, object_names=object_names)
        for i in range(n)
    ]


def with_overrides(config: TaskConfig, **overrides) -> TaskConfig:
    """Returns a copy of a task configuration with some fields replaced."""
    return dataclasses.replace(config, **overrides)


# Fields a command line may set with `--task-set NAME=VALUE`. The others define the task (name, object kind, goal,
# flip) or have their own flag (--split, --objects, --lateral-offset, --executor), so that each has one route.
SETTABLE_TASK_FIELDS = (
    "fixed_goal_xy", "random_goal_x", "random_goal_y", "box_length", "box_width", "box_height", "box_mass_kg",
    "object_friction", "object_xy", "object_xy_jitter", "object_yaw_jitter_rad", "robot_xy_jitter",
    "robot_yaw_jitter_rad", "max_steps", "success_mean_flow_m", "mesh_height_scale",
)
_FIELDS_WITH_A_FLAG = {"object_split": "--split", "objects_dir": "--objects", "lateral_offset_m": "--lateral-offset",
                       "executor_overrides": "--executor"}
_RANGE_FIELDS = ("random_goal_x", "random_goal_y", "box_length", "box_width", "box_height", "box_mass_kg",
                 "mesh_height_scale")
_POSITIVE_FIELDS = ("box_length", "box_width", "box_height", "box_mass_kg", "success_mean_flow_m", "max_steps",
                    "mesh_height_scale")
_NON_NEGATIVE_FIELDS = ("object_friction", "object_xy_jitter", "object_yaw_jitter_rad", "robot_xy_jitter",
                        "robot_yaw_jitter_rad")


def parse_task_overrides(items: list[str] | None) -> tuple[tuple[str, object], ...]:
    """Returns ((name, value), ...) from command-line items 'NAME=VALUE' that set TaskConfig fields.

    A pair field (a range or an xy position, m or kg) takes 'A,B'; a range needs A <= B. Lengths in m, masses in
    kg, angles in rad. Raises ValueError naming the item for a field not in SETTABLE_TASK_FIELDS, a value of the
    wrong form, a non-finite number, or one out of its field's domain; and naming the field set twice.
    """
    parsed = []
    for item in items or ():
        name, sep, text = item.partition("=")
        if name in _FIELDS_WITH_A_FLAG:
            raise ValueError(f"task setting {item!r}: {name} has its own flag, {_FIELDS_WITH_A_FLAG[name]}")
        if not sep or name not in SETTABLE_TASK_FIELDS:
            raise ValueError(f"task setting {item!r} must be NAME=VALUE with NAME one of {list(SETTABLE_TASK_FIELDS)}")
        default = next(f.default for f in dataclasses.fields(TaskConfig) if f.name == name)
        try:
            if isinstance(default, tuple):
                value = tuple(float(part) for part in text.split(","))
                if len(value) != 2:
                    raise ValueError(f"expected two comma-separated numbers, got {len(value)}")
            else:
                value = type(default)(text)
        except ValueError as error:
            raise ValueError(f"task setting {item!r}: {error}") from None
        numbers = value if isinstance(value, tuple) else (value,)
        if not all(np.isfinite(numbers)):
            raise ValueError(f"task setting {item!r} must be finite")
        if name in _RANGE_FIELDS and value[0] > value[1]:
            raise ValueError(f"task setting {item!r} is a range LO,HI and needs LO <= HI")
        if name in _POSITIVE_FIELDS and min(numbers) <= 0:
            raise ValueError(f"task setting {item!r} must be > 0")
        if name in _NON_NEGATIVE_FIELDS and min(numbers) < 0:
            raise ValueError(f"task setting {item!r} must be >= 0")
        parsed.append((name, value))
    names = [name for name, _ in parsed]
    if len(set(names)) != len(names):
        raise ValueError(f"task settings name a field twice: {sorted(n for n in set(names) if names.count(n) > 1)}")
    return tuple(parsed)


def flip_rest_height(size: tuple[float, float, float]) -> float:
    """Returns a box's centre height after a 90-degree flip about the robot x axis (its y extent is then up)."""
    return float(size[1]) / 2.0


__all__ = [
    "TASK_NAMES",
    "TaskConfig",
    "ObjectChoice",
    "Episode",
    "task_config",
    "sample_episode",
    "episodes",
    "with_overrides",
    "SETTABLE_TASK_FIELDS",
    "parse_task_overrides",
    "flip_rest_height",
    "make_transform",
]
